// A battery of damaged and unusual inputs through the CLI, each made here: every one ends
// with exit code 1 (input) or 2 (usage, parameters), never a signal or 70, with a message that
// names the file, within 60 s (`timeout` kills it otherwise) and under 2 GB, and leaves nothing
// in the output folder. Then: one such file among good phases of a run does not take the
// others down.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <zlib.h>

#include <fstream>

#include "io/json_io.hpp"
#include "support/hostile_files.hpp"
#include "support/run_cli.hpp"
#include "support/temp_dir.hpp"

namespace rvmedial {
namespace {

namespace fs = std::filesystem;
using testing::quote;
using testing::run_cli;
using testing::TempDir;

struct Hostile {
  std::string name;     // file name
  std::string bytes;    // its content
  std::string options;  // extra options
  int exit_code;        // 1 or 2
  std::string expect;   // in the message
};

void write(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

// `bytes` as one gzip member (what a .nii.gz holds).
std::string gzip(const std::string& bytes) {
  z_stream z{};
  deflateInit2(&z, Z_DEFAULT_COMPRESSION, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
  std::string out(deflateBound(&z, static_cast<uLong>(bytes.size())), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  z.avail_in = static_cast<uInt>(bytes.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

long max_child_rss_kb() {
  rusage u{};
  ::getrusage(RUSAGE_CHILDREN, &u);
  return u.ru_maxrss;
}

// `surface` and `run` on the file: the same exit code and message, nothing written.
void expect_refused(const Hostile& h) {
  SCOPED_TRACE(h.name);
  TempDir dir;
  const fs::path input = dir / h.name;
  write(input, h.bytes);
  for (const std::string cmd : {"surface", "run"}) {
    const fs::path out = dir / ("out-" + cmd);
    const std::string target = cmd == "surface" ? (out / "s.vtp").string() : out.string();
    // RVMEDIAL_LIBRARY_MESSAGES=0: the test is of what a user sees, also under test-asan.
    const auto r = run_cli("--version >/dev/null; RVMEDIAL_LIBRARY_MESSAGES=0 timeout 60 " +
                           std::string(RVMEDIAL_CLI) + " " + cmd + " " + quote(input.string()) +
                           " -o " + quote(target) + " " + h.options);
    const int expected = cmd == "run" && h.exit_code == 1 ? 1 : h.exit_code;
    EXPECT_EQ(r.exit_code, expected) << cmd << ": " << r.output;
    EXPECT_NE(r.output.find(h.expect), std::string::npos) << cmd << ": " << r.output;
    EXPECT_NE(r.output.find(h.name), std::string::npos) << cmd << " names the file: " << r.output;
    // Our message comes first and alone: no library text before it.
    EXPECT_EQ(r.output.rfind("rvmedial: ", 0), 0u) << cmd << ": " << r.output;
    if (cmd == "surface")
      EXPECT_EQ(testing::file_count(out), 0u) << "nothing written";
    else  // a run that failed every phase writes only its summary and table
      for (const auto& e : fs::recursive_directory_iterator(out))
        if (e.is_regular_file())
          EXPECT_TRUE(e.path().filename() == "summary.json" || e.path().filename() == "phases.csv")
              << e.path();
  }
  EXPECT_LT(max_child_rss_kb(), 2L * 1024 * 1024) << "peak memory";
}

TEST(HostileInputs, MeshesFailCleanly) {
  using namespace testing;
  const SmallMesh m = small_ellipsoid();
  const std::string ply = ply_binary(m), ascii = ply_ascii(m), stl = stl_binary(m);
  std::string far = stl;  // a vertex at 1e30 mm
  const float huge = 1e30f;
  std::memcpy(&far[84 + 12], &huge, 4);
  std::string random(84 + 50 * 64, '\0');
  std::uint32_t x = 12345;
  for (char& c : random) c = static_cast<char>((x = x * 1664525u + 1013904223u) >> 24);
  std::string vtk = legacy_vtk(m);
  vtk.replace(vtk.find("\n3 0 "), 5, "\n3 99999 ");
  std::string obj0 = obj(m);
  obj0.replace(obj0.find("\nf "), 3, "\nf 0 ");
  obj0.erase(obj0.find('\n', obj0.find("\nf 0 ") + 1));
  obj0 += "\n";
  // Headers that crashed VTK's PLY reader (found by the fuzzer): a misspelt element, a NUL.
  std::string misspelt = ply, nul = ply;
  misspelt.replace(misspelt.find("element vertex"), 14, "element verte|");
  nul[nul.find("property float y") + 8] = '\0';
  std::string ply_oob = ascii;
  ply_oob.replace(ply_oob.find("\n3 0 "), 5, "\n3 77777 ");
  const std::vector<Hostile> cases = {
      {"cut.ply", ply.substr(0, ply.size() / 2), "", 1, "truncated"},
      {"cut_header.ply", ply.substr(0, 60), "", 1, "end_header"},
      {"cut_ascii.ply", ascii.substr(0, ascii.size() / 2), "", 1, "truncated"},
      {"oob.ply", ply_oob, "", 1, "uses vertex"},
      {"misspelt.ply", misspelt, "", 1, "no 'vertex' element"},
      {"nul.ply", nul, "", 1, "control character"},
      {"oob.vtk", vtk, "", 1, "uses point 99999"},
      {"zero.obj", obj0, "", 1, "1-based in OBJ"},
      {"random.stl", random, "", 1, "truncated or not an STL"},
      {"cut.stl", stl.substr(0, stl.size() - 30), "", 1, "truncated"},
      {"far.stl", far, "", 1, "are its coordinates in mm"},
      {"empty.stl", "", "", 1, "too short"},
      {"empty.ply", "", "", 1, "'ply'"},
      {"empty.obj", "", "", 1, "empty.obj"},
      {"empty.vtp", "", "", 1, "empty.vtp"},
      {"garbage.vtp", "<VTKFile type=\"PolyData\"><PolyData><Piece NumberOfPoints=\"99\">", "", 1,
       "garbage.vtp"},
      {"garbage.vtk", "# vtk DataFile Version 3.0\nx\nBINARY\nDATASET POLYDATA\nPOINTS 999 float\n",
       "", 1, "garbage.vtk"},
  };
  for (const Hostile& h : cases) expect_refused(h);
}

TEST(HostileInputs, ImagesFailCleanly) {
  using namespace testing;
  const int n = 40;
  const std::string nii = nifti_ball(n, 1.0f);
  std::string bad_dim = nii;
  const std::int16_t minus = -5;
  std::memcpy(&bad_dim[42], &minus, 2);
  const std::string id = "1 0 0 0 1 0 0 0 1";
  const std::string mha = metaimage(nii, n, id, "1 1 1");
  const std::vector<Hostile> cases = {
      {"cut.nii", nii.substr(0, nii.size() / 2), "", 1, "truncated"},
      {"cut_header.nii", nii.substr(0, 200), "", 1, "too short"},
      {"zero_spacing.nii", with_pixdim(nii, 2, 0.0f), "", 1, "spacing"},
      {"nan_spacing.nii", with_pixdim(nii, 3, std::nanf("")), "", 1, "spacing"},
      {"inf_spacing.nii", with_pixdim(nii, 1, INFINITY), "", 1, "spacing"},
      {"bad_dim.nii", bad_dim, "", 1, "header is damaged"},
      {"empty.nii.gz", "", "", 1, "empty.nii.gz"},
      // A compressed file cut short (also by its length and CRC only), and a whole gzip
      // stream of half the voxels.
      {"cut.nii.gz", gzip(nii).substr(0, gzip(nii).size() / 2), "", 1, "truncated or corrupt"},
      {"short.nii.gz", gzip(nii.substr(0, nii.size() / 2)), "", 1, "the file is truncated"},
      {"no_trailer.nii.gz", gzip(nii).substr(0, gzip(nii).size() - 4), "", 1,
       "truncated or corrupt"},
      {"sheared.mha", metaimage(nii, n, "1 0 0 0.5 1 0 0 0 1", "1 1 1"), "", 1, "orthonormal"},
      {"scaled.mha", metaimage(nii, n, "2 0 0 0 1 0 0 0 1", "1 1 1"), "", 1, "orthonormal"},
      {"zero_spacing.mha", metaimage(nii, n, id, "1 0 1"), "", 1, "spacing"},
      {"nan_spacing.mha", metaimage(nii, n, id, "1 nan 1"), "", 1, "nan_spacing.mha"},
      {"no_dims.mha", metaimage(nii, n, id, "1 1 1", false), "", 1, "no_dims.mha"},
      {"cut.mha", mha.substr(0, mha.size() - 1000), "", 1, "truncated"},
      // A 0.5 mm ball at 0.01 mm voxels with the defaults (sigma, edge 1 mm, margin 5 mm):
      // refused at once with advice instead of a billion-voxel grid.
      {"tiny.nii", nifti_ball(60, 0.01f), "", 2, "scale --sigma, --edge and --margin"},
  };
  for (const Hostile& h : cases) expect_refused(h);
}

TEST(HostileInputs, BadParametersAreUsageErrorsEverywhere) {
  const std::string nii = testing::nifti_ball(40, 1.0f);
  const std::vector<Hostile> cases = {
      {"a.nii", nii, "--margin 1000", 2, "--margin"},
      {"b.nii", nii, "--sigma 1e9", 2, "--sigma"},
      {"c.nii", nii, "--edge 0", 2, "--edge"},
      {"d.nii", nii, "--margin 300", 2, "lower --margin"},  // in range, but the grid is too big
  };
  for (const Hostile& h : cases) {
    SCOPED_TRACE(h.name + " " + h.options);
    TempDir dir;
    write(dir / h.name, h.bytes);
    for (const std::string cmd : {"surface", "run"}) {
      const auto r = run_cli(cmd + " " + quote((dir / h.name).string()) + " -o " +
                             quote((dir / "out" / "x.vtp").string()) + " " + h.options);
      EXPECT_EQ(r.exit_code, 2) << cmd << ": " << r.output;
      EXPECT_NE(r.output.find(h.expect), std::string::npos) << cmd << ": " << r.output;
    }
  }
}

// A truncated PLY (the kind that crashed VTK's reader) and a truncated NIfTI among good
// phases: they fail with their reasons, the others complete, and the cycle's files are written.
TEST(HostileInputs, ABadPhaseDoesNotTakeTheRunDown) {
  using namespace testing;
  TempDir dir;
  const fs::path in = dir / "in";
  fs::create_directories(in);
  const std::string ply = ply_binary(small_ellipsoid());
  const std::string nii = nifti_ball(40, 1.0f);
  write(in / "p0.ply", ply);
  write(in / "p1.ply", ply.substr(0, ply.size() / 2));
  write(in / "p2.nii", nii);
  write(in / "p3.nii", nii.substr(0, nii.size() - 5000));
  write(in / "p4.ply", ply);
  const fs::path out = dir / "out";
  const auto r = run_cli("run " + quote(in.string()) + " -o " + quote(out.string()));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const auto summary = io::read_json(out / "summary.json");
  ASSERT_EQ(summary["phases"].size(), 5u);
  EXPECT_EQ(summary["failed"], 2);
  for (int p : {1, 3}) {
    const auto& phase = summary["phases"][static_cast<std::size_t>(p)];
    EXPECT_FALSE(phase["ok"].get<bool>());
    EXPECT_NE(phase["error"].get<std::string>().find("truncated"), std::string::npos)
        << phase.dump();
  }
  for (int p : {0, 2, 4}) EXPECT_TRUE(summary["phases"][static_cast<std::size_t>(p)]["ok"]);
  for (const char* f : {"series.pvd", "tracking.json", "pieces.csv", "phases.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_NE(r.output.find("p1.ply"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace rvmedial
