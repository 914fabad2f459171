// csph_det1d: an independent 1-D reference for the detonation of PBX-9404 (issue 10 item 2;
// docs/verification.md, "Diverging detonation against the spacing"; E110, scheme E111).
//
// Not csph's scheme: a Lagrangian code in planar or spherical symmetry, velocities on the nodes and
// the thermodynamic state in the cells, a quadratic and a linear artificial viscosity, and a
// predictor-corrector step with the compatible energy update (E111; tools/lagrange1d.hpp), which
// reaches cells of 5-20 microns that the 3-D runs cannot. It shares only the point-wise physics of
// csph: the two-phase JWL in P-T equilibrium (Eqs. 6-13, two_phase.hpp) and the ignition-and-growth
// rate (Eq. 5, ignition_growth.hpp) with Table II. It answers one question: is the deficit of a
// diverging detonation the model's own (a converged curve D(R) at fine cells) or the 3-D scheme's.
//
//   csph_det1d --geometry spherical --dx 0.005 --length 30 --t-end 3.4 --lit 0.15 --booster 2
//
// Initiation as E98: the cells within --lit (mm) are products at t = 0 (constant volume), and
// those within --booster burn programmed, lambda = clamp((t - r/D_CJ) D_CJ / w), w = --burn-width
// (mm), the larger of that and Eq. 5. Inner boundary: a wall (planar) or the centre (spherical);
// outer: a free surface. Output (stdout, CSV): t, front radius (lambda = 0.5 crossing, outermost),
// peak pressure within 1 mm behind it, total energy error over Q times the mass.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "csph/materials/explosive/pbx9404.hpp"
#include "lagrange1d.hpp"

