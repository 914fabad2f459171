// csph_shell1d: an independent 1-D reference for an imploding inert spherical shell (a hollow
// Mie-Grueneisen shell with a uniform inward velocity and free inner and outer surfaces; the
// verification cases `pb_implosion` and `pb_implosion_thick`, docs/verification.md; E114).
//
// Not csph's scheme: the Lagrangian scheme of E111 (tools/lagrange1d.hpp, shared with
// tools/det1d.cpp) in spherical symmetry, with both ends free. It shares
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
#include "lagrange1d.hpp"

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
  csph::lagrange1d::parse_numbers(
      argc, argv, keys, [](const std::string&, const std::string&) { return false; }, usage);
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
  // The mesh (lagrange1d.hpp): spherical, both surfaces free, every node at -v0.
  csph::lagrange1d::Mesh M;
  M.program = "csph_shell1d";
  M.spherical = true;
  M.fixed_inner = false;
  M.cfl = o.cfl, M.q_quad = o.q_quad, M.q_lin = o.q_lin;
  M.r.resize(n + 1), M.u.assign(n + 1, -o.v0), M.m.resize(n), M.v.resize(n), M.E.assign(n, 0.0);
  M.p.resize(n), M.c.resize(n), M.q.assign(n, 0.0);
  std::vector<char> failed(n, 0);
  for (int i = 0; i <= n; ++i) M.r[i] = o.inner + i * dr;
  for (int j = 0; j < n; ++j) {
    M.m[j] = o.rho0 * M.shell_volume(M.r[j], M.r[j + 1]);
    M.v[j] = 1.0 / o.rho0;
  }
  // The cell state: the EOS, and E63 (fails below -P_cav, then no tension); the failure and c are
  // stored at the end of the step only.
  auto state = [&](int j, double vv, double ee, bool commit) {
    const csph::EosResult s = eos.eval(1.0 / vv, ee);
    double pp = s.p;
    bool f = failed[j];
    if (o.p_cav > 0 && !f && pp < -o.p_cav) f = true;
    if (f && pp < 0) pp = 0;
    if (commit) failed[j] = f, M.c[j] = s.c;
    return pp;
  };
  for (int j = 0; j < n; ++j) M.p[j] = state(j, M.v[j], M.E[j], true);
  const double e0 = M.total_energy();
  double mass = 0.0;
  for (double mj : M.m) mass += mj;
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
      pmax = std::max(pmax, M.p[j]);
      pmin = std::min(pmin, M.p[j]);
      if (failed[j]) fm += M.m[j];
    }
    std::printf("%.4f,%.5f,%.5f,%.5f,%.4f,%.4f,%.4f,%.3e\n", time, M.r[0], M.r[n],
                mass / M.shell_volume(M.r[0], M.r[n]), pmax, pmin, fm / mass,
                (M.total_energy() - e0) / e0);
    if (o.profiles > 0)
      for (int i = 0; i <= n; ++i)
        std::printf("P,%.4f,%.6f,%.6f,%.5f,%.5f\n", time, o.inner + i * dr, M.r[i],
                    1.0 / M.v[std::min(i, n - 1)], M.p[std::min(i, n - 1)]);
  };
  double t = 0.0, t_out = 0.0;
  long steps = 0;
  while (t < o.t_end) {
    const double dt = std::min(M.time_step(), o.t_end - t);
    if (t >= t_out - 1e-12) {
      write_row(t);
      t_out += o.out_every;
    }
    csph::lagrange1d::step(M, dt, t, state);
    t += dt;
    ++steps;
  }
  write_row(t);
  std::fprintf(stderr, "csph_shell1d: %ld steps, %d cells, energy error %.3e of the initial\n",
               steps, n, (M.total_energy() - e0) / e0);
  return 0;
}
