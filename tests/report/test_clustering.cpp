// The viewer's vertex clustering against VTK's vtkQuadricClustering in the same settings
// (UseInputPoints, UseInternalTriangles off, CopyCellData): the same vertices, triangles and
// values on a heart phase's surface and medial axis, and on a grid so fine that VTK's
// AutoAdjustNumberOfDivisions coarsens it.
#include <gtest/gtest.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkQuadricClustering.h>

#include <algorithm>
#include <cmath>

#include "core/vtk_bridge.hpp"
#include "io/image_io.hpp"
#include "medial/medial.hpp"
#include "report/clustering.hpp"
#include "scaffold/scaffold.hpp"
#include "surface/surface.hpp"
#include "voronoi/voronoi.hpp"

namespace rvmedial::report_detail {
namespace {

// VTK's filter on the same mesh and one value per triangle, as a Part.
Part vtk_clustering(const TriangleMesh& mesh, const std::vector<double>& value, double cell_mm) {
  const vtkSmartPointer<vtkPolyData> in = detail::vtk_polydata(mesh);
  vtkNew<vtkDoubleArray> a;
  a->SetName("value");
  for (double v : value) a->InsertNextValue(v);
  in->GetCellData()->AddArray(a);
  double b[6];
  in->GetBounds(b);
  vtkNew<vtkQuadricClustering> cluster;
  cluster->SetInputData(in);
  cluster->SetNumberOfDivisions(std::max(1, static_cast<int>(std::ceil((b[1] - b[0]) / cell_mm))),
                                std::max(1, static_cast<int>(std::ceil((b[3] - b[2]) / cell_mm))),
                                std::max(1, static_cast<int>(std::ceil((b[5] - b[4]) / cell_mm))));
  cluster->CopyCellDataOn();
  cluster->UseInputPointsOn();
  cluster->UseInternalTrianglesOff();
  cluster->Update();
  vtkPolyData* o = cluster->GetOutput();
  Part out;
  for (vtkIdType i = 0; i < o->GetNumberOfPoints(); ++i) {
    double p[3];
    o->GetPoint(i, p);
    for (double x : p) out.positions.push_back(static_cast<float>(x));
  }
  vtkCellArray* cells = o->GetPolys();
  const vtkIdType* ids = nullptr;
  vtkIdType n = 0;
  vtkDataArray* values = o->GetCellData()->GetArray("value");
  vtkIdType c = 0;
  for (cells->InitTraversal(); cells->GetNextCell(n, ids); ++c) {
    for (int k = 0; k < 3; ++k) out.triangles.push_back(static_cast<std::uint32_t>(ids[k]));
    out.values["value"].push_back(static_cast<float>(values->GetTuple1(c)));
  }
  return out;
}

void expect_same(const TriangleMesh& mesh, double cell_mm) {
  std::vector<double> value(static_cast<std::size_t>(mesh.triangles.rows()));
  for (std::size_t t = 0; t < value.size(); ++t) value[t] = static_cast<double>(t);  // its source
  const Part ours = cluster_vertices(mesh, {{"value", value}}, cell_mm);
  const Part vtk = vtk_clustering(mesh, value, cell_mm);
  ASSERT_GT(vtk.triangles.size(), 300u);
  EXPECT_LT(vtk.triangles.size(), 3 * static_cast<std::size_t>(mesh.triangles.rows()) / 4);
  EXPECT_EQ(ours.triangles, vtk.triangles);
  EXPECT_EQ(ours.values.at("value"), vtk.values.at("value"));
  ASSERT_EQ(ours.positions.size(), vtk.positions.size());
  std::size_t moved = 0;
  for (std::size_t i = 0; i < ours.positions.size(); ++i)
    moved += ours.positions[i] != vtk.positions[i];
  EXPECT_EQ(moved, 0u) << "of " << ours.positions.size() << " coordinates";
}

struct HeartPhase {
  TriangleMesh surface, medial;
};

const HeartPhase& heart() {
  static const HeartPhase h = [] {
    const LabelImage img =
        io::read_label_phases(RVMEDIAL_EXAMPLE_DIR "/labels_0p39x0p39x5mm/phase_009.nii.gz")
            .front();
    HeartPhase out;
    out.surface = surface(img).mesh;
    const Scaffold s = scaffold(medial(voronoi(out.surface), out.surface), out.surface);
    out.medial = triangulate(s.complex);
    return out;
  }();
  return h;
}

TEST(Report, ClusteringIsVtks) {
  expect_same(heart().surface, 2.0);  // the report's cells
  expect_same(heart().medial, 1.5);
  expect_same(heart().surface, 6.0);
  // 0.7 mm cells: more than twice as many as the surface has vertices, so that VTK coarsens
  // the grid (AutoAdjustNumberOfDivisions).
  const TriangleMesh& s = heart().surface;
  const Eigen::RowVector3d extent =
      s.vertices.colwise().maxCoeff() - s.vertices.colwise().minCoeff();
  ASSERT_GT(std::ceil(extent[0] / 0.7) * std::ceil(extent[1] / 0.7) * std::ceil(extent[2] / 0.7),
            2.0 * static_cast<double>(s.vertices.rows()));
  expect_same(s, 0.7);
  EXPECT_TRUE(cluster_vertices(TriangleMesh{}, {}, 1.0).triangles.empty());
  // Cells far below the sampling: the grid is brought back to about twice the vertex count,
  // as VTK's is (0.01 mm: 10^11 cells before), and a cell count that would overflow a 64-bit
  // integer (1e-9 mm) ends the same way.
  expect_same(s, 0.01);
  const Part fine = cluster_vertices(s, {}, 1e-9);
  EXPECT_EQ(fine.triangles, cluster_vertices(s, {}, 1e-6).triangles);
  EXPECT_GT(fine.triangles.size(), 0u);
}

}  // namespace
}  // namespace rvmedial::report_detail
