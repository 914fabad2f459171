// csph_shell1d: an independent 1-D reference for an imploding inert spherical shell (a hollow
// Mie-Grueneisen shell with a uniform inward velocity and free inner and outer surfaces; the
// verification cases `pb_implosion` and `pb_implosion_thick`, docs/verification.md; E114).
//
// Not csph's scheme: the Lagrangian scheme of tools/det1d.cpp (E111: velocities on the nodes,
// the state in the cells, a quadratic and a linear artificial viscosity, a predictor-corrector
// step with the compatible energy update) in spherical symmetry, with both ends free. It shares
// only the point-wise physics of csph: the Mie-Grueneisen EOS (E1-E4, E90) and the tensile failure
// rule (E63: a cell fails once p < -P_cav and then carries no tension). It answers one question:
// where the shell's surfaces are, and what pressure it carries, when the 3-D particles converge.
//
//   csph_shell1d --inner 32 --outer 35 --dx 0.01 --v0 1 --t-end 14   (lead of Table III)
//
// Output (stdout, CSV): t, inner and outer radius, the mass-weighted mean density, the largest
// and the smallest cell pressure, the fraction of the mass failed in tension, and the total
// energy error over the initial kinetic energy; with --profiles 1, also a row
// "P,t,r0,r,rho,p" per node at each output time (r0: the node's initial radius, a Lagrangian
// label; rho, p: the density and pressure of the cell outside the node, of the last cell at the
// outer node).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "csph/materials/eos/mie_gruneisen.hpp"

