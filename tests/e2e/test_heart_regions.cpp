// Regional function on the example heart (issue 20's figures), over the whole cycle from
// labels and from meshes: end-diastole at phase 0 and end-systole at phase 9 with the EF the
// data's listed volumes give; every phase's regional volumes summing to its volume; with the
// meshes' cell labels, the region at the pulmonary cap named outflow and one at the tricuspid
// cap inflow in every phase; the region image overlaying the label volume voxel for voxel;
// junction markups and spokes. Slow: CTest label "e2e".
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "io/image_io.hpp"
#include "io/json_io.hpp"
#include "io/markups.hpp"
#include "io/mesh_io.hpp"
#include "io/vtp_edit.hpp"
#include "support/heart.hpp"
#include "support/heart_runs.hpp"
#include "support/run_cli.hpp"
#include "support/temp_dir.hpp"

namespace rvmedial {
namespace {

namespace fs = std::filesystem;

// Rows of a CSV file as header -> value maps.
std::vector<std::map<std::string, std::string>> read_table(const fs::path& path) {
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  std::vector<std::string> header;
  std::stringstream h(line);
  for (std::string cell; std::getline(h, cell, ',');) header.push_back(cell);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(f, line)) {
    std::map<std::string, std::string> row;
    std::stringstream s(line);
    std::size_t k = 0;
    for (std::string cell; std::getline(s, cell, ',') && k < header.size(); ++k)
      row[header[k]] = cell;
    rows.push_back(row);
  }
  return rows;
}

class HeartRegions : public ::testing::Test {
 protected:
  static fs::path out(const char* input) { return testing::heart_run(input); }
};

TEST_F(HeartRegions, EndDiastoleEndSystoleAndEjectionFraction) {
  const double edv = testing::kMeshVolumesMl[0], esv = testing::kMeshVolumesMl[9];
  for (const char* input : {"labels_0p39x0p39x5mm", "meshes_closed"}) {
    const auto cycle = io::read_json(out(input) / "summary.json")["cycle"];
    EXPECT_EQ(cycle["ed_phase"], 0) << input;
    EXPECT_EQ(cycle["es_phase"], 9) << input;
    EXPECT_NEAR(cycle["ef"].get<double>(), (edv - esv) / edv, 0.005) << input;
    EXPECT_NEAR(cycle["sv_ml"].get<double>(),
                cycle["edv_ml"].get<double>() - cycle["esv_ml"].get<double>(), 1e-9);
  }
}

TEST_F(HeartRegions, RegionalVolumesSumToThePhaseVolume) {
  for (const char* input : {"labels_0p39x0p39x5mm", "meshes_closed"}) {
    std::map<int, double> phase_volume, sum;
    for (const auto& row : read_table(out(input) / "phases.csv"))
      phase_volume[std::stoi(row.at("phase"))] = std::stod(row.at("volume_ml"));
    int rows = 0;
    for (const auto& row : read_table(out(input) / "regions.csv")) {
      sum[std::stoi(row.at("phase"))] += std::stod(row.at("volume_ml"));
      EXPECT_EQ(std::stod(row.at("time_ms")), 32.0 * std::stoi(row.at("phase")));
      ++rows;
    }
    ASSERT_EQ(phase_volume.size(), 25u);
    EXPECT_GE(rows, 25 * 3);
    double worst = 0;
    for (const auto& [phase, v] : phase_volume) {
      EXPECT_NEAR(sum[phase], v, 0.005 * v) << input << " phase " << phase;
      worst = std::max(worst, std::abs(sum[phase] / v - 1));
    }
    std::printf("%s: regional volumes sum to the phase volume within %.3f %%\n", input,
                100 * worst);
  }
}

// With the meshes' cell array "surface" (free wall, septum, tricuspid cap, pulmonary cap).
TEST_F(HeartRegions, MeshLabelsNameOutflowAndInflowInEveryPhase) {
  const auto tracking = io::read_json(out("meshes_closed") / "tracking.json");
  std::map<int, std::string> name;
  for (const auto& p : tracking["pieces"]) name[p["id"].get<int>()] = p["name"];
  int outflow = -1, inflow = -1;
  for (const auto& [id, n] : name) {
    if (n == "outflow") outflow = id;
    if (n == "inflow") inflow = id;
  }
  ASSERT_GE(outflow, 0);
  ASSERT_GE(inflow, 0);
  for (int phase = 0; phase < 25; ++phase) {
    char leaf[32];
    std::snprintf(leaf, sizeof leaf, "phase_%03d/report.json", phase);
    std::map<int, double> pulmonary, tricuspid;
    const nlohmann::json report = io::read_json(out("meshes_closed") / leaf);
    for (const auto& p : report["partition"]["piece_details"]) {
      const auto& t = p["touches_mm2"];
      pulmonary[p["tracked_id"].get<int>()] += t.value("pulmonary", 0.0);
      tricuspid[p["tracked_id"].get<int>()] += t.value("tricuspid", 0.0);
    }
    int most = -1;
    for (const auto& [id, a] : pulmonary)
      if (a > 0 && (most < 0 || a > pulmonary[most])) most = id;
    EXPECT_EQ(most, outflow) << "phase " << phase;
    EXPECT_GT(tricuspid[inflow], 0) << "phase " << phase;
  }
  // The labels carry no landmarks: their regions keep their ids, unnamed.
  const nlohmann::json labels = io::read_json(out("labels_0p39x0p39x5mm") / "tracking.json");
  for (const auto& p : labels["pieces"]) EXPECT_EQ(p["name"], "");
}

TEST_F(HeartRegions, RegionImageOverlaysTheLabelVolume) {
  for (int phase : {0, 9}) {
    char leaf[32];
    std::snprintf(leaf, sizeof leaf, "phase_%03d", phase);
    const LabelImage input =
        io::read_label_phases(testing::phase_file("labels_0p39x0p39x5mm", phase, "nii.gz")).front();
    const LabelImage regions =
        io::read_label_phases(out("labels_0p39x0p39x5mm") / leaf / "regions.nii.gz").front();
    ASSERT_EQ(regions.size, input.size);  // both read cropped to their labels: the same box
    const fs::path file = out("labels_0p39x0p39x5mm") / leaf / "regions.nii.gz";
    EXPECT_EQ(
        io::read_image_info(file).size,
        io::read_image_info(testing::phase_file("labels_0p39x0p39x5mm", phase, "nii.gz")).size);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(regions.origin[static_cast<std::size_t>(k)],
                  input.origin[static_cast<std::size_t>(k)], 1e-4);
      EXPECT_NEAR(regions.spacing[static_cast<std::size_t>(k)],
                  input.spacing[static_cast<std::size_t>(k)], 1e-6);
    }
    std::map<int, long long> voxels;
    long long mismatched = 0;
    for (std::size_t v = 0; v < input.voxels.size(); ++v) {
      mismatched += (regions.voxels[v] > 0) != (input.voxels[v] == 1);
      if (regions.voxels[v] > 0) ++voxels[regions.voxels[v] - 1];
    }
    EXPECT_EQ(mismatched, 0) << leaf;
    // Its volume per region against regions.csv.
    const double ml = input.voxel_volume_mm3() / 1000;
    int rows = 0;
    for (const auto& row : read_table(out("labels_0p39x0p39x5mm") / "regions.csv")) {
      if (std::stoi(row.at("phase")) != phase) continue;
      const double v = std::stod(row.at("volume_ml"));
      EXPECT_NEAR(static_cast<double>(voxels[std::stoi(row.at("id"))]) * ml, v, 0.02 * v);
      ++rows;
    }
    EXPECT_EQ(rows, static_cast<int>(voxels.size()));
  }
}

