// Conversions between rvmedial's plain arrays and VTK's data objects, for .cpp files that
// hand a mesh to a VTK filter (VTK types stay out of the stages' headers).
#pragma once
#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include "core/types.hpp"

namespace rvmedial::detail {

// The mesh as VTK PolyData: its vertices as double points, its triangles as polygons.
inline vtkSmartPointer<vtkPolyData> vtk_polydata(const TriangleMesh& mesh) {
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  for (Eigen::Index i = 0; i < mesh.vertices.rows(); ++i)
    pts->InsertNextPoint(mesh.vertices(i, 0), mesh.vertices(i, 1), mesh.vertices(i, 2));
  vtkNew<vtkCellArray> cells;
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    const vtkIdType ids[3] = {mesh.triangles(t, 0), mesh.triangles(t, 1), mesh.triangles(t, 2)};
    cells->InsertNextCell(3, ids);
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(pts);
  poly->SetPolys(cells);
  return poly;
}

}  // namespace rvmedial::detail