namespace {

using namespace csph::explosive;

struct Options {
  bool spherical = true;
  double dx = 0.01;          // mm
  double length = 20.0;      // mm
  double t_end = 2.0;        // us
  double lit = 0.0;          // mm
  double booster = 0.0;      // mm
  double burn_width = 0.05;  // mm
  double cfl = 0.3;
  double q_quad = 2.0;      // quadratic viscosity coefficient (Wilkins C0^2)
  double q_lin = 0.1;       // linear viscosity coefficient
  double out_every = 0.02;  // us
};

[[noreturn]] void usage(const char* msg) {
  std::fprintf(stderr,
               "csph_det1d: %s\nusage: csph_det1d [--geometry planar|spherical] [--dx MM] "
               "[--length MM] [--t-end US] [--lit MM] [--booster MM] [--burn-width MM] "
               "[--cfl C] [--q-quad C] [--q-lin C] [--out-every US]\n",
               msg);
  std::exit(1);
}

Options parse(int argc, char** argv) {
  Options o;
  const std::pair<const char*, double*> keys[] = {
      {"--dx", &o.dx},      {"--length", &o.length},       {"--t-end", &o.t_end},
      {"--lit", &o.lit},    {"--booster", &o.booster},     {"--burn-width", &o.burn_width},
      {"--cfl", &o.cfl},    {"--out-every", &o.out_every}, {"--q-quad", &o.q_quad},
      {"--q-lin", &o.q_lin}};
  const auto geometry = [&](const std::string& k, const std::string& v) {
    if (k != "--geometry") return false;
    if (v != "planar" && v != "spherical") usage("--geometry must be planar or spherical");
    o.spherical = v == "spherical";
    return true;
  };
  csph::lagrange1d::parse_numbers(argc, argv, keys, geometry, usage);
  if (!(o.dx > 0 && o.length > 10 * o.dx && o.t_end > 0 && o.cfl > 0 && o.cfl < 1 &&
        o.burn_width > 0 && o.out_every > 0 && o.lit >= 0 && o.booster >= 0 && o.q_quad >= 0 &&
        o.q_lin >= 0))
    usage("need dx > 0, length > 10 dx, t_end > 0, 0 < cfl < 1, burn_width > 0");
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  const Pbx9404 he{};
  const TwoPhaseJwl eos = he.two_phase();
  const double d_cj = cj_state(he.gas_phase()).d;
  const int n = static_cast<int>(std::lround(o.length / o.dx));
  // The mesh (lagrange1d.hpp): node 0 at rest (the wall or the centre), the outer node free. A
  // cell's initial centre r0(j) places the lit sphere and the booster's lighting times.
  csph::lagrange1d::Mesh M;
  M.program = "csph_det1d";
  M.spherical = o.spherical;
  M.fixed_inner = true;
  M.cfl = o.cfl, M.q_quad = o.q_quad, M.q_lin = o.q_lin;
  M.r.resize(n + 1), M.u.assign(n + 1, 0.0), M.m.resize(n), M.v.resize(n), M.E.assign(n, 0.0);
  M.p.resize(n), M.c.resize(n), M.q.assign(n, 0.0);
  auto r0 = [&](int j) { return (j + 0.5) * o.dx; };
  std::vector<double> lam(n, 0.0), vs(n), vg(n);
  for (int i = 0; i <= n; ++i) M.r[i] = i * o.dx;
  for (int j = 0; j < n; ++j) {
    M.m[j] = he.rho0 * M.shell_volume(M.r[j], M.r[j + 1]);
    M.v[j] = 1.0 / he.rho0;
    if (r0(j) <= o.lit) lam[j] = 1.0;
  }
  auto eval = [&](int j, double vv, double ee, double ll) {
    const EquilibriumState s = solve_equilibrium(eos, ll, vv, ee, {vs[j], vg[j]});
    if (!s.converged) {
      std::fprintf(stderr, "csph_det1d: P-T equilibrium failed in cell %d (lambda %g v %g E %g)\n",
                   j, ll, vv, ee);
      std::exit(2);
    }
    vs[j] = s.v_s;
    vg[j] = s.v_g;
    return s;
  };
  // The cell state for the step: the two-phase JWL in P-T equilibrium at the cell's lambda.
  auto state = [&](int j, double vv, double ee, bool commit) {
    const EquilibriumState s = eval(j, vv, ee, lam[j]);
    if (commit) M.c[j] = s.c();
    return s.p;
  };
  for (int j = 0; j < n; ++j) M.p[j] = state(j, M.v[j], M.E[j], true);
  double mass = 0.0;
  for (double mj : M.m) mass += mj;
  const double e0 = M.total_energy();
  std::printf("# csph_det1d %s dx %g mm length %g mm lit %g mm booster %g mm D_CJ %.5f km/s\n",
              o.spherical ? "spherical" : "planar", o.dx, o.length, o.lit, o.booster, d_cj);
  std::printf("t_us,front_mm,p_peak_GPa,energy_error_Qm\n");
  double t = 0.0, t_out = 0.0;
  // One output row: the outermost lambda = 0.5 crossing and the peak pressure within 1 mm behind
  // it.
  auto write_row = [&](double time) {
    auto rc = [&](int j) { return 0.5 * (M.r[j] + M.r[j + 1]); };
    int jf = -1;
    for (int j = n - 1; j >= 0; --j)
      if (lam[j] >= 0.5) {
        jf = j;
        break;
      }
    double rf = 0.0, pk = 0.0;
    if (jf >= 0) {
      rf = rc(jf);
      if (jf + 1 < n) {  // interpolate the crossing between jf and jf+1
        const double a = (lam[jf] - 0.5) / std::max(lam[jf] - lam[jf + 1], 1e-300);
        rf = rc(jf) + a * (rc(jf + 1) - rc(jf));
      }
      for (int j = jf; j >= 0 && rc(j) > rf - 1.0; --j) pk = std::max(pk, M.p[j]);
      for (int j = jf + 1; j < n && rc(j) < rf + 5 * o.dx; ++j) pk = std::max(pk, M.p[j]);
    }
    std::printf("%.6f,%.6f,%.4f,%.3e\n", time, rf, pk, (M.total_energy() - e0) / (he.Q * mass));
  };
  long steps = 0;
  while (t < o.t_end) {
    const double dt = std::min(M.time_step(), o.t_end - t);
    if (t >= t_out - 1e-12) {
      write_row(t);
      t_out += o.out_every;
    }
    // Reaction first, at the frozen eta and P of the step start (as csph does).
    for (int j = 0; j < n; ++j) {
      if (lam[j] >= 1.0) continue;
      const double eta = ig_eta(1.0 / he.rho0, vs[j]);
      double l_new = advance_lambda(he.rate, lam[j], eta, M.p[j], dt).lambda;
      if (r0(j) <= o.booster) {
        const double prog = std::clamp((t + dt - r0(j) / d_cj) * d_cj / o.burn_width, 0.0, 1.0);
        l_new = std::max(l_new, prog);
      }
      lam[j] = l_new;
    }
    csph::lagrange1d::step(M, dt, t, state);
    t += dt;
    ++steps;
  }
  write_row(t);  // the state at t_end
  std::fprintf(stderr, "csph_det1d: %ld steps, %d cells, energy error %.3e of Q m\n", steps, n,
               (M.total_energy() - e0) / (he.Q * mass));
  return 0;
}
