// 3D Slicer markups files: what rvmedial writes follows Slicer's markups schema (v1.0.3: the
// required fields and the types and enumerations of those it writes), reads back to the same
// points, and bad files end in InputError naming the file.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "io/json_io.hpp"
#include "io/markups.hpp"
#include "support/temp_dir.hpp"

namespace rvmedial {
namespace {

bool number_array(const nlohmann::json& j, std::size_t n) {
  if (!j.is_array() || j.size() != n) return false;
  for (const auto& x : j)
    if (!x.is_number()) return false;
  return true;
}

// The schema's constraints on the fields a point list uses (markups-schema-v1.0.3.json).
void expect_schema(const nlohmann::json& doc) {
  ASSERT_TRUE(doc.is_object());
  ASSERT_TRUE(doc.contains("@schema") && doc["@schema"].is_string());
  EXPECT_NE(doc["@schema"].get<std::string>().find("markups-schema-v1.0.3.json"),
            std::string::npos);
  ASSERT_TRUE(doc.contains("markups") && doc["markups"].is_array());
  for (const auto& m : doc["markups"]) {
    ASSERT_TRUE(m.is_object());
    ASSERT_TRUE(m.contains("type") && m["type"].is_string());
    const std::string type = m["type"];
    EXPECT_TRUE(type == "Fiducial" || type == "Line" || type == "Angle" || type == "Curve" ||
                type == "ClosedCurve" || type == "Plane" || type == "ROI");
    if (m.contains("name")) EXPECT_TRUE(m["name"].is_string());
    if (m.contains("coordinateSystem"))
      EXPECT_TRUE(m["coordinateSystem"] == "LPS" || m["coordinateSystem"] == "RAS");
    if (m.contains("coordinateUnits"))
      EXPECT_TRUE(m["coordinateUnits"] == "mm" || m["coordinateUnits"] == "um");
    for (const char* b : {"locked", "fixedNumberOfControlPoints"})
      if (m.contains(b)) EXPECT_TRUE(m[b].is_boolean()) << b;
    if (m.contains("labelFormat")) EXPECT_TRUE(m["labelFormat"].is_string());
    ASSERT_TRUE(m["controlPoints"].is_array());
    for (const auto& c : m["controlPoints"]) {
      ASSERT_TRUE(c.is_object());
      for (const char* s : {"id", "label", "description", "associatedNodeID"})
        if (c.contains(s)) EXPECT_TRUE(c[s].is_string()) << s;
      EXPECT_TRUE(number_array(c["position"], 3));
      if (c.contains("orientation")) EXPECT_TRUE(number_array(c["orientation"], 9));
      for (const char* b : {"selected", "locked", "visibility"})
        if (c.contains(b)) EXPECT_TRUE(c[b].is_boolean()) << b;
      if (c.contains("positionStatus"))
        EXPECT_TRUE(c["positionStatus"] == "undefined" || c["positionStatus"] == "preview" ||
                    c["positionStatus"] == "defined");
    }
    if (m.contains("measurements")) EXPECT_TRUE(m["measurements"].is_array());
    if (m.contains("display")) EXPECT_TRUE(m["display"].is_object());
  }
}

TEST(Markups, WrittenFilesFollowTheSchemaAndReadBack) {
  testing::TempDir dir;
  const std::vector<io::MarkupPoint> points{{"A1A3-0", "fin point", {1.5, -2, 3}},
                                            {"A1^4-1", "", {-4, 5.25, 6}}};
  io::write_markups(points, "junctions", dir / "j.mrk.json");
  expect_schema(io::read_json(dir / "j.mrk.json"));
  const auto back = io::read_markups(dir / "j.mrk.json");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].label, "A1A3-0");
  EXPECT_EQ(back[0].description, "fin point");
  EXPECT_EQ(back[1].position, Eigen::Vector3d(-4, 5.25, 6));
}

TEST(Markups, ReadsSlicersMinimalFileInRas) {
  testing::TempDir dir;
  std::ofstream(dir / "l.mrk.json")
      << R"({"@schema": "x", "markups": [{"type": "Fiducial", "coordinateSystem": "RAS",
          "controlPoints": [{"label": "tricuspid", "position": [1, 2, 3]},
                            {"label": "later", "position": [0, 0, 0], "positionStatus": "undefined"}]}]})";
  const auto p = io::read_markups(dir / "l.mrk.json");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].label, "tricuspid");
  EXPECT_EQ(p[0].position, Eigen::Vector3d(-1, -2, 3));
}

TEST(Markups, BadFilesNameTheFile) {
  testing::TempDir dir;
  const std::pair<const char*, const char*> cases[] = {
      {"notjson.mrk.json", "{"},
      {"nomarkups.mrk.json", R"({"@schema": "x"})"},
      {"noposition.mrk.json",
       R"({"markups": [{"type": "Fiducial", "controlPoints": [{"label": "a"}]}]})"},
      {"short.mrk.json",
       R"({"markups": [{"type": "Fiducial", "controlPoints": [{"position": [1, 2]}]}]})"},
      {"units.mrk.json",
       R"({"markups": [{"type": "Fiducial", "coordinateUnits": "um", "controlPoints": []}]})"},
  };
  for (const auto& [name, text] : cases) {
    std::ofstream(dir / name) << text;
    try {
      io::read_markups(dir / name);
      ADD_FAILURE() << name << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(io::read_markups(dir / "missing.mrk.json"), InputError);
}

}  // namespace
}  // namespace rvmedial
