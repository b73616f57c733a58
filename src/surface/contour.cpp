#include "surface/contour.hpp"

#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

namespace rvmedial {

TriangleMesh contour(const ScalarGrid& grid, double level) {
  // Contour in grid-index space (scaled by spacing) and map to physical space ourselves:
  // VTK 9.1's flying edges ignores an image's direction matrix.
  const int dims[3] = {grid.size[0], grid.size[1], grid.size[2]};
  vtkNew<vtkImageData> image;
  image->SetDimensions(dims);
  image->SetSpacing(grid.spacing[0], grid.spacing[1], grid.spacing[2]);
  image->SetOrigin(0, 0, 0);
  vtkNew<vtkFloatArray> scalars;
  scalars->SetName("phi");
  // VTK reads the buffer in place and does not free it (save = 1).
  scalars->SetArray(const_cast<float*>(grid.values.data()),
                    static_cast<vtkIdType>(dims[0]) * dims[1] * dims[2], 1);
  image->GetPointData()->SetScalars(scalars);

  vtkNew<vtkFlyingEdges3D> fe;
  fe->SetInputData(image);
  fe->SetValue(0, level);
  fe->ComputeNormalsOff();
  fe->ComputeGradientsOff();
  fe->ComputeScalarsOff();
  fe->InterpolateAttributesOff();
  fe->Update();
  vtkPolyData* poly = fe->GetOutput();

  TriangleMesh mesh;
  mesh.vertices.resize(poly->GetNumberOfPoints(), 3);
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
    double p[3];
    poly->GetPoint(i, p);
    const Vec3 x =
        grid.point(p[0] / grid.spacing[0], p[1] / grid.spacing[1], p[2] / grid.spacing[2]);
    mesh.vertices.row(i) << x[0], x[1], x[2];
  }
  mesh.triangles.resize(poly->GetNumberOfPolys(), 3);
  vtkCellArray* polys = poly->GetPolys();
  vtkNew<vtkIdList> ids;
  Eigen::Index t = 0;
  for (polys->InitTraversal(); polys->GetNextCell(ids);)
    mesh.triangles.row(t++) << static_cast<int>(ids->GetId(0)), static_cast<int>(ids->GetId(1)),
        static_cast<int>(ids->GetId(2));
  return mesh;
}

}  // namespace rvmedial
