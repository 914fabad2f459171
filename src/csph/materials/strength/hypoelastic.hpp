#pragma once
// REFERENCES: physics-notes.md section 3 ("Stress": Jaumann rate and radial return to the von
// Mises limit sigma_d(P, D)); docs/strength.md (S1-S5).
//   L = grad v (L[i][j] = dv_i/dx_j),  D = sym(L),  W = skew(L) = (L - L^T)/2
//   dS/dt = 2G dev(D) + W S - S W                                 (Jaumann objective rate, S1)
//   sigma_eq   = sqrt(3/2 S:S)                                    (von Mises equivalent stress, S2)
//   eps_dot_eq = sqrt(2/3 dev(D):dev(D))                          (equivalent strain rate, S3)
//   radial return: S <- S Y/sigma_eq if sigma_eq > Y,  d eps_p = (sigma_eq - Y)/(3G)      (S4)
//   plastic work per unit mass dw = Y d eps_p / rho                                        (S5)
// Point-wise functions of values; no allocation, no loops over particles. Units: GPa, 1/us, us.
#include <algorithm>
#include <cmath>

#include "csph/core/vec3.hpp"

namespace csph::strength {

namespace detail {

inline Tensor3 full(const SymTensor3& s) {
  Tensor3 t;
  t.m[0][0] = s.xx, t.m[1][1] = s.yy, t.m[2][2] = s.zz;
  t.m[0][1] = t.m[1][0] = s.xy;
  t.m[1][2] = t.m[2][1] = s.yz;
  t.m[2][0] = t.m[0][2] = s.zx;
  return t;
}

inline Tensor3 mul(const Tensor3& a, const Tensor3& b) {
  Tensor3 c;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      c.m[i][j] = a.m[i][0] * b.m[0][j] + a.m[i][1] * b.m[1][j] + a.m[i][2] * b.m[2][j];
  return c;
}

inline Tensor3 transpose(const Tensor3& a) {
  Tensor3 t;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) t.m[i][j] = a.m[j][i];
  return t;
}

}  // namespace detail

// Spin tensor W = (L - L^T)/2, returned as a full (antisymmetric) tensor.
inline Tensor3 spin(const Tensor3& L) {
  Tensor3 w;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) w.m[i][j] = 0.5 * (L.m[i][j] - L.m[j][i]);
  return w;
}

// W S - S W for symmetric S and antisymmetric W (symmetric result).
inline SymTensor3 spin_term(const SymTensor3& S, const Tensor3& W) {
  const Tensor3 ws = detail::mul(W, detail::full(S));
  // S W = (W^T S)^T = -(W S)^T, so W S - S W = WS + (WS)^T.
  return {2.0 * ws.m[0][0],        2.0 * ws.m[1][1],        2.0 * ws.m[2][2],
          ws.m[0][1] + ws.m[1][0], ws.m[1][2] + ws.m[2][1], ws.m[2][0] + ws.m[0][2]};
}

// Jaumann stress rate dS/dt = 2G dev(D) + W S - S W (S1).
inline SymTensor3 jaumann_rate(const SymTensor3& S, const Tensor3& L, double G) {
  return (2.0 * G) * L.sym().deviator() + spin_term(S, spin(L));
}

// Rotation Q = (I - A)^-1 (I + A) with A = (dt/2) W (Cayley transform, Hughes-Winget). For
// antisymmetric A with axial-vector norm theta, Q = I + 2 (A + A^2)/(1 + theta^2), which is exactly
// orthogonal and equals I + dt W + O(dt^2).
inline Tensor3 cayley_rotation(const Tensor3& W, double dt) {
  Tensor3 a;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a.m[i][j] = 0.5 * dt * W.m[i][j];
  const double th2 = a.m[0][1] * a.m[0][1] + a.m[1][2] * a.m[1][2] + a.m[2][0] * a.m[2][0];
  const Tensor3 a2 = detail::mul(a, a);
  const double f = 2.0 / (1.0 + th2);
  Tensor3 q;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) q.m[i][j] = (i == j ? 1.0 : 0.0) + f * (a.m[i][j] + a2.m[i][j]);
  return q;
}

// Advances the deviatoric stress by dt with the Jaumann rate (S1), incrementally objective:
//   S_{n+1} = dev[ Q S_n Q^T ] + 2G dt dev(D),   Q = cayley_rotation(W, dt).
// A pure rotation (D = 0) therefore keeps S:S exactly (to round-off) for any dt; the result is
// first order in the D term and second order in the rotation. The trace is removed so that S stays
// deviatoric to round-off.
inline SymTensor3 advance_deviatoric(const SymTensor3& S, const Tensor3& L, double G, double dt) {
  const Tensor3 q = cayley_rotation(spin(L), dt);
  const Tensor3 r = detail::mul(detail::mul(q, detail::full(S)), detail::transpose(q));
  const SymTensor3 rot{r.m[0][0],
                       r.m[1][1],
                       r.m[2][2],
                       0.5 * (r.m[0][1] + r.m[1][0]),
                       0.5 * (r.m[1][2] + r.m[2][1]),
                       0.5 * (r.m[2][0] + r.m[0][2])};
  return (rot + (2.0 * G * dt) * L.sym().deviator()).deviator();
}

// von Mises equivalent stress sqrt(3/2 S':S') of the deviator S' of S (S2).
inline double equivalent_stress(const SymTensor3& S) {
  return std::sqrt(1.5 * S.deviator().ddot());
}

// Equivalent strain rate sqrt(2/3 dev(D):dev(D)) (S3); equals |eps_dot| in incompressible
// uniaxial stress, and 2/3 |eps_dot| in uniaxial strain.
inline double equivalent_strain_rate(const SymTensor3& D) {
  return std::sqrt((2.0 / 3.0) * D.deviator().ddot());
}
inline double equivalent_strain_rate(const Tensor3& L) {
  return equivalent_strain_rate(L.sym());
}

struct ReturnResult {
  double dep = 0;          // equivalent plastic strain increment (sigma_trial - Y)/(3G) >= 0
  double sigma_trial = 0;  // equivalent stress before the return, GPa
  bool plastic = false;    // the trial state was outside the yield surface
};

// Radial return of the (trial) deviator S to the von Mises surface sigma_eq = Y (S4). Elastic
// states (sigma_eq <= Y) are left untouched. Y <= 0 sets S = 0 (no strength). G > 0 is required.
inline ReturnResult radial_return(SymTensor3& S, double Y, double G) {
  ReturnResult r;
  r.sigma_trial = equivalent_stress(S);
  const double y = std::max(Y, 0.0);
  if (r.sigma_trial <= y) return r;
  r.plastic = true;
  r.dep = (r.sigma_trial - y) / (3.0 * G);
  S *= y / r.sigma_trial;
  return r;
}

// Plastic work per unit mass of a radial return to Y with increment dep (S5), MJ/kg for GPa and
// g/cm^3. Informative: the contact-SPH energy equation already contains the full stress power, so
// this is a partition of de (heat), not an extra source.
inline double plastic_work_per_mass(double Y, double dep, double rho) {
  return std::max(Y, 0.0) * dep / rho;
}

}  // namespace csph::strength
