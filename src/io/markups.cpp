#include "io/markups.hpp"

#include <cmath>

#include "core/error.hpp"
#include "io/json_io.hpp"

namespace rvmedial::io {

namespace fs = std::filesystem;

namespace {

// The schema's identifier as Slicer itself writes it (an identifier, not a fetched URL).
constexpr const char* kSchema =
    "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/"
    "Schema/markups-schema-v1.0.3.json#";

[[noreturn]] void bad(const fs::path& path, const std::string& what) {
  throw InputError(path.string() + ": not a usable 3D Slicer markups file: " + what +
                   " (save the landmarks from Slicer's Markups module as .mrk.json)");
}

}  // namespace

void write_markups(const std::vector<MarkupPoint>& points, const std::string& name,
                   const fs::path& path) {
  nlohmann::json cps = nlohmann::json::array();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const MarkupPoint& p = points[i];
    cps.push_back({{"id", std::to_string(i + 1)},
                   {"label", p.label},
                   {"description", p.description},
                   {"associatedNodeID", ""},
                   {"position", {p.position.x(), p.position.y(), p.position.z()}},
                   {"orientation", {-1.0, -0.0, -0.0, -0.0, -1.0, -0.0, 0.0, 0.0, 1.0}},
                   {"selected", true},
                   {"locked", true},
                   {"visibility", true},
                   {"positionStatus", "defined"}});
  }
  const nlohmann::json doc{
      {"@schema", kSchema},
      {"markups",
       {{{"type", "Fiducial"},
         {"name", name},
         {"coordinateSystem", "LPS"},
         {"coordinateUnits", "mm"},
         {"locked", true},
         {"fixedNumberOfControlPoints", false},
         {"labelFormat", "%N-%d"},
         {"lastUsedControlPointNumber", static_cast<int>(points.size())},
         {"controlPoints", cps},
         {"measurements", nlohmann::json::array()},
         {"display",
          {{"visibility", true}, {"pointLabelsVisibility", true}, {"glyphScale", 2.0}}}}}}};
  write_json(doc, path);
}

std::vector<MarkupPoint> read_markups(const fs::path& path) {
  const nlohmann::json doc = read_json(path);
  if (!doc.is_object() || !doc.contains("markups") || !doc["markups"].is_array())
    bad(path, "no \"markups\" array");
  std::vector<MarkupPoint> out;
  for (const nlohmann::json& m : doc["markups"]) {
    if (!m.is_object()) bad(path, "a markup that is not an object");
    const std::string system = m.value("coordinateSystem", "LPS");
    if (system != "LPS" && system != "RAS") bad(path, "coordinate system \"" + system + "\"");
    if (m.contains("coordinateUnits") && m["coordinateUnits"].is_string() &&
        m["coordinateUnits"] != "mm")
      bad(path, "units \"" + m["coordinateUnits"].get<std::string>() + "\" (mm expected)");
    const double flip = system == "RAS" ? -1.0 : 1.0;
    if (!m.contains("controlPoints")) continue;
    if (!m["controlPoints"].is_array()) bad(path, "\"controlPoints\" is not an array");
    for (const nlohmann::json& c : m["controlPoints"]) {
      if (!c.is_object()) bad(path, "a control point that is not an object");
      if (c.value("positionStatus", "defined") != "defined") continue;  // placed later, or never
      const auto& pos = c.contains("position") ? c["position"] : nlohmann::json();
      if (!pos.is_array() || pos.size() != 3 || !pos[0].is_number() || !pos[1].is_number() ||
          !pos[2].is_number())
        bad(path, "a control point without a position of three numbers");
      MarkupPoint p;
      p.label = c.contains("label") && c["label"].is_string() ? c["label"].get<std::string>() : "";
      p.description = c.contains("description") && c["description"].is_string()
                          ? c["description"].get<std::string>()
                          : "";
      p.position = {flip * pos[0].get<double>(), flip * pos[1].get<double>(), pos[2].get<double>()};
      if (!p.position.allFinite()) bad(path, "a control point with a non-finite position");
      out.push_back(std::move(p));
    }
  }
  return out;
}

}  // namespace rvmedial::io