namespace {

struct Options {
  double inner = 32.0, outer = 35.0;  // mm
  double dx = 0.01;                   // mm
  double v0 = 1.0;                    // km/s, inward
  double t_end = 14.0;                // us
  double rho0 = 11.35, c0 = 2.58, s = 1.26, gamma0 = 1.7, q = 0.0;
  double p_cav = 1.0;  // GPa, 0: no tensile failure
  double cfl = 0.3;
  double q_quad = 2.0, q_lin = 0.1;
  double out_every = 0.5;  // us
  double profiles = 0.0;   // 1: node radii at every output time
};

[[noreturn]] void usage(const char* msg) {
  std::fprintf(
      stderr,
      "csph_shell1d: %s\nusage: csph_shell1d [--inner MM] [--outer MM] [--dx MM] "
      "[--v0 KM/S] [--t-end US] [--rho0 G/CC] [--c0 KM/S] [--s S] [--gamma0 G] [--q Q] "
      "[--p-cav GPA] [--cfl C] [--q-quad C] [--q-lin C] [--out-every US] [--profiles 0|1]\n",
      msg);
  std::exit(1);
}

Options parse(int argc, char** argv) {
  Options o;
  const std::pair<const char*, double*> keys[] = {{"--inner", &o.inner},
                                                  {"--outer", &o.outer},
                                                  {"--dx", &o.dx},
                                                  {"--v0", &o.v0},
                                                  {"--t-end", &o.t_end},
                                                  {"--rho0", &o.rho0},
                                                  {"--c0", &o.c0},
                                                  {"--s", &o.s},
                                                  {"--gamma0", &o.gamma0},
                                                  {"--q", &o.q},
                                                  {"--p-cav", &o.p_cav},
                                                  {"--cfl", &o.cfl},
                                                  {"--q-quad", &o.q_quad},
                                                  {"--q-lin", &o.q_lin},
                                                  {"--out-every", &o.out_every},
                                                  {"--profiles", &o.profiles}};
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) usage(("missing value after " + k).c_str());
    const std::string v = argv[++i];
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
  if (!(o.inner > 0 && o.outer > o.inner + 4 * o.dx && o.dx > 0 && o.t_end > 0 && o.cfl > 0 &&
        o.cfl < 1 && o.rho0 > 0 && o.c0 > 0 && o.p_cav >= 0 && o.out_every > 0))
    usage("need 0 < inner, outer > inner + 4 dx, dx > 0, t_end > 0, 0 < cfl < 1, p_cav >= 0");
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  csph::eos::MieGruneisen eos;
  eos.rho0 = o.rho0, eos.c0 = o.c0, eos.s = o.s, eos.gamma0 = o.gamma0, eos.q = o.q;
  const int n = static_cast<int>(std::lround((o.outer - o.inner) / o.dx));
  const double dr = (o.outer - o.inner) / n;
  // Nodes 0..n (r, u), cells 0..n-1; volumes per unit solid angle, (b^3 - a^3)/3.
  auto shell = [](double a, double b) { return (b * b * b - a * a * a) / 3.0; };
  std::vector<double> r(n + 1), u(n + 1, -o.v0), m(n), v(n), E(n, 0.0), p(n), c(n), q(n, 0.0);
  std::vector<char> failed(n, 0);
  for (int i = 0; i <= n; ++i) r[i] = o.inner + i * dr;
  for (int j = 0; j < n; ++j) {
    m[j] = o.rho0 * shell(r[j], r[j + 1]);
    v[j] = 1.0 / o.rho0;
  }
  // E63 on one cell: fails below -P_cav, then no tension.
  auto state = [&](int j, double vv, double ee, bool commit) {
    const csph::EosResult s = eos.eval(1.0 / vv, ee);
    double pp = s.p;
    bool f = failed[j];
    if (o.p_cav > 0 && !f && pp < -o.p_cav) f = true;
    if (f && pp < 0) pp = 0;
    if (commit) failed[j] = f, c[j] = s.c;
    return pp;
  };
  for (int j = 0; j < n; ++j) p[j] = state(j, v[j], E[j], true);
  auto node_mass = [&](int i) { return 0.5 * ((i > 0 ? m[i - 1] : 0.0) + (i < n ? m[i] : 0.0)); };
  auto total_energy = [&]() {
    double e = 0.0;
    for (int j = 0; j < n; ++j) e += m[j] * E[j];
    for (int i = 0; i <= n; ++i) e += 0.5 * node_mass(i) * u[i] * u[i];
    return e;
  };
  const double e0 = total_energy();
  double mass = 0.0;
  for (double mj : m) mass += mj;
  std::printf(
      "# csph_shell1d inner %g outer %g mm dx %g mm v0 %g km/s rho0 %g c0 %g s %g "
      "gamma0 %g q %g p_cav %g GPa\n",
      o.inner, o.outer, dr, o.v0, o.rho0, o.c0, o.s, o.gamma0, o.q, o.p_cav);
  std::printf(
      "t_us,r_inner_mm,r_outer_mm,rho_mean,p_max_GPa,p_min_GPa,failed_mass,"
      "energy_error\n");
  auto write_row = [&](double time) {
    double pmax = -1e300, pmin = 1e300, fm = 0.0;
    for (int j = 0; j < n; ++j) {
      pmax = std::max(pmax, p[j]);
      pmin = std::min(pmin, p[j]);
      if (failed[j]) fm += m[j];
    }
    std::printf("%.4f,%.5f,%.5f,%.5f,%.4f,%.4f,%.4f,%.3e\n", time, r[0], r[n],
                mass / shell(r[0], r[n]), pmax, pmin, fm / mass, (total_energy() - e0) / e0);
    if (o.profiles > 0)
      for (int i = 0; i <= n; ++i)
        std::printf("P,%.4f,%.6f,%.6f,%.5f,%.5f\n", time, o.inner + i * dr, r[i],
                    1.0 / v[std::min(i, n - 1)], p[std::min(i, n - 1)]);
  };
  auto viscosity = [&](const std::vector<double>& uu, const std::vector<double>& vv,
                       std::vector<double>& qq) {
    for (int j = 0; j < n; ++j) {
      const double du = uu[j + 1] - uu[j];
      qq[j] = du < 0.0 ? (o.q_quad * du * du + o.q_lin * c[j] * (-du)) / vv[j] : 0.0;
    }
  };
  // F_i = A_i (P_{i-1} - P_i), P = p + q, P = 0 beyond both free surfaces.
  auto forces = [&](const std::vector<double>& rr, const std::vector<double>& pp,
                    const std::vector<double>& qq, std::vector<double>& ff) {
    for (int i = 0; i <= n; ++i) {
      const double in = i > 0 ? pp[i - 1] + qq[i - 1] : 0.0;
      const double out = i < n ? pp[i] + qq[i] : 0.0;
      ff[i] = rr[i] * rr[i] * (in - out);
    }
  };
  auto volume = [&](int j, const std::vector<double>& rr, double time) {
    const double vol = shell(rr[j], rr[j + 1]) / m[j];
    if (!(vol > 0.0) || !(rr[j] > 0.0)) {
      std::fprintf(stderr, "csph_shell1d: cell %d inverted or at the centre at t = %g us\n", j,
                   time);
      std::exit(2);
    }
    return vol;
  };
  std::vector<double> r_new(n + 1), r_pred(n + 1), u1(n + 1), f0(n + 1), f1(n + 1), v1(n), p1(n),
      q1(n);
  double t = 0.0, t_out = 0.0;
  long steps = 0;
  while (t < o.t_end) {
    double dt = 1e30;
    for (int j = 0; j < n; ++j)
      dt = std::min(dt, o.cfl * (r[j + 1] - r[j]) /
                            (c[j] + 2.0 * o.q_quad * std::abs(u[j + 1] - u[j]) + 1e-12));
    dt = std::min(dt, o.t_end - t);
    if (t >= t_out - 1e-12) {
      write_row(t);
      t_out += o.out_every;
    }
    viscosity(u, v, q);
    forces(r, p, q, f0);
    for (int i = 0; i <= n; ++i) {
      u1[i] = u[i] + dt * f0[i] / node_mass(i);
      r_pred[i] = r[i] + 0.5 * dt * (u[i] + u1[i]);
    }
    for (int j = 0; j < n; ++j) {
      const double ub_in = 0.5 * (u[j] + u1[j]), ub_out = 0.5 * (u[j + 1] + u1[j + 1]);
      const double P = p[j] + q[j];
      const double e1 = E[j] - dt * P * (r[j + 1] * r[j + 1] * ub_out - r[j] * r[j] * ub_in) / m[j];
      v1[j] = volume(j, r_pred, t);
      p1[j] = state(j, v1[j], e1, false);
    }
    viscosity(u1, v1, q1);
    forces(r_pred, p1, q1, f1);
    for (int i = 0; i <= n; ++i) {
      u1[i] = u[i] + dt * 0.5 * (f0[i] + f1[i]) / node_mass(i);
      r_new[i] = r[i] + 0.5 * dt * (u[i] + u1[i]);
    }
    for (int j = 0; j < n; ++j) {
      const double ub_in = 0.5 * (u[j] + u1[j]), ub_out = 0.5 * (u[j + 1] + u1[j + 1]);
      const double w_out = 0.5 * (r[j + 1] * r[j + 1] * (p[j] + q[j]) +
                                  r_pred[j + 1] * r_pred[j + 1] * (p1[j] + q1[j]));
      const double w_in =
          0.5 * (r[j] * r[j] * (p[j] + q[j]) + r_pred[j] * r_pred[j] * (p1[j] + q1[j]));
      E[j] -= dt * (w_out * ub_out - w_in * ub_in) / m[j];
    }
    for (int j = 0; j < n; ++j) {
      v[j] = volume(j, r_new, t);
      p[j] = state(j, v[j], E[j], true);
    }
    u.swap(u1);
    r.swap(r_new);
    t += dt;
    ++steps;
  }
  write_row(t);
  std::fprintf(stderr, "csph_shell1d: %ld steps, %d cells, energy error %.3e of the initial\n",
               steps, n, (total_energy() - e0) / e0);
  return 0;
}
