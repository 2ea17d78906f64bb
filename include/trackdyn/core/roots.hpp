#pragma once
// Safeguarded Newton iteration on a bracket: quadratic near the root, never leaves [lo, hi],
// falls back to bisection when a Newton step would. f(x) returns {value, derivative}.
#include <algorithm>
#include <cmath>
#include <utility>

namespace trackdyn {

struct RootResult {
  double x;
  int iterations;
  bool converged;
};

// Requires f(lo) and f(hi) of opposite sign (or zero). Stops after a Newton step no larger than
// `xtol` (absolute): the returned point is then accurate to about xtol^2 times the curvature scale.
template <class F>
RootResult newton_bracketed(F&& f, double lo, double hi, double x0, double xtol, int max_iter = 100) {
  auto [flo, dlo] = f(lo);
  (void)dlo;
  if (flo == 0.0) return {lo, 0, true};
  const bool rising = flo < 0.0;  // orientation so that f(lo) < 0 <= f(hi)
  double x = (x0 > lo && x0 < hi) ? x0 : 0.5 * (lo + hi);
  for (int it = 1; it <= max_iter; ++it) {
    auto [fx, dfx] = f(x);
    if (fx == 0.0) return {x, it, true};
    if ((fx < 0.0) == rising) lo = x;
    else hi = x;
    double next = x - fx / dfx;
    if (std::abs(next - x) <= xtol) return {std::clamp(next, lo, hi), it, true};
    const bool newton = next > lo && next < hi && std::isfinite(next);
    if (!newton) next = 0.5 * (lo + hi);
    const double step = std::abs(next - x);
    x = next;
    if ((newton && step <= xtol) || hi - lo <= 1e-3 * xtol) return {x, it, true};
  }
  return {x, max_iter, false};
}

}  // namespace trackdyn
