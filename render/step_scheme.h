#pragma once
// The one integration scheme both renderers follow (the GLSL in shaders/raycast.frag
// mirrors it line by line):
//
// Each visible interval [a, b] of a ray is cut into n = ceil((b - a) / dx) steps of
// length dx, the last one shortened to the true remaining length; each step is sampled
// at its midpoint and composited front to back with premultiplied colour:
//   alpha = 1 - exp(-tau * ds),  C += T * colour * alpha,  T *= 1 - alpha.
// The first and last step of an interval are weighted by their true length, so a clip
// surface does not move with the sampling distance.
#include <algorithm>
#include <cmath>

namespace incise {

template <class Visit>
inline void forEachStep(double a, double b, double dx, Visit&& visit) {
  if (!(b > a)) return;
  const double len = b - a;
  const long n = std::max(1L, long(std::ceil(len / dx - 1e-9)));
  for (long s = 0; s < n; ++s) {
    const double t0 = a + double(s) * dx;
    const double ds = (s == n - 1) ? (b - t0) : dx;
    if (!visit(t0 + 0.5 * ds, ds)) return;  // visit returns false to stop (early termination)
  }
}

}  // namespace incise
