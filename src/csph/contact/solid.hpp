#pragma once
// REFERENCES: physics-notes.md section 3 (contact SPH for solids, PROPOSED design: normal part
// with p^R = -e.sigma.e in the same Riemann solver, tangential option B = acoustic shear problem
// with Z^s = rho c_S, as GIZMO's solids/elastic_stress_tensor_force.h); docs/strength.md section
// "Contact traction of solids"; docs/equations.md E54-E57.
//
// Point-wise tangential (shear) contact problem of one pair, given the tangential tractions
// t_k = (S_k.e)_tau and tangential velocities v_k,tau of both sides (E55):
//   v*_tau = (Z_L v_L + Z_R v_R - t_L + t_R)/(Z_L + Z_R)
//   t*_tau = (t_L Z_R + t_R Z_L + Z_L Z_R dv)/(Z_L + Z_R),  dv = limited jump (E56)
// The jump dv is v_R,tau - v_L,tau less the part a linear velocity field explains, limited by
// minmod: for rigid rotation or uniform strain the shear problem adds no dissipation.
// A side without strength has Z = 0 and t = 0, so t*_tau = 0: a fluid contact is free slip.
#include <algorithm>
#include <cmath>

#include "csph/core/vec3.hpp"

namespace csph::contact {

struct ShearStar {
  Vec3 v;  // contact tangential velocity v*_tau (perpendicular to e)
  Vec3 t;  // contact tangential traction t*_tau (perpendicular to e), GPa
};

inline double minmod1(double a, double b) {
  if (a * b <= 0.0) return 0.0;
  return std::abs(a) < std::abs(b) ? a : b;
}

// Tangential part of a vector: a - (a.e) e.
inline Vec3 tangential(const Vec3& a, const Vec3& e) {
  return a - dot(a, e) * e;
}

// zl, zr: shear impedances sqrt(G rho) (>= 0, not both 0). vl, vr: tangential velocities;
// tl, tr: tangential tractions (S.e)_tau; dv_lin: tangential jump a linear velocity field
// predicts across the pair (0 for first order).
inline ShearStar shear_star(double zl, double zr, const Vec3& vl, const Vec3& vr, const Vec3& tl,
                            const Vec3& tr, const Vec3& dv_lin) {
  const double iz = 1.0 / (zl + zr);
  const Vec3 jump = vr - vl;
  const Vec3 dv{jump.x - minmod1(dv_lin.x, jump.x), jump.y - minmod1(dv_lin.y, jump.y),
                jump.z - minmod1(dv_lin.z, jump.z)};
  ShearStar s;
  s.v = iz * (zl * vl + zr * vr - tl + tr);
  s.t = iz * (zr * tl + zl * tr + (zl * zr) * dv);
  return s;
}

}  // namespace csph::contact
