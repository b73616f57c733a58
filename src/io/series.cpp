#include "io/series.hpp"

#include <vtkPolyData.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLPolyDataReader.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/vtk_detail.hpp"

namespace rvmedial::io {

namespace fs = std::filesystem;

namespace {

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

void write_pvd(const std::vector<PvdEntry>& entries, const fs::path& path) {
  std::string text =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (const PvdEntry& e : entries) {
    char time[64];
    std::snprintf(time, sizeof time, "%.17g", e.time);
    text += "    <DataSet timestep=\"" + std::string(time) + "\" group=\"\" part=\"" +
            std::to_string(e.part) + "\" name=\"" + xml_escape(e.name) + "\" file=\"" +
            xml_escape(e.file) + "\"/>\n";
  }
  text += "  </Collection>\n</VTKFile>\n";
  write_text_atomically(path, text);
}

PvdInfo inspect_pvd(const fs::path& path) {
  if (!fs::exists(path)) throw InputError(path.string() + ": no such file");
  vtkNew<vtkXMLDataParser> parser;
  detail::VtkErrorTrap trap(parser);
  parser->SetFileName(path.string().c_str());
  if (!parser->Parse() || trap.failed)
    throw InputError(path.string() + ": not a VTK XML file (" + trap.message + ")");
  vtkXMLDataElement* root = parser->GetRootElement();
  vtkXMLDataElement* collection = root ? root->FindNestedElementWithName("Collection") : nullptr;
  if (!root ||
      std::string(root->GetAttribute("type") ? root->GetAttribute("type") : "") != "Collection" ||
      !collection)
    throw InputError(path.string() + ": not a VTK collection (.pvd) file");
  PvdInfo info;
  std::set<double> times;
  for (int i = 0; i < collection->GetNumberOfNestedElements(); ++i) {
    vtkXMLDataElement* e = collection->GetNestedElement(i);
    double t = 0;
    if (std::string(e->GetName()) != "DataSet" || !e->GetScalarAttribute("timestep", t) ||
        !e->GetAttribute("file"))
      throw InputError(path.string() + ": a DataSet entry without timestep or file");
    const bool first = times.empty() || t == *times.begin();
    times.insert(t);
    if (!first) continue;
    // Each block of the first time step, through VTK's own PolyData reader.
    vtkNew<vtkXMLPolyDataReader> reader;
    detail::VtkErrorTrap read_trap(reader);
    reader->SetFileName((path.parent_path() / e->GetAttribute("file")).string().c_str());
    reader->Update();
    if (read_trap.failed)
      throw InputError(path.string() + ": cannot read " + e->GetAttribute("file"));
    info.first_step_block_points.push_back(reader->GetOutput()->GetNumberOfPoints());
  }
  info.times.assign(times.begin(), times.end());
  return info;
}

std::string csv_text(const std::vector<std::string>& header,
                     const std::vector<std::vector<std::string>>& rows) {
  std::string text;
  auto line = [&](const std::vector<std::string>& fields) {
    for (std::size_t i = 0; i < fields.size(); ++i) text += (i ? "," : "") + csv_field(fields[i]);
    text += "\n";
  };
  line(header);
  for (const auto& r : rows) line(r);
  return text;
}

void write_csv(const std::vector<std::string>& header,
               const std::vector<std::vector<std::string>>& rows, const fs::path& path) {
  write_text_atomically(path, csv_text(header, rows));
}

std::vector<std::vector<std::string>> read_csv(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open the file (does it exist?)");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false, any = false;  // inside quotes; the row has a field or a separator
  int line = 1, quote_line = 0;
  auto end_row = [&] {
    if (any || !field.empty()) {
      row.push_back(field);
      rows.push_back(std::move(row));
    }
    row.clear();
    field.clear();
    any = false;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        if (c == '\n') ++line;
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
      quote_line = line;
      any = true;
    } else if (c == ',') {
      row.push_back(std::move(field));
      field.clear();
      any = true;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      end_row();
      ++line;
    } else {
      field += c;
    }
  }
  if (quoted)
    throw InputError(path.string() + ": line " + std::to_string(quote_line) +
                     ": a quoted field is not closed (a \" is missing)");
  end_row();
  return rows;
}

}  // namespace rvmedial::io
