// A sum of angles in [0, pi], each given by its (cos, sin) up to a positive factor, as the
// argument of their product plus the whole turns it makes: one atan2 for the whole sum
// instead of one per angle. A turn is exactly a move of the product from the lower
// half-plane (arguments in [pi, 2 pi)) into the upper one, since no step adds more than pi;
// rounding near the axis can move a turn from one step to the next, never change the total.
#pragma once
#include <algorithm>
#include <cmath>

namespace rvmedial {

class AngleSum {
 public:
  // Adds the angle of the vector (c, s), s >= 0; (0, 0) adds nothing, as atan2(0, 0) = 0.
  void add(double c, double s) {
    if (c == 0 && s == 0) return;
    const bool was_lower = lower();
    const double re = re_ * c - im_ * s, im = re_ * s + im_ * c;
    re_ = re;
    im_ = im;
    if (was_lower && !lower()) ++turns_;
    // Kept away from overflow and underflow (scaled by a power of two: exact).
    const double size = std::max(std::abs(re_), std::abs(im_));
    if (size > 1e100 || size < 1e-100) {
      int e = 0;
      std::frexp(size, &e);
      re_ = std::ldexp(re_, -e);
      im_ = std::ldexp(im_, -e);
    }
  }
  double total() const {
    double arg = std::atan2(im_, re_);
    if (arg < 0) arg += 2 * M_PI;
    return 2 * M_PI * turns_ + arg;
  }

 private:
  bool lower() const { return im_ < 0 || (im_ == 0 && re_ < 0); }
  double re_ = 1, im_ = 0;
  int turns_ = 0;
};

}  // namespace rvmedial
