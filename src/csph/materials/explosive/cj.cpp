// CJ state, unreacted Hugoniot (corrected Eq. 16) and Us-up descriptions; see cj.hpp.
#include "csph/materials/explosive/cj.hpp"

#include <cmath>

namespace csph::explosive {

namespace {

double denom(const JwlPhase& ph, double x) {
  return x / ph.omega() - 0.5 * (1.0 - x);
}

// d P_H / dx.
double hugoniot_dp(const JwlPhase& ph, double x) {
  const double n = ph.F(x) - ph.e0(), d = denom(ph, x);
  return (ph.dF(x) * d - n * (1.0 / ph.omega() + 0.5)) / (d * d);
}

// Proportional to d(D^2)/dx on the Hugoniot: < 0 on the strong branch, > 0 on the weak one.
double tangency(const JwlPhase& ph, double x) {
  return hugoniot_dp(ph, x) * (1.0 - x) + hugoniot_pressure(ph, x);
}

double us_of(const JwlPhase& ph, double x) {
  return std::sqrt(ph.v0() * hugoniot_pressure(ph, x) / (1.0 - x));
}

}  // namespace

double hugoniot_pressure(const JwlPhase& ph, double x) {
  return (ph.F(x) - ph.e0()) / denom(ph, x);
}

ShockPoint hugoniot_point(const JwlPhase& ph, double x) {
  ShockPoint r;
  r.x = x;
  r.p = hugoniot_pressure(ph, x);
  r.us = us_of(ph, x);
  r.up = r.us * (1.0 - x);
  return r;
}

double eq16_residual(const JwlPhase& solid, double x, double us, double f_factor) {
  const double w = solid.omega();
  return x * x - 2.0 * (1.0 + w) / (2.0 + w) * x + w / (2.0 + w) -
         f_factor * (2.0 * w / (2.0 + w)) * solid.v0() / (us * us) * (solid.F(1.0) - solid.F(x));
}

double eq16_shock_speed(const JwlPhase& solid, double x, double f_factor) {
  const double w = solid.omega();
  const double l = x * x - 2.0 * (1.0 + w) / (2.0 + w) * x + w / (2.0 + w);
  return std::sqrt(f_factor * (2.0 * w / (2.0 + w)) * solid.v0() * (solid.F(1.0) - solid.F(x)) / l);
}

CjState cj_state(const JwlPhase& g, double x_lo, double x_hi) {
  CjState r;
  constexpr int kScan = 400;
  int best = -1;
  double best_d2 = INFINITY;
  for (int i = 0; i <= kScan; ++i) {
    const double x = x_lo + (x_hi - x_lo) * i / kScan;
    const double d2 = g.v0() * hugoniot_pressure(g, x) / (1.0 - x);
    if (d2 > 0.0 && d2 < best_d2) {
      best_d2 = d2;
      best = i;
    }
  }
  r.iterations = kScan + 1;
  if (best <= 0 || best >= kScan) return r;  // minimum not inside the scan range
  double a = x_lo + (x_hi - x_lo) * (best - 1) / kScan,
         b = x_lo + (x_hi - x_lo) * (best + 1) / kScan;
  if (!(tangency(g, a) < 0.0 && tangency(g, b) > 0.0)) return r;
  for (int k = 0; k < 200 && b - a > 1e-16; ++k, ++r.iterations) {
    const double m = 0.5 * (a + b);
    (tangency(g, m) < 0.0 ? a : b) = m;
  }
  const double x = 0.5 * (a + b);
  r.x = x;
  r.p = hugoniot_pressure(g, x);
  r.d = us_of(g, x);
  r.rho = g.rho0() / x;
  r.u = r.d * (1.0 - x);
  r.c = r.d - r.u;
  const double e = 0.5 * r.p * (1.0 - x);
  r.E = e * g.v0();
  r.T = g.T_xe(x, e);
  r.c_eos = std::sqrt(g.c2_xT(x, r.T));
  r.ok = true;
  return r;
}

ShockPoint von_neumann_point(const JwlPhase& solid, double d) {
  double a = solid.omega() / (2.0 + solid.omega()) + 1e-9, b = 1.0 - 1e-12;  // U_s(a) > d > U_s(b)
  for (int k = 0; k < 200 && b - a > 1e-16; ++k) {
    const double m = 0.5 * (a + b);
    (us_of(solid, m) > d ? a : b) = m;
  }
  return hugoniot_point(solid, 0.5 * (a + b));
}

UsUp hugoniot_origin(const JwlPhase& ph) {
  // c0: the isentropic sound speed at the reference state (the x -> 1 limit of Eq. 16).
  const double T0 = ph.T_xe(1.0, 0.0);
  UsUp r;
  r.c = std::sqrt(ph.c2_xT(1.0, T0));
  // s0: Richardson extrapolation of chord slopes (U_s - c0)/u_p, which are O(h) accurate.
  auto chord = [&](double h) {
    const ShockPoint p = hugoniot_point(ph, 1.0 - h);
    return (p.us - r.c) / p.up;
  };
  const double h = 2e-4;
  r.s = 2.0 * chord(0.5 * h) - chord(h);
  return r;
}

UsUp hugoniot_fit(const JwlPhase& ph, double p_max, double dx) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (double x = 1.0 - dx; x > ph.omega() / (2.0 + ph.omega()); x -= dx) {
    const ShockPoint p = hugoniot_point(ph, x);
    if (p.p > p_max) break;
    if (!(p.p > 0.0)) continue;
    n += 1;
    sx += p.up;
    sy += p.us;
    sxx += p.up * p.up;
    sxy += p.up * p.us;
  }
  UsUp r;
  if (n < 2) return r;
  r.s = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  r.c = (sy - r.s * sx) / n;
  return r;
}

double hugoniot_up_at_slope(const JwlPhase& ph, double s) {
  const double dx = 1e-4;
  ShockPoint a = hugoniot_point(ph, 1.0 - dx), b = hugoniot_point(ph, 1.0 - 2 * dx);
  double prev = (b.us - a.us) / (b.up - a.up);
  for (double x = 1.0 - 3 * dx; x > ph.omega() / (2.0 + ph.omega()) + dx; x -= dx) {
    a = b;
    b = hugoniot_point(ph, x);
    const double sl = (b.us - a.us) / (b.up - a.up);
    if (sl <= s) {  // linear interpolation of the slope between the two chord midpoints
      const double t = (prev - s) / (prev - sl);
      return a.up + (t - 0.5) * (b.up - a.up);
    }
    prev = sl;
  }
  return NAN;
}

}  // namespace csph::explosive
