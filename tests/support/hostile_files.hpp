// Makers of good and damaged input files, as bytes, for the hostile-input tests: a small
// closed mesh in every mesh format, and label volumes as NIfTI and MetaImage with headers
// written field by field. Nothing is committed as a blob; each test makes what it needs.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <vector>

namespace rvmedial::testing {

struct SmallMesh {
  std::vector<std::array<float, 3>> v;
  std::vector<std::array<int, 3>> f;
};

// An ellipsoid (20 x 16 x 12 mm semi-axes), an octahedron subdivided `levels` times.
inline SmallMesh small_ellipsoid(int levels = 3) {
  SmallMesh m;
  std::vector<std::array<double, 3>> p = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                          {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  m.f = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto middle = [&](int a, int b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      std::array<double, 3> q;
      double n = 0;
      for (int k = 0; k < 3; ++k) {
        q[k] = (p[a][k] + p[b][k]) / 2;
        n += q[k] * q[k];
      }
      for (double& x : q) x /= std::sqrt(n);
      p.push_back(q);
      return mid[key] = static_cast<int>(p.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& t : m.f) {
      const int ab = middle(t[0], t[1]), bc = middle(t[1], t[2]), ca = middle(t[2], t[0]);
      next.push_back({t[0], ab, ca});
      next.push_back({ab, t[1], bc});
      next.push_back({ca, bc, t[2]});
      next.push_back({ab, bc, ca});
    }
    m.f = next;
  }
  for (const auto& q : p)
    m.v.push_back({static_cast<float>(20 * q[0]), static_cast<float>(16 * q[1]),
                   static_cast<float>(12 * q[2])});
  return m;
}

template <typename T>
void put(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof v);
}

inline std::string ply_binary(const SmallMesh& m) {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(m.v.size()) +
      "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
      std::to_string(m.f.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : m.v)
    for (float x : v) put(s, x);
  for (const auto& f : m.f) {
    put(s, std::uint8_t{3});
    for (int i : f) put(s, std::int32_t{i});
  }
  return s;
}

inline std::string ply_ascii(const SmallMesh& m) {
  std::string s = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(m.v.size()) +
                  "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                  std::to_string(m.f.size()) +
                  "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : m.v)
    s += std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) + "\n";
  for (const auto& f : m.f)
    s += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) +
         "\n";
  return s;
}

inline std::string obj(const SmallMesh& m) {
  std::string s;
  for (const auto& v : m.v)
    s += "v " + std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) +
         "\n";
  for (const auto& f : m.f)
    s += "f " + std::to_string(f[0] + 1) + " " + std::to_string(f[1] + 1) + " " +
         std::to_string(f[2] + 1) + "\n";
  return s;
}

inline std::string legacy_vtk(const SmallMesh& m) {
  std::string s = "# vtk DataFile Version 3.0\nmesh\nASCII\nDATASET POLYDATA\nPOINTS " +
                  std::to_string(m.v.size()) + " float\n";
  for (const auto& v : m.v)
    s += std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) + "\n";
  s += "POLYGONS " + std::to_string(m.f.size()) + " " + std::to_string(4 * m.f.size()) + "\n";
  for (const auto& f : m.f)
    s += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) +
         "\n";
  return s;
}

inline std::string stl_binary(const SmallMesh& m) {
  std::string s(80, ' ');
  put(s, static_cast<std::uint32_t>(m.f.size()));
  for (const auto& f : m.f) {
    for (int k = 0; k < 3; ++k) put(s, 0.0f);
    for (int i : f)
      for (float x : m.v[static_cast<std::size_t>(i)]) put(s, x);
    s.append(2, '\0');
  }
  return s;
}

// A uint8 NIfTI-1 volume (n+1, uncompressed) of n^3 voxels at `spacing` mm holding a ball of
// radius n/2.4 voxels.
inline std::string nifti_ball(int n, float spacing) {
  std::string h(352, '\0');
  auto at = [&](int off, auto v) { std::memcpy(&h[static_cast<std::size_t>(off)], &v, sizeof v); };
  at(0, std::int32_t{348});
  const std::int16_t dims[8] = {3,
                                static_cast<std::int16_t>(n),
                                static_cast<std::int16_t>(n),
                                static_cast<std::int16_t>(n),
                                1,
                                1,
                                1,
                                1};
  for (int i = 0; i < 8; ++i) at(40 + 2 * i, dims[i]);
  at(70, std::int16_t{2});
  at(72, std::int16_t{8});
  const float pix[8] = {1, spacing, spacing, spacing, 1, 1, 1, 1};
  for (int i = 0; i < 8; ++i) at(76 + 4 * i, pix[i]);
  at(108, 352.0f);
  std::memcpy(&h[344], "n+1\0", 4);
  std::string vox(static_cast<std::size_t>(n) * n * n, '\0');
  const double c = (n - 1) / 2.0, r = n / 2.4;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        if ((i - c) * (i - c) + (j - c) * (j - c) + (k - c) * (k - c) < r * r)
          vox[(static_cast<std::size_t>(k) * n + j) * n + i] = 1;
  return h + vox;
}

// The same NIfTI with pixdim[axis] (1..3) set to `value`.
inline std::string with_pixdim(std::string nii, int axis, float value) {
  std::memcpy(&nii[static_cast<std::size_t>(76 + 4 * axis)], &value, 4);
  return nii;
}

// An uncompressed MetaImage of the NIfTI ball's voxels with header fields as given.
inline std::string metaimage(const std::string& nii, int n, const std::string& matrix,
                             const std::string& spacing, bool dim_size = true) {
  std::string s =
      "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = "
      "False\nCompressedData = False\nTransformMatrix = " +
      matrix + "\nOffset = 0 0 0\nElementSpacing = " + spacing + "\n";
  if (dim_size)
    s +=
        "DimSize = " + std::to_string(n) + " " + std::to_string(n) + " " + std::to_string(n) + "\n";
  s += "ElementType = MET_UCHAR\nElementDataFile = LOCAL\n";
  return s + nii.substr(352);
}

}  // namespace rvmedial::testing
