// Meshes through VTK: every format, RAS conversion, bad files.
#include <gtest/gtest.h>

#include "support/hostile_files.hpp"

#include <cmath>
#include <fstream>

#include "core/error.hpp"
#include "core/mesh_measures.hpp"
#include "io/mesh_io.hpp"
#include "support/temp_dir.hpp"

namespace rvmedial {
namespace {

using testing::TempDir;

// A regular octahedron: 6 vertices, 8 outward triangles.
TriangleMesh octahedron() {
  TriangleMesh m;
  m.vertices.resize(6, 3);
  m.vertices << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1;
  m.triangles.resize(8, 3);
  m.triangles << 0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5;
  return m;
}

void write_obj(const TriangleMesh& m, const std::filesystem::path& path) {
  std::ofstream out(path);
  for (Eigen::Index i = 0; i < m.vertices.rows(); ++i)
    out << "v " << m.vertices(i, 0) << ' ' << m.vertices(i, 1) << ' ' << m.vertices(i, 2) << '\n';
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t)
    out << "f " << m.triangles(t, 0) + 1 << ' ' << m.triangles(t, 1) + 1 << ' '
        << m.triangles(t, 2) + 1 << '\n';
}

// ASCII STL stores each triangle's corners separately; reading must merge them.
void write_stl(const TriangleMesh& m, const std::filesystem::path& path) {
  std::ofstream out(path);
  out << "solid t\n";
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) {
    out << "facet normal 0 0 0\nouter loop\n";
    for (int c = 0; c < 3; ++c) {
      const auto v = m.vertices.row(m.triangles(t, c));
      out << "vertex " << v(0) << ' ' << v(1) << ' ' << v(2) << '\n';
    }
    out << "endloop\nendfacet\n";
  }
  out << "endsolid t\n";
}

std::string input_error(const std::filesystem::path& path) {
  try {
    io::read_mesh(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MeshIO, ObjAndStlGiveTheSameClosedMesh) {
  TempDir dir;
  write_obj(octahedron(), dir / "o.obj");
  write_stl(octahedron(), dir / "o.stl");
  for (const char* name : {"o.obj", "o.stl"}) {
    const MeshMeasures m = measure_mesh(io::read_mesh(dir / name));
    EXPECT_EQ(m.vertices, 6) << name;
    EXPECT_EQ(m.triangles, 8) << name;
    EXPECT_TRUE(m.closed()) << name;
    EXPECT_NEAR(std::abs(m.volume_mm3), 4.0 / 3.0, 1e-9) << name;
  }
}

TEST(MeshIO, VtpRoundTripAndArrays) {
  TempDir dir;
  const TriangleMesh m = octahedron();
  io::PolyDataContent c;
  c.mesh = m;
  c.point_data.push_back({"region", {0, 1, 2, 3, 4, 5}, 1, true});
  io::write_vtp(c, dir / "o.vtp");
  const TriangleMesh back = io::read_mesh(dir / "o.vtp");
  // Point merging may renumber vertices; the geometry is the same.
  const MeshMeasures a = measure_mesh(back), b = measure_mesh(m);
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_NEAR(a.volume_mm3, b.volume_mm3, 1e-12);
  EXPECT_NEAR((a.centroid - b.centroid).norm(), 0, 1e-12);
}

TEST(MeshIO, ExampleHeartLegacyVtkIsClosed) {
  const MeshMeasures m =
      measure_mesh(io::read_mesh(RVMEDIAL_EXAMPLE_DIR "/meshes_closed/phase_000.vtk"));
  EXPECT_EQ(m.vertices, 1878);
  EXPECT_EQ(m.triangles, 3752);
  EXPECT_TRUE(m.closed());
  EXPECT_NEAR(m.volume_ml(), 170.10, 0.01);
}

TEST(MeshIO, RasCoordinatesAreConvertedToLps) {
  TempDir dir;
  write_obj(octahedron(), dir / "o.obj");
  TriangleMesh shifted = octahedron();
  shifted.vertices.rowwise() += Eigen::RowVector3d(10, 20, 30);
  write_obj(shifted, dir / "s.obj");
  io::MeshReadParams ras;
  ras.space = io::CoordinateSpace::RAS;
  const TriangleMesh m = io::read_mesh(dir / "s.obj", ras);
  const Eigen::RowVector3d centre = m.vertices.colwise().mean();
  EXPECT_NEAR((centre - Eigen::RowVector3d(-10, -20, 30)).norm(), 0, 1e-9);
  EXPECT_GT(measure_mesh(m).volume_mm3, 0);  // negating two axes keeps the orientation
}

TEST(MeshIO, BadFilesGiveClearErrors) {
  TempDir dir;
  EXPECT_NE(input_error(dir / "none.stl").find("no such file"), std::string::npos);
  std::ofstream(dir / "junk.vtp") << "<VTKFile type=\"PolyData\"><broken";
  EXPECT_NE(input_error(dir / "junk.vtp").find("junk.vtp"), std::string::npos);
  std::ofstream(dir / "empty.obj") << "# nothing here\n";
  EXPECT_NE(input_error(dir / "empty.obj").find("no triangles"), std::string::npos);
  TriangleMesh nan = octahedron();
  nan.vertices(2, 1) = std::nan("");
  io::PolyDataContent c;
  c.mesh = nan;
  io::write_vtp(c, dir / "nan.vtp");
  EXPECT_NE(input_error(dir / "nan.vtp").find("non-finite"), std::string::npos);
  std::ofstream(dir / "text.ply") << "hello\n";
  EXPECT_FALSE(input_error(dir / "text.ply").empty());
}

// Our PLY reader against VTK's OBJ reader on the same mesh: the same points and triangles,
// from ASCII and from binary PLY.
TEST(MeshIO, PlyReadsAsTheSameMeshAsObj) {
  testing::TempDir dir;
  const testing::SmallMesh m = testing::small_ellipsoid(2);
  std::ofstream(dir / "m.obj", std::ios::binary) << testing::obj(m);
  std::ofstream(dir / "a.ply", std::ios::binary) << testing::ply_ascii(m);
  std::ofstream(dir / "b.ply", std::ios::binary) << testing::ply_binary(m);
  const TriangleMesh ref = io::read_mesh(dir / "m.obj");
  ASSERT_EQ(ref.triangles.rows(), static_cast<Eigen::Index>(m.f.size()));
  for (const char* name : {"a.ply", "b.ply"}) {
    SCOPED_TRACE(name);
    const TriangleMesh got = io::read_mesh(dir / name);
    ASSERT_EQ(got.vertices.rows(), ref.vertices.rows());
    ASSERT_EQ(got.triangles, ref.triangles);
    EXPECT_LT((got.vertices - ref.vertices).cwiseAbs().maxCoeff(), 1e-5);  // ASCII: 6 digits
  }
}

}  // namespace
}  // namespace rvmedial
