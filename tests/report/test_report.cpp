// report.html from a run of a small breathing ellipsoid: one page holding every phase, its
// meshes decodable and true to the run's files; a missing or broken file named.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <set>

#include "core/error.hpp"
#include "io/json_io.hpp"
#include "io/mesh_io.hpp"
#include "io/vtp_edit.hpp"
#include "report/report.hpp"
#include "support/report_page.hpp"
#include "support/run_cli.hpp"
#include "support/temp_dir.hpp"

namespace rvmedial {
namespace {

namespace fs = std::filesystem;
using testing::quote;
using testing::run_cli;
using testing::TempDir;

// Three phases of an ellipsoid that shrinks and grows back, run with the report.
fs::path run_cycle(const TempDir& tmp) {
  const char* sizes[3] = {"15,10,7", "13,9,6", "14,9.5,6.5"};
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(run_cli(std::string("phantom --size ") + sizes[i] + " --spacing 0.6,0.6,1.2 -o " +
                      quote((tmp / ("in/p_" + std::to_string(i) + ".nii.gz")).string()))
                  .exit_code,
              0);
  const fs::path out = tmp / "out";
  const auto r = run_cli("run " + quote((tmp / "in").string()) + " -o " + quote(out.string()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("report.html"), std::string::npos) << r.output;
  return out;
}

TEST(Report, OnePageWithEveryPhaseTrueToTheFiles) {
  const TempDir tmp;
  const fs::path out = run_cycle(tmp);
  const std::string html = testing::read_text(out / "report.html");
  ASSERT_FALSE(html.empty());
  // One script of our own and the data; no "</script" inside either.
  std::size_t closers = 0;
  for (std::size_t at = html.find("</script"); at != std::string::npos;
       at = html.find("</script", at + 1))
    ++closers;
  EXPECT_EQ(closers, 2u);
  const nlohmann::json data = testing::page_data(html);
  ASSERT_TRUE(data.is_object());
  const nlohmann::json summary = io::read_json(out / "summary.json");
  ASSERT_EQ(data["phases"].size(), 3u);
  ASSERT_EQ(data["meshes"].size(), 3u);
  EXPECT_EQ(data["cycle"], summary["cycle"]);
  EXPECT_EQ(data["version"], summary["version"]);
  std::set<int> tracked;
  const nlohmann::json tracking = io::read_json(out / "tracking.json");
  for (const auto& p : tracking["pieces"]) tracked.insert(p["id"].get<int>());
  const auto bounds = data["bounds"].get<std::vector<double>>();
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE("phase " + std::to_string(i));
    const nlohmann::json report =
        io::read_json(out / ("phase_00" + std::to_string(i)) / "report.json");
    EXPECT_EQ(data["phases"][i]["volume_ml"], summary["phases"][i]["volume_ml"]);
    for (int k = 0; k < 3; ++k) {  // the run's bounds hold every phase's surface
      EXPECT_LE(bounds[k], report["surface"]["bbox_min_mm"][k].get<double>());
      EXPECT_GE(bounds[k + 3], report["surface"]["bbox_max_mm"][k].get<double>());
    }
    const nlohmann::json& m = data["meshes"][i];
    for (const char* part : {"surface", "medial"}) {
      SCOPED_TRACE(part);
      const auto q = testing::base64_array<std::uint16_t>(m[part]["positions"]);
      ASSERT_EQ(q.size() % 3, 0u);
      const std::size_t vertices = q.size() / 3;
      ASSERT_GT(vertices, 50u);
      std::vector<std::uint32_t> tri;
      if (m[part]["index_bits"] == 16) {
        const auto t16 = testing::base64_array<std::uint16_t>(m[part]["triangles"]);
        tri.assign(t16.begin(), t16.end());
      } else {
        tri = testing::base64_array<std::uint32_t>(m[part]["triangles"]);
      }
      ASSERT_EQ(tri.size() % 3, 0u);
      for (std::uint32_t v : tri) ASSERT_LT(v, vertices);
      const auto ids = testing::base64_array<std::int32_t>(
          m[part][std::strcmp(part, "surface") == 0 ? "region" : "piece"]);
      ASSERT_EQ(ids.size(), tri.size() / 3);  // one per triangle
      for (int id : ids) EXPECT_TRUE(tracked.count(id)) << id;
    }
    // The simplified surface's volume stays near the phase's (clustering on 2 mm cells).
    const auto q = testing::base64_array<std::uint16_t>(m["surface"]["positions"]);
    const auto t = testing::base64_array<std::uint16_t>(m["surface"]["triangles"]);
    auto at = [&](std::uint32_t v, int k) {
      return bounds[k] + q[3 * v + k] / 65535.0 * (bounds[k + 3] - bounds[k]);
    };
    double volume = 0;
    for (std::size_t f = 0; f + 2 < t.size(); f += 3) {
      const double a[3] = {at(t[f], 0), at(t[f], 1), at(t[f], 2)};
      const double b[3] = {at(t[f + 1], 0), at(t[f + 1], 1), at(t[f + 1], 2)};
      const double c[3] = {at(t[f + 2], 0), at(t[f + 2], 1), at(t[f + 2], 2)};
      volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                 a[2] * (b[0] * c[1] - b[1] * c[0])) /
                6;
    }
    EXPECT_NEAR(std::abs(volume) / 1000, report["surface"]["volume_ml"].get<double>(),
                0.1 * report["surface"]["volume_ml"].get<double>());
    // Curves and points: the scaffold's, segment by segment.
    const io::VtpData scaffold =
        io::read_vtp(out / ("phase_00" + std::to_string(i)) / "scaffold.vtp");
    std::size_t segments = 0;
    for (const auto& line : scaffold.lines) segments += line.size() - 1;
    EXPECT_EQ(testing::base64_bytes(m["curves"]["kind"]).size(), segments);
    EXPECT_EQ(testing::base64_bytes(m["points"]["kind"]).size(), scaffold.verts.size());
  }
  // Written again by the command: the same data.
  const auto r =
      run_cli("report " + quote(out.string()) + " -o " + quote((tmp / "again.html").string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  nlohmann::json again = testing::page_data(testing::read_text(tmp / "again.html"));
  EXPECT_EQ(again["meshes"], data["meshes"]);
  // A name that reads like the marker the meshes' strings are spliced back at: the page is
  // then dumped whole, with the same data.
  nlohmann::json renamed = tracking;
  ASSERT_FALSE(renamed["pieces"].empty());
  const std::string odd = std::string("\x01") + "b64:0";
  renamed["pieces"][0]["name"] = odd;
  io::write_json(renamed, out / "tracking.json");
  ASSERT_EQ(run_cli("report " + quote(out.string()) + " -o " + quote((tmp / "odd.html").string()))
                .exit_code,
            0);
  const nlohmann::json with_odd = testing::page_data(testing::read_text(tmp / "odd.html"));
  EXPECT_EQ(with_odd["meshes"], data["meshes"]);
  EXPECT_EQ(with_odd["names"][std::to_string(renamed["pieces"][0]["id"].get<int>())], odd);
}

TEST(Report, NamesAMissingOrBrokenFile) {
  const TempDir tmp;
  try {
    write_report(tmp.path(), tmp / "r.html");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("summary.json"), std::string::npos) << e.what();
  }
  const fs::path out = run_cycle(tmp);
  {
    std::ofstream f(out / "phase_001" / "medial.vtp", std::ios::trunc);
    f << "<VTKFile";
  }
  try {
    write_report(out, tmp / "r.html");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("phase_001/medial.vtp"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(tmp / "r.html"));
  const auto r = run_cli("report " + quote(out.string()));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("medial.vtp"), std::string::npos) << r.output;
  FigureParams p;
  p.chromium = (tmp / "no-such-browser").string();
  EXPECT_THROW(write_figures(out, tmp / "figures", p), Error);
  EXPECT_FALSE(fs::exists(tmp / "figures" / "figure_volume.png"));
}

// A damaged file whose cells refer to points it does not have is named, not read out of bounds.
// The page's payload check (sixteen characters at a time) against its definition, one
// character at a time: every byte value at every position of a 16-byte lane and in the tail,
// and random strings of base64 with one character changed.
TEST(Report, Base64CheckMatchesItsDefinition) {
  auto plain = [](const std::string& s) {
    for (char c : s)
      if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
            c == '+' || c == '/' || c == '='))
        return false;
    return true;
  };
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/=";
  EXPECT_TRUE(is_base64(""));
  EXPECT_TRUE(is_base64(alphabet));
  int checked = 0;
  for (std::size_t length : {1u, 15u, 16u, 17u, 31u, 32u, 47u}) {
    std::string s;
    for (std::size_t i = 0; i < length; ++i) s += alphabet[(i * 7) % alphabet.size()];
    ASSERT_TRUE(is_base64(s));
    for (std::size_t at = 0; at < length; ++at)
      for (int byte = 0; byte < 256; ++byte) {
        std::string t = s;
        t[at] = static_cast<char>(byte);
        ASSERT_EQ(is_base64(t), plain(t))
            << "length " << length << ", byte " << byte << " at " << at;
        ++checked;
      }
  }
  EXPECT_GT(checked, 40000);
}

TEST(Report, RefusesCellsBeyondThePoints) {
  const TempDir tmp;
  const fs::path out = run_cycle(tmp);
  TriangleMesh m;
  m.vertices = RowMatrix3d::Zero(4, 3);
  m.vertices(1, 0) = m.vertices(2, 1) = m.vertices(3, 2) = 1;
  m.triangles.resize(1, 3);
  m.triangles << 0, 1, 9;
  io::PolyDataContent c;
  c.mesh = m;
  c.point_data.push_back({"region", {0, 0, 0, 0}, 1, true});
  io::write_vtp(c, out / "phase_002" / "surface.vtp");
  try {
    write_report(out, tmp / "r.html");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("phase_002/surface.vtp"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("point 9"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rvmedial