TEST_F(HeartRegions, JunctionMarkupsAndSpokes) {
  const fs::path phase = out("meshes_closed") / "phase_000";
  const auto markups = io::read_json(phase / "junctions.mrk.json");
  ASSERT_TRUE(markups["markups"].is_array());
  EXPECT_EQ(markups["markups"][0]["controlPoints"].size(),
            io::read_json(phase / "scaffold.json")["points"].size());
  // Each cell's two spokes start on its medial face, which is equidistant from the face's two
  // samples: equal lengths, to rounding (float32).
  const io::VtpData medial = io::read_vtp(phase / "medial.vtp");
  const auto& a = medial.cell_data.at("spoke_0").values;
  const auto& b = medial.cell_data.at("spoke_1").values;
  ASSERT_EQ(a.size(), 3 * (medial.verts.size() + medial.lines.size() + medial.polys.size()));
  double worst = 0;
  for (std::size_t c = 3 * (medial.verts.size() + medial.lines.size()); c < a.size(); c += 3) {
    const double la = std::sqrt(a[c] * a[c] + a[c + 1] * a[c + 1] + a[c + 2] * a[c + 2]);
    const double lb = std::sqrt(b[c] * b[c] + b[c + 1] * b[c + 1] + b[c + 2] * b[c + 2]);
    ASSERT_GT(la, 0);
    worst = std::max(worst, std::abs(la - lb));
  }
  EXPECT_LT(worst, 1e-3);  // mm
}

