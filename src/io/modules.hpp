// The program's on-demand modules (ITK's DICOM IO, VTK's STL and OBJ readers): shared objects
// beside the executable, loaded with dlopen when a file needs them, so that the libraries
// behind them are not loaded (and their start-up not paid) on every run.
#pragma once

namespace rvmedial::io {

enum class Module {
  kDicom,   // librvmedial_dicom.so (src/io/dicom_module.cpp)
  kMeshIo,  // librvmedial_meshio.so (src/io/mesh_module.cpp)
};

// `symbol` of `module`, looked for next to the executable, then where the build put it (the
// tests and the Python module run from elsewhere). nullptr when neither loads or holds the
// symbol. Each module is loaded once (dlopen counts its own references).
void* module_symbol(Module module, const char* symbol);

}  // namespace rvmedial::io
