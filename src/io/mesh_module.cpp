// librvmedial_meshio.so: VTK's STL and OBJ readers (VTK's IOGeometry), loaded only when a
// file needs them (io/mesh_io.cpp). IOGeometry brings 20 libraries with it (VTK's rendering
// core and image IO, libtiff, libpng, libjpeg, ...), whose loading took 10 of the 35 ms of
// every start of the program.
#include <vtkOBJReader.h>
#include <vtkSTLReader.h>

#include <cstring>

// A new reader for `format` ("stl" or "obj"), owned by the caller (as from New()); nullptr
// for another format.
extern "C" __attribute__((visibility("default"))) vtkAbstractPolyDataReader*
rvmedial_new_mesh_reader(const char* format) {
  if (std::strcmp(format, "stl") == 0) return vtkSTLReader::New();
  if (std::strcmp(format, "obj") == 0) return vtkOBJReader::New();
  return nullptr;
}
