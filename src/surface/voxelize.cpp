#include "surface/voxelize.hpp"

#include <vtkImageData.h>
#include <vtkImageStencilToImage.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkPolyDataToImageStencil.h>

#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "core/vtk_bridge.hpp"

namespace rvmedial {

LabelImage voxelize(const TriangleMesh& mesh, const VoxelizeParams& params) {
  if (!(params.spacing_mm > 0)) throw ParameterError("voxel spacing must be > 0 mm");
  const Eigen::Vector3d lo =
      mesh.vertices.colwise().minCoeff().transpose().array() - params.margin_mm;
  const Eigen::Vector3d hi =
      mesh.vertices.colwise().maxCoeff().transpose().array() + params.margin_mm;
  // Counted in double before any size is made an int: a coordinate of 1e30 must not wrap.
  const Eigen::Vector3d extent = hi - lo - Eigen::Vector3d::Constant(2 * params.margin_mm);
  double voxels = 1, object_voxels = 1;
  for (int a = 0; a < 3; ++a) {
    voxels *= std::ceil((hi[a] - lo[a]) / params.spacing_mm) + 1;
    object_voxels *= std::ceil(extent[a] / params.spacing_mm) + 1;
  }
  if (!(voxels <= params.max_voxels)) {
    char what[400];
    std::snprintf(what, sizeof what,
                  "the mesh spans %.4g x %.4g x %.4g mm: voxelised at %.3g mm with a margin of "
                  "%.3g mm that is %.4g million voxels, over the limit of %.0f million; ",
                  extent[0], extent[1], extent[2], params.spacing_mm, params.margin_mm,
                  voxels / 1e6, params.max_voxels / 1e6);
    if (!(object_voxels <= params.max_voxels))
      throw InputError(std::string(what) +
                       "are its coordinates in mm, and is every point part of the surface? "
                       "Otherwise use a coarser --grid-spacing");
    throw ParameterError(std::string(what) + "lower --margin or use a coarser --grid-spacing");
  }
  LabelImage img;
  img.spacing = {params.spacing_mm, params.spacing_mm, params.spacing_mm};
  img.origin = to_vec3(lo);
  for (int a = 0; a < 3; ++a)
    img.size[a] = static_cast<int>(std::ceil((hi[a] - lo[a]) / params.spacing_mm)) + 1;

  const vtkSmartPointer<vtkPolyData> poly = detail::vtk_polydata(mesh);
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
