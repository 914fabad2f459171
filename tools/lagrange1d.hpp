#pragma once
// The 1-D Lagrangian scheme of E111 (docs/equations.md), shared by the references csph_det1d
// (tools/det1d.cpp) and csph_shell1d (tools/shell1d.cpp, E114). Not csph's scheme: velocities on
// the nodes, the state in the cells, a quadratic and a linear artificial viscosity, and a
// predictor-corrector step with the compatible energy update, so that sum m E + sum M u^2/2 is
// kept to round-off. Planar or spherical; node 0 at rest (a wall or the centre) or free; the outer
// node free. What a cell's state is (the EOS, a reaction, tensile failure) is the caller's.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

namespace csph::lagrange1d {

// Reads "--key value" pairs: `other(key, value)` first (true: consumed), else a finite number into
// the matching field of `keys`. usage(message) must not return.
template <class Other, std::size_t N>
void parse_numbers(int argc, char** argv, const std::pair<const char*, double*> (&keys)[N],
                   Other other, void (*usage)(const char*)) {
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) usage(("missing value after " + k).c_str());
    const std::string v = argv[++i];
    if (other(k, v)) continue;
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (!(end && *end == '\0' && std::isfinite(x)))
      usage((k + ": not a finite number: " + v).c_str());
    double* target = nullptr;
    for (const auto& [name, field] : keys)
      if (k == name) target = field;
    if (!target) usage(("unknown option " + k).c_str());
    *target = x;
  }
}

struct Mesh {
  const char* program = "";  // for the error messages
  bool spherical = true;     // else planar
  bool fixed_inner = true;   // node 0 at rest (a wall or the centre), else a free surface
  double cfl = 0.3, q_quad = 2.0, q_lin = 0.1;
  // Nodes 0..n: r, u. Cells 0..n-1: mass m, specific volume v, energy E, pressure p, sound speed
  // c, viscosity q.
  std::vector<double> r, u, m, v, E, p, c, q;

  int cells() const { return static_cast<int>(m.size()); }
  double area(double x) const { return spherical ? x * x : 1.0; }
  // Volume between radii a < b per unit solid angle (spherical) or area (planar).
  double shell_volume(double a, double b) const {
    return spherical ? (b * b * b - a * a * a) / 3.0 : b - a;
  }
  double node_mass(int i) const {
    const int n = cells();
    return 0.5 * ((i > 0 ? m[i - 1] : 0.0) + (i < n ? m[i] : 0.0));
  }
  double total_energy() const {
    double e = 0.0;
    for (int j = 0; j < cells(); ++j) e += m[j] * E[j];
    for (int i = 0; i <= cells(); ++i) e += 0.5 * node_mass(i) * u[i] * u[i];
    return e;
  }
  // Sound crossing of the thinnest cell, with the viscous signal speed.
  double time_step() const {
    double dt = 1e30;
    for (int j = 0; j < cells(); ++j)
      dt = std::min(
          dt, cfl * (r[j + 1] - r[j]) / (c[j] + 2.0 * q_quad * std::abs(u[j + 1] - u[j]) + 1e-12));
    return dt;
  }
};

namespace detail {
struct Scratch {
  std::vector<double> r_new, r_pred, u1, f0, f1, v1, p1, q1;
};
inline Scratch& scratch() {
  static Scratch s;
  return s;
}
}  // namespace detail

