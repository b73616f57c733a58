// VTK helpers shared by the io module's .cpp files (VTK types stay inside io).
#pragma once
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <filesystem>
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

 private:
  vtkNew<vtkCallbackCommand> cb_;
};

// Reads VTK XML PolyData; InputError naming the file when it is missing or unreadable.
vtkSmartPointer<vtkPolyData> read_polydata(const std::filesystem::path& path);

// Writes VTK XML PolyData (binary, zlib-compressed, appended) atomically; OutputError on
// failure.
void write_polydata(vtkPolyData* poly, const std::filesystem::path& path);

}  // namespace rvmedial::io::detail
