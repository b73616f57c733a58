#include "surface/edt.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstddef>
#include <limits>

#include "core/error.hpp"

namespace rvmedial {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The lower envelope of the parabolas f[p] + (q - p)^2 over the samples p with a finite f,
// in index units, evaluated at every q: out[q] = min_p f[p] + (q - p)^2.
struct Envelope {
  std::vector<int> apex;       // the envelope's parabolas, left to right
  std::vector<double> starts;  // where each begins (the one after it ends)

  void operator()(const double* f, int n, double* out) {
    apex.resize(static_cast<std::size_t>(n));
    starts.resize(static_cast<std::size_t>(n) + 1);
    int k = -1;
    for (int q = 0; q < n; ++q) {
      if (f[q] == kInf) continue;
      const double lift = f[q] + static_cast<double>(q) * q;
      double start = -kInf;
      // Drop the parabolas that the new one undercuts from where they begin.
      while (k >= 0) {
        const int p = apex[static_cast<std::size_t>(k)];
        start = (lift - (f[p] + static_cast<double>(p) * p)) / (2.0 * (q - p));
        if (start > starts[static_cast<std::size_t>(k)]) break;
        --k;
      }
      ++k;
      apex[static_cast<std::size_t>(k)] = q;
      starts[static_cast<std::size_t>(k)] = k == 0 ? -kInf : start;
    }
    if (k < 0) {
      std::fill(out, out + n, kInf);
      return;
    }
    starts[static_cast<std::size_t>(k) + 1] = kInf;
    int j = 0;
    for (int q = 0; q < n; ++q) {
      while (starts[static_cast<std::size_t>(j) + 1] < q) ++j;
      const int p = apex[static_cast<std::size_t>(j)];
      out[q] = static_cast<double>(q - p) * (q - p) + f[p];
    }
  }
};

// Along axis 0 (contiguous rows) the function is 0 at seeds and infinite elsewhere: the
// squared distance to the nearest seed of the row, by a scan each way.
void rows(const GridGeometry& g, const unsigned char* seed, bool along, double* d2) {
  const int nx = g.size[0];
  const double s = g.spacing[0];
  const std::size_t n_rows = static_cast<std::size_t>(g.size[1]) * g.size[2];
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n_rows), [&](const auto& r) {
    for (std::size_t row = r.begin(); row < r.end(); ++row) {
      const unsigned char* in = seed + row * nx;
      double* out = d2 + row * nx;
      if (!along) {
        for (int i = 0; i < nx; ++i) out[i] = in[i] ? 0.0 : kInf;
        continue;
      }
      int last = -1;
      for (int i = 0; i < nx; ++i) {
        if (in[i]) last = i;
        out[i] = last < 0 ? kInf : i - last;
      }
      last = -1;
      for (int i = nx - 1; i >= 0; --i) {
        if (in[i]) last = i;
        if (last >= 0) out[i] = std::min(out[i], static_cast<double>(last - i));
        out[i] = out[i] == kInf ? kInf : (out[i] * s) * (out[i] * s);
      }
    }
  });
}

// Along axis 1 or 2: every line of that axis through the envelope of its values so far.
void columns(const GridGeometry& g, int axis, double* d2) {
  const int nx = g.size[0], n = g.size[static_cast<std::size_t>(axis)];
  const double s2 =
      g.spacing[static_cast<std::size_t>(axis)] * g.spacing[static_cast<std::size_t>(axis)];
  const std::size_t stride =
      axis == 1 ? static_cast<std::size_t>(nx) : static_cast<std::size_t>(nx) * g.size[1];
  const int planes = axis == 1 ? g.size[2] : g.size[1];
  tbb::parallel_for(tbb::blocked_range<int>(0, planes), [&](const auto& r) {
    Envelope envelope;
    std::vector<double> f(static_cast<std::size_t>(n)), out(static_cast<std::size_t>(n));
    for (int plane = r.begin(); plane < r.end(); ++plane)
      for (int i = 0; i < nx; ++i) {
        const std::size_t base = axis == 1 ? g.index(i, 0, plane) : g.index(i, plane, 0);
        for (int q = 0; q < n; ++q) f[static_cast<std::size_t>(q)] = d2[base + q * stride] / s2;
        envelope(f.data(), n, out.data());
        for (int q = 0; q < n; ++q) d2[base + q * stride] = out[static_cast<std::size_t>(q)] * s2;
      }
  });
}

}  // namespace

void squared_distances(const GridGeometry& grid, const std::vector<unsigned char>& seed,
                       const std::array<bool, 3>& axes, std::vector<double>& d2) {
  if (seed.size() != grid.voxel_count())
    throw Error("internal error: a distance transform's mask does not fit its grid");
  d2.resize(seed.size());  // every value is written by the first pass
  if (d2.empty()) return;
  rows(grid, seed.data(), axes[0], d2.data());
  for (int a = 1; a < 3; ++a)
    if (axes[static_cast<std::size_t>(a)] && grid.size[static_cast<std::size_t>(a)] > 1)
      columns(grid, a, d2.data());
}

std::vector<double> squared_distances(const GridGeometry& grid,
                                      const std::vector<unsigned char>& seed,
                                      const std::array<bool, 3>& axes) {
  std::vector<double> d2;
  squared_distances(grid, seed, axes, d2);
  return d2;
}

}  // namespace rvmedial
