#pragma once
// REFERENCES: docs/equations.md (E115-E116); docs/verification.md ("Imploding lead shells").
// A smoothing length that follows the particle arrangement (run.h_adapt = "shape").
//
// The kernel moment M_i = sum_j V_j r_ij |W'| e (x) e of the corrected gradients (E34) is I where
// the support is full and isotropic. Where the arrangement is stretched along one direction (the
// radial layers of a converging shell drawn apart, a thin sheet) its smallest eigenvalue falls:
// the support no longer reaches the next layer along that direction. The shape
//   q_i = lambda_min(M_i) / lambda_max(M_i)  in [0, 1]                                    (E115)
// measures it, and an evolved scale s_i >= 1 of the smoothing length,
//   h_i = h_factor s_i (m_i / rho_i)^(1/3),                                               (E116a)
// grows by a factor (1 + r) per step while q_i < q_grow, up to s_max, and shrinks by it while
// q_i > q_shrink, down to 1; between the two it is kept (a hysteresis band, so that s does not
// flicker):
//   s_i <- min(s_max, s_i (1 + r))  if q_i < q_grow;  max(1, s_i / (1 + r))  if q_i > q_shrink.
//                                                                                         (E116b)
// The rule is this project's design (no source gives one); its parameters are deck keys.
#include <algorithm>
#include <cmath>
#include <numbers>

namespace csph {

struct AdaptiveH {
  double grow_below = 0.5;    // q_grow of E116b
  double shrink_above = 0.8;  // q_shrink of E116b
  double max_scale = 2.0;     // s_max
  double rate = 0.05;         // r, per step
};

// E115 for the symmetric matrix m = (xx yy zz xy yz zx): the ratio of its smallest to its largest
// eigenvalue (the closed form for symmetric 3x3 matrices, eigenvalues q + 2 p cos(phi + 2 pi k/3)
// of B = (M - q I) / p); 0 where the largest is not positive, 1 for a multiple of I.
inline double moment_shape(const double m[6]) {
  const double xx = m[0], yy = m[1], zz = m[2], xy = m[3], yz = m[4], zx = m[5];
  const double q = (xx + yy + zz) / 3.0;
  const double off = xy * xy + yz * yz + zx * zx;
  const double dx = xx - q, dy = yy - q, dz = zz - q;
  const double p2 = (dx * dx + dy * dy + dz * dz + 2.0 * off) / 6.0;
  if (!(q > 0)) return 0.0;
  if (p2 <= 1e-28 * q * q) return 1.0;
  const double p = std::sqrt(p2);
  // det(B) / 2 = cos(3 phi)
  const double bx = dx / p, by = dy / p, bz = dz / p, bxy = xy / p, byz = yz / p, bzx = zx / p;
  const double det =
      bx * (by * bz - byz * byz) - bxy * (bxy * bz - byz * bzx) + bzx * (bxy * byz - by * bzx);
  const double phi = std::acos(std::clamp(0.5 * det, -1.0, 1.0)) / 3.0;
  const double lmax = q + 2.0 * p * std::cos(phi);
  const double lmin = q + 2.0 * p * std::cos(phi + 2.0 * std::numbers::pi / 3.0);
  if (!(lmax > 0)) return 0.0;
  return std::clamp(lmin / lmax, 0.0, 1.0);
}

// E116b: the scale after one step with shape q.
inline double adapt_scale(double s, double q, const AdaptiveH& a) {
  if (q < a.grow_below) return std::min(a.max_scale, s * (1.0 + a.rate));
  if (q > a.shrink_above) return std::max(1.0, s / (1.0 + a.rate));
  return s;
}

}  // namespace csph
