// VTK helpers shared by the io module's .cpp files (VTK types stay inside io).
#pragma once
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <filesystem>
#include <regex>
#include <string>

namespace rvmedial::io::detail {

// Collects VTK error events of one algorithm, so that failures become exceptions instead of
// messages on stderr followed by an empty output.
class VtkErrorTrap {
 public:
  explicit VtkErrorTrap(vtkObject* obj) {
    cb_->SetClientData(this);
    cb_->SetCallback([](vtkObject*, unsigned long, void* self, void* data) {
      auto* trap = static_cast<VtkErrorTrap*>(self);
      if (trap->message.empty() && data) trap->message = static_cast<const char*>(data);
      trap->failed = true;
    });
    obj->AddObserver(vtkCommand::ErrorEvent, cb_);
  }
  bool failed = false;
  std::string message;
  // The message for a user: without VTK's "ERROR: In ./IO/XML/vtkXMLReader.cxx, line 521" and
  // "vtkXMLPolyDataReader (0x55...): " (source lines and addresses mean nothing to a user).
  std::string text() const {
    std::string t = std::regex_replace(message, std::regex("ERROR: In [^,]*, line [0-9]+\\s*"), "");
    t = std::regex_replace(t, std::regex("[A-Za-z0-9_]+ \\(0x[0-9a-fA-F]+\\): "), "");
    t = std::regex_replace(t, std::regex("\\s+"), " ");
    while (!t.empty() && (t.back() == ' ' || t.back() == '.')) t.pop_back();
    return t;
  }

 private:
  vtkNew<vtkCallbackCommand> cb_;
};

// Reads VTK XML PolyData; InputError naming the file when it is missing or unreadable.
vtkSmartPointer<vtkPolyData> read_polydata(const std::filesystem::path& path);

// Writes VTK XML PolyData (binary, zlib-compressed, appended) atomically; OutputError on
// failure.
void write_polydata(vtkPolyData* poly, const std::filesystem::path& path);

}  // namespace rvmedial::io::detail
