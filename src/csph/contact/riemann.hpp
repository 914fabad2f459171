#pragma once
// REFERENCES: physics-notes.md section 2 (acoustic contact solution) and section 4 (Dukowicz
// two-shock solver, closed form and case selection); Dukowicz, J. Comput. Phys. 61, 119 (1985);
// docs/equations.md (E20-E24).
// Pure 1-D Riemann solvers along the pair axis. Side L is particle i, side R is particle j, and
// u is the velocity component along e = (x_j - x_i)/r. Pressure is positive in compression.
#include <algorithm>
#include <cmath>

namespace csph::contact {

struct Side {
  double rho;  // density
  double u;    // velocity along the pair axis
  double p;    // pressure (or minus the normal stress for solids)
  double c;    // Eulerian sound speed (Us = c + s up)
  double s;    // Us-up slope, > 0
};

struct Star {
  double u;  // contact velocity
  double p;  // contact pressure
};

// Linear (acoustic) solution with impedances Z = rho c.
inline Star acoustic(const Side& L, const Side& R) {
  const double zl = L.rho * L.c, zr = R.rho * R.c;
  const double inv = 1.0 / (zl + zr);
  return {(zl * L.u + zr * R.u + L.p - R.p) * inv,
          (L.p * zr + R.p * zl - zl * zr * (R.u - L.u)) * inv};
}

// Two-shock Dukowicz solver: each side's wave curve is the parabola of the linear Us-up Hugoniot
// p - p_k = rho_k (c_k + s_k |du|) |du|, continued as a monotone parabola for rarefaction.
// The per-particle part of a side's wave curve: the vertex offsets c/(2s) and rho c^2/(4s) and
// the slope rho s (a pair loop computes them once per particle instead of once per pair).
struct DukowiczSide {
  double u_off;  // c / (2 s): u_max = u + u_off (left), u_min = u - u_off (right)
  double p_off;  // rho c^2 / (4 s): p_min = p - p_off
  double b;      // rho s
};

inline DukowiczSide dukowicz_side(double rho, double c, double s) {
  return {c / (2.0 * s), rho * c * c / (4.0 * s), rho * s};
}

// Left state (ul, pl), right state (ur, pr) with their per-particle parts.
inline Star dukowicz(double ul, double pl, const DukowiczSide& L, double ur, double pr,
                     const DukowiczSide& R) {
  const double umax = ul + L.u_off;
  const double umin = ur - R.u_off;
  const double plmin = pl - L.p_off;
  const double prmin = pr - R.p_off;
  const double bl = L.b, br = R.b;
  auto PL = [&](double u) { return plmin - bl * std::abs(u - umax) * (u - umax); };
  auto PR = [&](double u) { return prmin + br * std::abs(u - umin) * (u - umin); };

  const double u1 = std::min(umin, umax), u2 = std::max(umin, umax);
  const double dpl = plmin - prmin;
  const double d = br * bl * (umin - umax) * (umin - umax);
  double u;
  if (PL(u1) - PR(u1) <= 0.0) {  // root left of both vertices
    const double ap = (bl + br) * dpl;
    u = (bl * umax + br * umin - std::sqrt(std::max(0.0, -ap - d))) / (bl + br);
  } else if (PL(u2) - PR(u2) >= 0.0) {  // root right of both vertices
    const double ap = (bl + br) * dpl;
    u = (bl * umax + br * umin + std::sqrt(std::max(0.0, ap - d))) / (bl + br);
  } else {
    const double a = (br - bl) * (prmin - plmin);
    const double b = br * umin * umin - bl * umax * umax;
    const double c = br * umin - bl * umax;
    if (umin <= umax) {  // both sides compressed
      u = (b + prmin - plmin) / (c - std::sqrt(std::max(0.0, d - a)));
    } else {  // both sides expanded
      u = (b - prmin + plmin) / (c + std::sqrt(std::max(0.0, d + a)));
    }
  }
  return {u, 0.5 * (PL(u) + PR(u))};
}

inline Star dukowicz(const Side& L, const Side& R) {
  return dukowicz(L.u, L.p, dukowicz_side(L.rho, L.c, L.s), R.u, R.p,
                  dukowicz_side(R.rho, R.c, R.s));
}

enum class SolverKind { dukowicz, acoustic };

}  // namespace csph::contact
