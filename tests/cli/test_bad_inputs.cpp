// Every bad input of the issue through the CLI: non-zero exit, a message naming the
// problem, no crash, nothing written.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "support/run_cli.hpp"
#include "support/temp_dir.hpp"

namespace rvmedial {
namespace {

using testing::quote;
using testing::run_cli;
using testing::TempDir;

struct Case {
  std::string name;     // input file name inside the temp folder
  std::string content;  // raw bytes, or empty to generate with `make`
  std::string make;     // rvmedial arguments that create the input ({} = its path)
  std::string extra;    // extra arguments for `surface`
  std::string expect;   // substring of the error message
};

std::string replace(std::string s, const std::string& path) {
  for (auto pos = s.find("{}"); pos != std::string::npos; pos = s.find("{}"))
    s.replace(pos, 2, quote(path));
  return s;
}

void expect_clean_failure(const Case& c) {
  SCOPED_TRACE(c.name);
  TempDir dir;
  const auto input = dir / c.name;
  if (!c.make.empty())
    ASSERT_EQ(run_cli(replace(c.make, input.string())).exit_code, 0) << c.make;
  else if (c.name != "missing.nii.gz")
    std::ofstream(input, std::ios::binary) << c.content;
  const auto outdir = dir / "out";
  const auto r = run_cli("surface " + quote(input.string()) + " -o " +
                         quote((outdir / "s.vtp").string()) + " " + c.extra);
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_LT(r.exit_code, 64) << "not a crash: " << r.output;
  EXPECT_NE(r.output.find("error"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(c.expect), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(c.name), std::string::npos) << "the message names the file: " << r.output;
  EXPECT_EQ(testing::file_count(outdir), 0u) << "nothing written";
}

std::string nifti_header(int nx, int ny, int nz) {
  std::string h(352, '\0');
  auto i32 = [&](int off, std::int32_t v) { std::memcpy(&h[off], &v, 4); };
  auto i16 = [&](int off, std::int16_t v) { std::memcpy(&h[off], &v, 2); };
  auto f32 = [&](int off, float v) { std::memcpy(&h[off], &v, 4); };
  i32(0, 348);
  const std::int16_t dims[8] = {3,
                                static_cast<std::int16_t>(nx),
                                static_cast<std::int16_t>(ny),
                                static_cast<std::int16_t>(nz),
                                1,
                                1,
                                1,
                                1};
  for (int i = 0; i < 8; ++i) i16(40 + 2 * i, dims[i]);
  i16(70, 2);
  i16(72, 8);
  for (int i = 0; i < 8; ++i) f32(76 + 4 * i, 1.0f);
  f32(108, 352.0f);
  std::memcpy(&h[344], "n+1\0", 4);
  return h;
}

// A binary STL tetrahedron whose first vertex has x = `x0`.
std::string binary_stl_tetrahedron(float x0) {
  const float v[4][3] = {{x0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::string s(80, ' ');
  const std::uint32_t n = 4;
  s.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& f : faces) {
    const float normal[3] = {0, 0, 0};
    s.append(reinterpret_cast<const char*>(normal), 12);
    for (int c = 0; c < 3; ++c) s.append(reinterpret_cast<const char*>(v[f[c]]), 12);
    s.append(2, '\0');
  }
  return s;
}

TEST(BadInputs, EachFailsCleanly) {
  const std::string tet = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
  const std::vector<Case> cases = {
      {"missing.nii.gz", "", "", "", "no such file"},
      {"notimage.nii.gz", "just some text, not an image", "", "", "notimage.nii.gz"},
      {"truncated.nii", nifti_header(40, 40, 40) + std::string(1000, '\1'), "", "", "truncated"},
      {"huge.nii", nifti_header(30000, 30000, 30000), "", "", "too large"},
      {"absent.nii.gz", "", "phantom --size 5,5,5 -o {}", "--label 4", "label 4 is absent"},
      {"nan.stl", binary_stl_tetrahedron(std::nanf("")), "", "", "non-finite"},
      {"cut.nii.gz", "", "phantom --size 20,15,10 -o {} && truncate -s -200 {}", "", "truncated"},
      {"nonmanifold.obj",
       tet + "v 0 0 -1\nv -1 0 0\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\nf 1 2 5\nf 1 6 2\nf 1 5 6\nf "
             "2 6 5\n",
       "", "", "non-manifold"},
      {"notmesh.stl", "solid x\nthis is not an stl\n", "", "", "notmesh.stl"},
  };
  for (const auto& c : cases) expect_clean_failure(c);
}

TEST(BadInputs, EmptySegmentation) {
  // A label volume of zeros: made by a phantom far too small to cover a voxel centre.
  TempDir dir;
  const auto input = dir / "zeros.nii.gz";
  ASSERT_EQ(run_cli("phantom --size 0.1,0.1,0.1 --spacing 1,1,1 --centre 0.5,0.5,0.5 -o " +
                    quote(input.string()))
                .exit_code,
            0);
  const auto r =
      run_cli("surface " + quote(input.string()) + " -o " + quote((dir / "out/s.vtp").string()));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("empty"), std::string::npos) << r.output;
  EXPECT_EQ(testing::file_count(dir / "out"), 0u);
}

}  // namespace
}  // namespace rvmedial
