// The program's on-demand modules (ITK's DICOM IO, VTK's STL and OBJ readers): shared objects
// beside the executable, loaded with dlopen when a file needs them, so that the libraries
// behind them are not loaded (and their start-up not paid) on every run.
#pragma once
#include <string>

namespace rvmedial::io {

// `symbol` of the module `file_name` (e.g. "librvmedial_dicom.so"), looked for next to the
// executable, then at `build_path` (where the build put it: the tests and the Python module
// run from elsewhere). nullptr when neither loads or holds the symbol. Each module is loaded
// once (dlopen counts its own references).
void* module_symbol(const std::string& file_name, const char* build_path, const char* symbol);

}  // namespace rvmedial::io