// One step of dt from time t. state(j, v, E, commit) returns cell j's pressure at specific volume
// v and energy E; with commit (the end of the step) it also stores the cell's sound speed in c[j]
// and whatever history the state has. The predictor's calls have commit = false.
template <class State>
void step(Mesh& M, double dt, double t, State&& state) {
  const int n = M.cells();
  detail::Scratch& w = detail::scratch();
  for (auto* a : {&w.r_new, &w.r_pred, &w.u1, &w.f0, &w.f1}) a->resize(n + 1);
  for (auto* a : {&w.v1, &w.p1, &w.q1}) a->resize(n);
  auto viscosity = [&](const std::vector<double>& uu, const std::vector<double>& vv,
                       std::vector<double>& qq) {
    for (int j = 0; j < n; ++j) {
      const double du = uu[j + 1] - uu[j];
      qq[j] = du < 0.0 ? (M.q_quad * du * du + M.q_lin * M.c[j] * (-du)) / vv[j] : 0.0;
    }
  };
  // F_i = A_i (P_{i-1} - P_i), P = p + q, P = 0 beyond a free surface; none on a node at rest.
  auto forces = [&](const std::vector<double>& rr, const std::vector<double>& pp,
                    const std::vector<double>& qq, std::vector<double>& ff) {
    ff[0] = M.fixed_inner ? 0.0 : M.area(rr[0]) * (0.0 - (pp[0] + qq[0]));
    for (int i = 1; i <= n; ++i)
      ff[i] = M.area(rr[i]) * ((pp[i - 1] + qq[i - 1]) - (i < n ? pp[i] + qq[i] : 0.0));
  };
  auto volume = [&](int j, const std::vector<double>& rr) {
    const double vol = M.shell_volume(rr[j], rr[j + 1]) / M.m[j];
    if (!(vol > 0.0) || (!M.fixed_inner && !(rr[j] > 0.0))) {
      std::fprintf(stderr, "%s: cell %d inverted%s at t = %g us\n", M.program, j,
                   M.fixed_inner ? "" : " or at the centre", t);
      std::exit(2);
    }
    return vol;
  };
  auto kick = [&](const std::vector<double>& f, int i) {
    return i == 0 && M.fixed_inner ? 0.0 : M.u[i] + dt * f[i] / M.node_mass(i);
  };
  viscosity(M.u, M.v, M.q);
  forces(M.r, M.p, M.q, w.f0);
  // Predictor.
  for (int i = 0; i <= n; ++i) {
    w.u1[i] = kick(w.f0, i);
    w.r_pred[i] = M.r[i] + 0.5 * dt * (M.u[i] + w.u1[i]);
  }
  for (int j = 0; j < n; ++j) {
    const double ub_in = 0.5 * (M.u[j] + w.u1[j]), ub_out = 0.5 * (M.u[j + 1] + w.u1[j + 1]);
    const double P = M.p[j] + M.q[j];
    const double e1 =
        M.E[j] - dt * P * (M.area(M.r[j + 1]) * ub_out - M.area(M.r[j]) * ub_in) / M.m[j];
    w.v1[j] = volume(j, w.r_pred);
    w.p1[j] = state(j, w.v1[j], e1, false);
  }
  viscosity(w.u1, w.v1, w.q1);
  forces(w.r_pred, w.p1, w.q1, w.f1);
  // Corrector: the step-mean of the two stages' forces, and their work per face.
  for (int i = 0; i <= n; ++i) w.f0[i] = 0.5 * (w.f0[i] + w.f1[i]);
  for (int i = 0; i <= n; ++i) {
    w.u1[i] = kick(w.f0, i);
    w.r_new[i] = M.r[i] + 0.5 * dt * (M.u[i] + w.u1[i]);
  }
  for (int j = 0; j < n; ++j) {
    const double ub_in = 0.5 * (M.u[j] + w.u1[j]), ub_out = 0.5 * (M.u[j + 1] + w.u1[j + 1]);
    // The cell's share of the face forces of both stages (the same terms as in forces()).
    const double w_out = 0.5 * (M.area(M.r[j + 1]) * (M.p[j] + M.q[j]) +
                                M.area(w.r_pred[j + 1]) * (w.p1[j] + w.q1[j]));
    const double w_in =
        0.5 * (M.area(M.r[j]) * (M.p[j] + M.q[j]) + M.area(w.r_pred[j]) * (w.p1[j] + w.q1[j]));
    M.E[j] -= dt * (w_out * ub_out - w_in * ub_in) / M.m[j];
  }
  for (int j = 0; j < n; ++j) {
    M.v[j] = volume(j, w.r_new);
    M.p[j] = state(j, M.v[j], M.E[j], true);
  }
  M.u.swap(w.u1);
  M.r.swap(w.r_new);
}

}  // namespace csph::lagrange1d
