#include "surface/gaussian_resample.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.hpp"

namespace rvmedial {

namespace {

// The weights of one axis: output o is the sum over t < count[o] of
// weight[offset[o] + t] * input[first[o] + t].
struct AxisWeights {
  std::vector<int> first, count;
  std::vector<std::size_t> offset;
  std::vector<float> weight;
};

// Integral over [a, b] of (alpha + beta t) times the Gaussian density of sigma centred at x:
// with u = t - x, (alpha + beta x) (Phi(B) - Phi(A)) + beta sigma^2 (g(A) - g(B)).
double piece(double a, double b, double alpha, double beta, double x, double sigma) {
  const double A = a - x, B = b - x, r = 1.0 / (sigma * std::sqrt(2.0));
  const double cdf = 0.5 * (std::erf(B * r) - std::erf(A * r));
  const double norm = 1.0 / (sigma * std::sqrt(2.0 * M_PI));
  const double g = norm * (std::exp(-A * A * r * r) - std::exp(-B * B * r * r));
  return (alpha + beta * x) * cdf + beta * sigma * sigma * g;
}

AxisWeights axis_weights(int n, double s, int m, double h, double sigma) {
  AxisWeights w;
  w.first.resize(static_cast<std::size_t>(m));
  w.count.resize(static_cast<std::size_t>(m));
  w.offset.resize(static_cast<std::size_t>(m));
  const double reach = 4 * sigma + s;
  std::vector<double> local;
  for (int o = 0; o < m; ++o) {
    const double x = o * h;
    const int lo = std::max(0, static_cast<int>(std::floor((x - reach) / s)));
    const int hi = std::min(n - 1, static_cast<int>(std::ceil((x + reach) / s)));
    local.assign(static_cast<std::size_t>(hi - lo + 1), 0.0);
    for (int i = lo; i <= hi; ++i) {
      double& v = local[static_cast<std::size_t>(i - lo)];
      if (n == 1) {
        v = 1;
      } else if (sigma == 0) {
        v = std::max(0.0, 1.0 - std::abs(x - i * s) / s);
      } else {
        // The hat of sample i, rising on [(i-1)s, is] and falling on [is, (i+1)s]; the hats
        // of the end samples are halves, so the hats cover exactly the input's extent.
        if (i > 0) v += piece((i - 1) * s, i * s, -(i - 1), 1 / s, x, sigma);
        if (i < n - 1) v += piece(i * s, (i + 1) * s, i + 1, -1 / s, x, sigma);
      }
    }
    const double total = std::accumulate(local.begin(), local.end(), 0.0);
    if (!(total > 0)) throw Error("internal error: an output point outside the input grid");
    w.first[static_cast<std::size_t>(o)] = lo;
    w.count[static_cast<std::size_t>(o)] = hi - lo + 1;
    w.offset[static_cast<std::size_t>(o)] = w.weight.size();
    for (double v : local) w.weight.push_back(static_cast<float>(v / total));
  }
  return w;
}

// One separable pass along `axis`: dims[axis] becomes `m`. Every output value is one fixed
// sum, so the result does not depend on how the work is split.
std::vector<float> pass(const float* in, Size3& dims, int axis, int m, const AxisWeights& w) {
  const auto d0 = static_cast<std::size_t>(dims[0]), d1 = static_cast<std::size_t>(dims[1]),
             d2 = static_cast<std::size_t>(dims[2]);
  Size3 out_dims = dims;
  out_dims[static_cast<std::size_t>(axis)] = m;
  const auto mm = static_cast<std::size_t>(m);
  std::vector<float> out(static_cast<std::size_t>(out_dims[0]) * out_dims[1] * out_dims[2]);
  if (axis == 0) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, d1 * d2), [&](const auto& r) {
      for (std::size_t row = r.begin(); row < r.end(); ++row)
        for (std::size_t o = 0; o < mm; ++o) {
          const float* src = &in[row * d0 + static_cast<std::size_t>(w.first[o])];
          const float* wt = &w.weight[w.offset[o]];
          float acc = 0;
          for (int t = 0; t < w.count[o]; ++t) acc += wt[t] * src[t];
          out[row * mm + o] = acc;
        }
    });
  } else {
    // Axis 1: runs of d0 values, slabs over k. Axis 2: runs of d0 * d1 values, one slab.
    const std::size_t run = axis == 1 ? d0 : d0 * d1, slabs = axis == 1 ? d2 : 1,
                      n_in = axis == 1 ? d1 : d2;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, slabs * mm), [&](const auto& r) {
      for (std::size_t job = r.begin(); job < r.end(); ++job) {
        const std::size_t slab = job / mm, o = job % mm;
        float* dst = &out[(slab * mm + o) * run];
        std::fill(dst, dst + run, 0.0f);
        for (int t = 0; t < w.count[o]; ++t) {
          const float wt = w.weight[w.offset[o] + static_cast<std::size_t>(t)];
          const float* src = &in[(slab * n_in + static_cast<std::size_t>(w.first[o] + t)) * run];
          for (std::size_t x = 0; x < run; ++x) dst[x] += wt * src[x];
        }
      }
    });
  }
  dims = out_dims;
  return out;
}

}  // namespace

ScalarGrid gaussian_resample(const ScalarGrid& in, double spacing_mm,
                             const std::array<double, 3>& sigma_mm) {
  if (!(spacing_mm > 0) || !std::isfinite(spacing_mm))
    throw ParameterError("resampling spacing must be a positive number of mm");
  for (double s : sigma_mm)
    if (!(s >= 0) || !std::isfinite(s)) throw ParameterError("smoothing sigma must be >= 0 mm");
  if (in.values.size() != in.voxel_count() || in.voxel_count() == 0)
    throw Error("internal error: resampling a grid without values");
  ScalarGrid out;
  static_cast<GridGeometry&>(out) = in;
  out.spacing = {spacing_mm, spacing_mm, spacing_mm};
  std::array<AxisWeights, 3> w;
  for (int a = 0; a < 3; ++a) {
    const auto ua = static_cast<std::size_t>(a);
    out.size[ua] =
        static_cast<int>(std::floor((in.size[ua] - 1) * in.spacing[ua] / spacing_mm)) + 1;
    w[ua] = axis_weights(in.size[ua], in.spacing[ua], out.size[ua], spacing_mm, sigma_mm[ua]);
  }
  // The axes that shrink the data most go first, so the later passes have less to read.
  std::array<int, 3> order{0, 1, 2};
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return static_cast<double>(out.size[static_cast<std::size_t>(a)]) /
               in.size[static_cast<std::size_t>(a)] <
           static_cast<double>(out.size[static_cast<std::size_t>(b)]) /
               in.size[static_cast<std::size_t>(b)];
  });
  Size3 dims = in.size;
  const float* src = in.values.data();
  for (int a : order) {
    out.values =
        pass(src, dims, a, out.size[static_cast<std::size_t>(a)], w[static_cast<std::size_t>(a)]);
    src = out.values.data();
  }
  return out;
}

}  // namespace rvmedial
