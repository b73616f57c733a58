#include "surface/voxelize.hpp"

#include <vtkCellArray.h>
#include <vtkImageData.h>
#include <vtkImageStencilToImage.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataToImageStencil.h>

#include <cmath>

#include "core/error.hpp"

namespace rvmedial {

LabelImage voxelize(const TriangleMesh& mesh, const VoxelizeParams& params) {
  if (!(params.spacing_mm > 0)) throw ParameterError("voxel spacing must be > 0 mm");
  const Eigen::Vector3d lo =
      mesh.vertices.colwise().minCoeff().transpose().array() - params.margin_mm;
  const Eigen::Vector3d hi =
      mesh.vertices.colwise().maxCoeff().transpose().array() + params.margin_mm;
  LabelImage img;
  img.spacing = {params.spacing_mm, params.spacing_mm, params.spacing_mm};
  img.origin = to_vec3(lo);
  for (int a = 0; a < 3; ++a)
    img.size[a] = static_cast<int>(std::ceil((hi[a] - lo[a]) / params.spacing_mm)) + 1;
  if (static_cast<double>(img.size[0]) * img.size[1] * img.size[2] > 4e8)
    throw ParameterError(
        "voxelising the mesh would need over 400 million voxels; use a coarser --grid-spacing");

  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  for (Eigen::Index i = 0; i < mesh.vertices.rows(); ++i)
    pts->InsertNextPoint(mesh.vertices(i, 0), mesh.vertices(i, 1), mesh.vertices(i, 2));
  vtkNew<vtkCellArray> cells;
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    const vtkIdType ids[3] = {mesh.triangles(t, 0), mesh.triangles(t, 1), mesh.triangles(t, 2)};
    cells->InsertNextCell(3, ids);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(pts);
  poly->SetPolys(cells);

  vtkNew<vtkPolyDataToImageStencil> stencil;
  stencil->SetInputData(poly);
  stencil->SetOutputOrigin(img.origin.data());
  stencil->SetOutputSpacing(img.spacing.data());
  stencil->SetOutputWholeExtent(0, img.size[0] - 1, 0, img.size[1] - 1, 0, img.size[2] - 1);
  vtkNew<vtkImageStencilToImage> to_image;
  to_image->SetInputConnection(stencil->GetOutputPort());
  to_image->SetInsideValue(1);
  to_image->SetOutsideValue(0);
  to_image->SetOutputScalarTypeToUnsignedChar();
  to_image->Update();
  const auto* buf = static_cast<const unsigned char*>(to_image->GetOutput()->GetScalarPointer());
  img.voxels.assign(buf, buf + img.voxel_count());
  return img;
}

}  // namespace rvmedial