// An open endocardial mesh: its two holes are capped, the larger as the tricuspid valve.
TEST(HeartAnatomy, OpenMeshHolesNameTheValves) {
  testing::TempDir dir;
  const auto r = testing::run_cli(
      "run " + testing::quote(testing::phase_file("meshes_endocardial_open_obj", 0, "obj")) +
      " -o " + testing::quote(dir.path().string()) + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::vector<std::string> names;
  const nlohmann::json tracking = io::read_json(dir / "tracking.json");
  for (const auto& p : tracking["pieces"]) names.push_back(p["name"]);
  EXPECT_NE(std::find(names.begin(), names.end(), "outflow"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "inflow"), names.end());
}

// Landmark points in a Slicer markups file name a label volume's regions: the valve caps'
// centres, taken from the meshes' cell labels, given for label input.
TEST(HeartAnatomy, MarkupsLandmarksNameLabelRegions) {
  testing::TempDir dir;
  std::vector<int> part;
  const TriangleMesh mesh =
      io::read_mesh(testing::phase_file("meshes_closed", 0, "vtk"), {}, &part);
  Eigen::Vector3d centre[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  int count[2] = {0, 0};
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    const int cap = part[static_cast<std::size_t>(t)] - 3;  // 3 tricuspid, 4 pulmonary
    if (cap < 0 || cap > 1) continue;
    for (int c = 0; c < 3; ++c) centre[cap] += mesh.vertices.row(mesh.triangles(t, c)).transpose();
    count[cap] += 3;
  }
  ASSERT_GT(count[0], 0);
  ASSERT_GT(count[1], 0);
  io::write_markups({{"Tricuspid valve", "", centre[0] / count[0]},
                     {"pulmonary valve", "", centre[1] / count[1]},
                     {"F-3", "not a landmark", Eigen::Vector3d(0, 0, 0)}},
                    "valves", dir / "valves.mrk.json");
  const std::string phases =
      testing::quote(testing::phase_file("labels_0p39x0p39x5mm", 0, "nii.gz")) + " " +
      testing::quote(testing::phase_file("labels_0p39x0p39x5mm", 9, "nii.gz"));
  const auto r = testing::run_cli("run " + phases + " -o " +
                                  testing::quote((dir / "out").string()) + " --quiet --landmarks " +
                                  testing::quote((dir / "valves.mrk.json").string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::vector<std::string> names;
  const nlohmann::json tracking = io::read_json(dir / "out" / "tracking.json");
  for (const auto& p : tracking["pieces"]) names.push_back(p["name"]);
  EXPECT_NE(std::find(names.begin(), names.end(), "outflow"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "inflow"), names.end());
  // Hostile: a landmarks file without landmarks, and a left-ventricle label the file lacks.
  io::write_markups({{"F-1", "", Eigen::Vector3d(0, 0, 0)}}, "none", dir / "none.mrk.json");
  const auto none =
      testing::run_cli("run " + phases + " -o " + testing::quote((dir / "o2").string()) +
                       " --quiet --landmarks " + testing::quote((dir / "none.mrk.json").string()));
  EXPECT_EQ(none.exit_code, 1) << none.output;
  EXPECT_NE(none.output.find("none.mrk.json"), std::string::npos) << none.output;
  const auto lv = testing::run_cli("run " + phases + " -o " +
                                   testing::quote((dir / "o3").string()) + " --quiet --lv-label 7");
  EXPECT_EQ(lv.exit_code, 1) << lv.output;
  EXPECT_NE(lv.output.find("left-ventricle label 7"), std::string::npos) << lv.output;
}

}  // namespace
}  // namespace rvmedial
