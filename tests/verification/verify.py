#!/usr/bin/python3
"""csph verification suite: run a case's deck(s), compare with the analytic solution.

    /usr/bin/python3 tests/verification/verify.py --csph build/csph --case sod --out build/verification/sod

Cases (physics-notes.md section 12, docs/verification.md): sod, noh, sedov, flyer; sod_summation and
noh_mean run the same criteria with a scheme option (E80, E47) instead of the run defaults.
Prints a table (criterion, measured, reference, tolerance, PASS/FAIL), writes result.json and
NAME.png into --out, and exits 1 if any criterion fails (2 on a usage error).

Rows with result INFO are reported but do not decide the outcome. Every criterion is a
comparison with an analytic value or a conservation law; nothing here is a stored number from an
earlier run.
"""
import argparse
import json
import math
import os
import resource
import shutil
import sys
import time
import tomllib

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)

import exact  # noqa: E402
import snap  # noqa: E402
from timing import run_timed  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DECKS = os.path.join(ROOT, "decks")

# Conservation bounds (issue "csph foundation", item 7). Walls (symmetry planes at rest) do no
# work, so total energy is conserved in every case; momentum only where no wall acts.
MASS_TOL = 1e-14
ENERGY_TOL = 1e-3
MOMENTUM_TOL = 1e-10


# ---------------------------------------------------------------------------------------------
# Bookkeeping


class Report:
    def __init__(self, case):
        self.case = case
        self.rows = []
        self.runs = {}

    def check(self, name, measured, reference, tolerance, passed):
        self.rows.append(dict(name=name, measured=_num(measured), reference=_num(reference),
                              tolerance=tolerance, result="PASS" if passed else "FAIL"))

    def rel(self, name, measured, reference, rtol):
        """|measured - reference| <= rtol |reference|."""
        ok = bool(np.isfinite(measured)) and abs(measured - reference) <= rtol * abs(reference)
        self.check(name, measured, reference, f"rel. {100 * rtol:g} %", ok)
        return ok

    def info(self, name, measured, reference="", note=""):
        self.rows.append(dict(name=name, measured=_num(measured), reference=_num(reference),
                              tolerance=note, result="INFO"))

    def conservation(self, run, summary, momentum_ref=None):
        c = summary["conservation"]
        m = c["mass_relative_error"]
        self.check(f"{run}: mass relative error", m, 0.0, f"<= {MASS_TOL:g}", abs(m) <= MASS_TOL)
        e = c["energy_relative_error"]
        self.check(f"{run}: energy relative error", e, 0.0, f"<= {ENERGY_TOL:g}", abs(e) <= ENERGY_TOL)
        if momentum_ref is not None:
            p = c["momentum_abs_change"] / momentum_ref
            self.check(f"{run}: |momentum change| / |initial momentum|", p, 0.0,
                       f"<= {MOMENTUM_TOL:g}", abs(p) <= MOMENTUM_TOL)
        else:
            self.info(f"{run}: |momentum change| beyond the walls' impulse (E106)",
                      c["momentum_abs_change"], "", "not a criterion")

    @property
    def passed(self):
        return all(r["result"] != "FAIL" for r in self.rows)

    def table(self):
        w = max(len(r["name"]) for r in self.rows)
        lines = [f"{'criterion':<{w}}  {'measured':>13}  {'reference':>13}  {'tolerance':<24} result",
                 "-" * (w + 66)]
        for r in self.rows:
            lines.append(f"{r['name']:<{w}}  {_fmt(r['measured']):>13}  {_fmt(r['reference']):>13}  "
                         f"{r['tolerance']:<24} {r['result']}")
        return "\n".join(lines)


def _num(v):
    if isinstance(v, (np.floating, np.integer)):
        return v.item()
    return v


def _fmt(v):
    if isinstance(v, str):
        return v
    if v == 0:
        return "0"
    if abs(v) >= 1e4 or abs(v) < 1e-3:
        return f"{v:.4e}"
    return f"{v:.5g}"


def run_csph(rep, csph, deck, out, name, sets=(), threads=2):
    """Run csph on a deck; return (run directory, summary). Raises on a failed run."""
    rdir = os.path.join(out, "runs", name)
    if os.path.exists(rdir):
        shutil.rmtree(rdir)
    os.makedirs(os.path.dirname(rdir), exist_ok=True)
    cmd = [csph, "run", deck, "-o", rdir, "--threads", str(threads),
           "--set", "output.progress_every_seconds=1000", "--set", "output.checkpoint_every_minutes=0"]
    for s in sets:
        cmd += ["--set", s]
    # Scheme settings for a study of candidate defaults (tools/scheme_table.py): applied after the
    # case's own overrides, to every run of the case. Unset in ctest.
    for s in filter(None, os.environ.get("CSPH_VERIFY_SETS", "").split(";")):
        cmd += ["--set", s.strip()]
    proc, wall, cpu = run_timed(cmd, merge_stderr=True)
    with open(os.path.join(out, f"{name}.log"), "w") as f:
        f.write(" ".join(cmd) + "\n\n" + proc.stdout)
    if proc.returncode != 0:
        raise RuntimeError(f"csph exited with status {proc.returncode} on run '{name}':\n"
                           + proc.stdout[-2000:])
    summary = snap.summary(rdir)
    rep.runs[name] = dict(command=" ".join(os.path.relpath(c, ROOT) if c.startswith(ROOT) else c for c in cmd),
                          wall_seconds=round(wall, 2), cpu_seconds=round(cpu, 2), steps=summary.get("steps"),
                          particles=summary.get("particles_initial"),
                          conservation=summary.get("conservation"))
    print(f"  run {name}: {summary.get('particles_initial')} particles, {summary.get('steps')} steps, "
          f"{wall:.1f} s wall, {cpu:.1f} s CPU", flush=True)
    return rdir, summary


def run_cached(csph, deck, out, name, sets=(), threads=1):
    """run_csph for the study tools (tools/det_*.py, tools/sedov_resolution.py): the run directory
    OUT/runs/NAME, run only if it holds no summary.json yet."""
    rdir = os.path.join(out, "runs", name)
    if not os.path.exists(os.path.join(rdir, "summary.json")):
        run_csph(Report(name), csph, deck, out, name, sets, threads)
    return rdir


def study_parser(doc, spacings):
    """The command line the study tools share: --csph, --out, --spacings (default `spacings`),
    --set (repeatable, given to every run) and --threads."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--csph", default=os.path.join(ROOT, "build", "csph"))
    ap.add_argument("--out", required=True)
    ap.add_argument("--spacings", default=spacings)
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--threads", type=int, default=1)
    return ap


def study_runs(a, run, *extra):
    """The study tools' loop: for each spacing of --spacings, (dx, run(csph, out, dx, sets,
    threads, *extra)), with OUT made first."""
    os.makedirs(a.out, exist_ok=True)
    csph = os.path.abspath(a.csph)
    for dx in (float(s) for s in a.spacings.split(",") if s.strip()):
        yield dx, run(csph, a.out, dx, a.set, a.threads, *extra)


def read_deck(name):
    with open(os.path.join(DECKS, name), "rb") as f:
        return tomllib.load(f)


def layer_means(x, q, k):
    """Sort by x and average q over consecutive groups of k particles (one x-layer each).

    In a 1-D slab of a cubic lattice a layer has k = (width/spacing)^2 particles. The groups keep
    working where the layers have lost their lattice order (the fine Sod run at the contact, the
    Noh post-shock state)."""
    o = np.argsort(x, kind="stable")
    n = (len(x) // k) * k
    xs, qs = x[o][:n].reshape(-1, k), q[o][:n].reshape(-1, k)
    return xs.mean(axis=1), qs.mean(axis=1)


def crossing(xc, q, level, from_right=True):
    """First position (scanning from the right end inwards, or from the left) where q crosses level,
    by linear interpolation between group centres; nan if it never does."""
    idx = range(len(q) - 1, 0, -1) if from_right else range(0, len(q) - 1)
    for i in idx:
        a, b = (i - 1, i) if from_right else (i, i + 1)
        if (q[a] - level) * (q[b] - level) <= 0 and q[a] != q[b]:
            return xc[a] + (level - q[a]) * (xc[b] - xc[a]) / (q[b] - q[a])
    return float("nan")


def save_fig(fig, out, case):
    path = os.path.join(out, f"{case}.png")
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


# ---------------------------------------------------------------------------------------------
# Sod


def sod_waves(left, right, gamma, pstar, ustar):
    """Positions per unit time (speeds) of the rarefaction tail, contact and shock (Sod-type)."""
    rl, _, pl = left
    rr, _, pr = right
    cl = math.sqrt(gamma * pl / rl)
    cr = math.sqrt(gamma * pr / rr)
    tail = ustar - cl * (pstar / pl) ** ((gamma - 1) / (2 * gamma))
    shock = cr * math.sqrt((gamma + 1) / (2 * gamma) * pstar / pr + (gamma - 1) / (2 * gamma))
    return tail, ustar, shock


# The density-by-summation option (E80) with the kernel and h it needs on the 2.35 : 1 stretched
# lattice behind the rarefaction: the Sod case with the run defaults is a known failure
# (docs/verification.md, "One default scheme"); this variant keeps the option verified.
SOD_SUMMATION = ("run.continuity=summation", "run.kernel=cubic_spline", "run.h_factor=1.5")


def case_sod_summation(rep, csph, out, threads):
    return case_sod(rep, csph, out, threads, scheme=SOD_SUMMATION)


def case_sod(rep, csph, out, threads, scheme=()):
    deck = os.path.join(DECKS, "sod.toml")
    d = read_deck("sod.toml")
    t = d["run"]["t_end"]
    gamma = 1.4
    x0 = 0.5
    strong = ((d["bodies"][0]["density"], 0.0, d["bodies"][0]["pressure"]),
              (d["bodies"][1]["density"], 0.0, d["bodies"][1]["pressure"]))
    weak = (strong[0], (1.0, 0.0, 0.9))

    def slab(w):
        # A thinner periodic cross-section than the deck's 0.08 mm: the run is 1-D in x, each x-layer
        # is the same, and w > 2h of the right state (0.024 at spacing 0.01: w = 0.03; 0.048 at
        # 0.02: w = 0.06) keeps a particle from meeting its own periodic image. It makes the fine
        # run 4x cheaper; the results are the same (docs/verification.md).
        return [f"bodies.0.shape={{box={{lo=[0,0,0],hi=[0.5,{w},{w}]}}}}",
                f"bodies.1.shape={{box={{lo=[0.5,0,0],hi=[1.0,{w},{w}]}}}}",
                f"boundaries.2.hi={w}", f"boundaries.3.hi={w}"]

    runs = {
        # name: (sets, cross-section width, left/right states, spacings)
        "fine": (slab(0.03), 0.03, strong, (0.005, 0.01)),
        "coarse": (slab(0.06) + ["bodies.0.spacing=0.01", "bodies.1.spacing=0.02"], 0.06, strong, (0.01, 0.02)),
        "weak": (slab(0.03) + ["bodies.0.spacing=0.01", "bodies.1.spacing=0.01", "bodies.1.density=1.0",
                               "bodies.1.pressure=0.9"], 0.03, weak, (0.01, 0.01)),
    }
    data = {}
    for name, (sets, w, states, dx) in runs.items():
        rdir, summ = run_csph(rep, csph, deck, out, name, list(sets) + list(scheme), threads)
        s = snap.at_time(rdir, t)
        data[name] = dict(s=s, w=w, states=states, dx=dx, summary=summ)

    _, _, _, ps_strong, us_strong = exact.sod_exact(np.array([x0]), t, x0, gamma, *strong)
    rep.info("exact p* (strong, vs physics-notes 0.30313)", ps_strong, 0.30313, "exact.py")
    rep.info("exact u* (strong, vs physics-notes 0.92745)", us_strong, 0.92745, "exact.py")

    l1 = {}
    for name in ("fine", "coarse", "weak"):
        D = data[name]
        s = D["s"]
        x, rho, u, p, h = (s["position"][:, 0], s["density"], s["velocity"][:, 0], s["pressure"],
                           s["smoothing_length"])
        rex, _, _, ps, us = exact.sod_exact(x, t, x0, gamma, *D["states"])
        D["exact"] = (ps, us)
        tail, contact, shock = sod_waves(*D["states"], gamma, ps, us)
        xc, xs = x0 + contact * t, x0 + shock * t
        between = (x > xc) & (x < xs)
        hm = float(np.median(h[between]))
        sel = (x > xc + 2 * hm) & (x < xs - 2 * hm)
        D["plateau"] = (xc + 2 * hm, xs - 2 * hm)
        label = {"fine": "strong, dx 0.005/0.01", "coarse": "strong, dx 0.01/0.02",
                 "weak": "weak (rho_R 1, p_R 0.9), dx 0.01"}[name]
        if name in ("fine", "weak"):
            rep.rel(f"sod {label}: plateau p (contact..shock)", p[sel].mean(), ps, 0.02)
            rep.rel(f"sod {label}: plateau u (contact..shock)", u[sel].mean(), us, 0.02)
        else:
            rep.info(f"sod {label}: plateau p (contact..shock)", p[sel].mean(), ps)
            rep.info(f"sod {label}: plateau u (contact..shock)", u[sel].mean(), us)
        lsel = (x > x0 + tail * t + 2 * hm) & (x < xc - 2 * hm)
        rep.info(f"sod {label}: left plateau p (tail..contact)", p[lsel].mean(), ps)
        rep.info(f"sod {label}: left plateau u (tail..contact)", u[lsel].mean(), us)
        # L1 density error over [0, 1], particle-volume weighted: sum V_i |rho_i - rho_ex(x_i)| / A.
        V = s["mass"] / rho
        l1[name] = float(np.sum(V * np.abs(rho - rex)) / D["w"] ** 2)
        rep.info(f"sod {label}: L1 density error over [0, 1]", l1[name])
        rep.info(f"sod {label}: sum(m/rho) / slab volume", float(V.sum() / D["w"] ** 2), 1.0,
                 "volume consistency")
    order = math.log(l1["coarse"] / l1["fine"]) / math.log(2.0)
    rep.check("sod strong: observed L1 order (dx 0.01/0.02 -> 0.005/0.01)", order, 0.8, ">= 0.8", order >= 0.8)
    for name in ("fine", "coarse", "weak"):
        rep.conservation(f"sod {name}", data[name]["summary"])

    # Figure: top row the strong case (fine and coarse), bottom row the weak case.
    fig, axs = plt.subplots(2, 3, figsize=(14, 7.6))
    xe = np.linspace(0, 1, 2001)
    labels = [("density", "density (g/cm³)"), ("velocity", "velocity u_x (km/s)"), ("pressure", "pressure (GPa)")]
    for row, names in enumerate((("fine", "coarse"), ("weak",))):
        states = data[names[0]]["states"]
        ex = exact.sod_exact(xe, t, x0, gamma, *states)
        for col, (field, ylab) in enumerate(labels):
            ax = axs[row, col]
            for name, color in zip(names, ("tab:blue", "tab:orange")):
                s = data[name]["s"]
                x = s["position"][:, 0]
                q = s[field][:, 0] if field == "velocity" else s[field]
                sub = slice(None, None, max(1, len(x) // 4000))
                ax.plot(x[sub], q[sub], ".", ms=1.5, color=color, alpha=0.25, rasterized=True)
                bw = data[name]["dx"][1]
                c, qb = snap.binned(x, q, 0.0, 1.0, int(round(1.0 / bw)))
                ax.plot(c, qb, "o", ms=3.2, color=color,
                        label=f"csph {name} (dx {data[name]['dx'][0]:g}/{data[name]['dx'][1]:g}), bin means")
            ax.plot(xe, ex[col], "k-", lw=1.2, label="exact")
            lo, hi = data[names[0]]["plateau"]
            ax.axvspan(lo, hi, color="0.85", zorder=0, label="plateau window")
            ax.set_xlabel("x (mm)")
            ax.set_ylabel(ylab)
            ax.set_xlim(0, 1)
            ax.grid(alpha=0.3)
        axs[row, 0].legend(fontsize=7.5, loc="lower left" if row == 0 else "center left")
    axs[0, 1].set_title(f"Sod, strong case (ρ, p) = (1, 1) | (0.125, 0.1), t = {t:g} µs")
    axs[1, 1].set_title(f"weak case (ρ, p) = (1, 1) | (1, 0.9), t = {t:g} µs")
    fig.tight_layout()
    return save_fig(fig, out, "sod")


# ---------------------------------------------------------------------------------------------
# Noh (planar)


def case_noh_mean(rep, csph, out, threads):
    """Noh with the pair-mean continuity option (E47): the case with the run defaults is a known
    failure (docs/verification.md, "One default scheme"); this variant keeps the option verified."""
    return case_noh(rep, csph, out, threads, scheme=("run.continuity=mean",))


def case_noh(rep, csph, out, threads, scheme=()):
    deck = os.path.join(DECKS, "noh_planar.toml")
    d = read_deck("noh_planar.toml")
    b = d["bodies"][0]
    dx = b["spacing"]
    lo, hi = b["shape"]["box"]["lo"], b["shape"]["box"]["hi"]
    area = (hi[1] - lo[1]) * (hi[2] - lo[2])
    k = int(round(area / dx ** 2))  # particles per x-layer
    t = d["run"]["t_end"]
    gamma, rho0, u0 = 5.0 / 3.0, b["density"], -b["velocity"][0]
    h_factor = d["run"].get("h_factor", 1.2)
    rho2, p2, us = exact.noh_planar(gamma, u0, rho0)
    e2 = 0.5 * u0 * u0
    xs_ex = us * t
    h2 = h_factor * (rho0 * dx ** 3 / rho2) ** (1 / 3)  # post-shock smoothing length

    rdir, summ = run_csph(rep, csph, deck, out, "noh", scheme, threads)
    s = snap.at_time(rdir, t)
    x, rho, u, p, e = (s["position"][:, 0], s["density"], s["velocity"][:, 0], s["pressure"],
                       s["specific_energy"])
    # Post-shock state away from the wall-heating zone and from the shock: x in [0.05, xs - 0.05]
    # (each about 6.6 post-shock h).
    win = (0.05, xs_ex - 0.05)
    sel = (x >= win[0]) & (x <= win[1])
    rep.rel(f"noh: post-shock density, x in [{win[0]:g}, {win[1]:g}]", rho[sel].mean(), rho2, 0.05)
    rep.info("noh: post-shock pressure", p[sel].mean(), p2)
    rep.info("noh: post-shock specific energy", e[sel].mean(), e2)
    rep.info("noh: post-shock velocity", u[sel].mean(), 0.0)
    # Shock position: half height between the upstream density rho0 and the measured post-shock
    # density, on layer means (groups of k particles sorted by x), scanning in from the free end.
    xc, rl = layer_means(x, rho, k)
    level = 0.5 * (rho0 + rho[sel].mean())
    xs_m = crossing(xc, rl, level)
    ok = bool(np.isfinite(xs_m)) and abs(xs_m - xs_ex) <= h2
    rep.check("noh: shock position (half height of the density jump)", xs_m, xs_ex,
              f"abs. {h2:.4f} (1 post-shock h)", ok)
    # Geometric density: mass of the particles shocked so far over the volume they occupy.
    x_end = x.max() + 0.5 * dx
    V = s["mass"] / rho
    rep.info("noh: sum(m/rho) / slab volume", float(V.sum() / (area * (x_end - lo[0]))), 1.0,
             "volume consistency")
    shocked = x < xs_m if np.isfinite(xs_m) else x < xs_ex
    rep.info("noh: geometric post-shock density (shocked mass / volume)",
             float(s["mass"][shocked].sum() / (area * (xs_m if np.isfinite(xs_m) else xs_ex))), rho2)
    rep.conservation("noh", summ)

    fig, axs = plt.subplots(1, 3, figsize=(14, 4.3))
    times = sorted(float(tt) for tt in d["output"]["snapshot_times"])
    colors = plt.cm.viridis(np.linspace(0, 0.85, len(times)))
    for tt, color in zip(times, colors):
        st = snap.at_time(rdir, tt)
        xx = st["position"][:, 0]
        for ax, q in zip(axs, (st["density"], st["velocity"][:, 0], st["pressure"])):
            ax.plot(xx, q, ".", ms=1.5, color=color, alpha=0.3, rasterized=True)
            c, qb = layer_means(xx, q, k)
            ax.plot(c, qb, "-", lw=1.2, color=color, label=f"csph t = {tt:g} µs (layer means)")
        # Exact: shocked gas at rest on [0, Us t], cold inflow from there to the free end.
        xs_t, x_free = us * tt, hi[0] - u0 * tt
        xe = np.array([0.0, xs_t, xs_t, x_free])
        ex = [np.array([rho2, rho2, rho0, rho0]), np.array([0.0, 0.0, -u0, -u0]), np.array([p2, p2, 0.0, 0.0])]
        for ax, q in zip(axs, ex):
            ax.plot(xe, q, "--", color=color, lw=1.0, label=f"exact t = {tt:g} µs")
    axs[0].set_ylim(0.8, 4.3)
    axs[1].set_ylim(-1.1, 0.15)
    axs[2].set_ylim(-0.05, 1.45)
    axs[0].axvspan(*win, color="0.88", zorder=0, label=f"post-shock window (t = {t:g} µs)")
    for ax, ylab in zip(axs, ("density (g/cm³)", "velocity u_x (km/s)", "pressure (GPa)")):
        ax.set_xlabel("x (mm)")
        ax.set_ylabel(ylab)
        ax.set_xlim(0, 0.5)
        ax.grid(alpha=0.3)
    axs[0].legend(fontsize=7, loc="upper right")
    axs[1].set_title("planar Noh, γ = 5/3, ρ0 = 1, u0 = −1 km/s onto a wall at x = 0")
    fig.tight_layout()
    return save_fig(fig, out, "noh")


# ---------------------------------------------------------------------------------------------
# Sedov


def radial_profile(r, q, dr, rmax):
    nb = int(math.ceil(rmax / dr))
    return snap.binned(r, q, 0.0, nb * dr, nb)


def peak_radius(c, qb):
    """Radius of the maximum of a binned profile, refined by a parabola through 3 bins."""
    ok = np.isfinite(qb)
    i = int(np.nanargmax(np.where(ok, qb, -np.inf)))
    if 0 < i < len(qb) - 1 and ok[i - 1] and ok[i + 1]:
        a, b_, cc = qb[i - 1], qb[i], qb[i + 1]
        den = a - 2 * b_ + cc
        off = 0.5 * (a - cc) / den if den != 0 else 0.0
        return c[i] + off * (c[1] - c[0]), qb[i]
    return c[i], qb[i]


def half_height_radius(c, qb, q0):
    """Outermost radius where a binned profile crosses q0 + (max - q0) / 2: the shock position as
    the Noh case measures it, for a jump from q0 (ahead) to the profile's maximum."""
    ok = np.isfinite(qb)
    return crossing(c[ok], qb[ok], q0 + 0.5 * (np.max(qb[ok]) - q0))


def case_sedov(rep, csph, out, threads):
    deck = os.path.join(DECKS, "sedov.toml")
    d = read_deck("sedov.toml")
    b = d["bodies"][0]
    dx = b["spacing"]
    rho0 = b["density"]
    gamma = 1.4
    E = 8.0 * d["energy_sources"][0]["energy"]  # the octant holds E/8
    _, xi0 = exact.sedov_alpha(gamma)
    rep.info("sedov: xi0 from the similarity ODE (vs physics-notes 1.032777)", xi0, 1.032777, "exact.py")
    times = sorted(float(tt) for tt in d["output"]["snapshot_times"])
    rmax = b["shape"]["box"]["hi"][0]

    rdir, summ = run_csph(rep, csph, deck, out, "sedov", (), threads)
    lam, Om, _, _ = exact.sedov_profile(gamma)
    fig, ax = plt.subplots(1, 1, figsize=(9, 5.2))
    colors = plt.cm.viridis(np.linspace(0, 0.85, len(times)))
    for tt, color in zip(times, colors):
        s = snap.at_time(rdir, tt)
        r = np.linalg.norm(s["position"], axis=1)
        rho = s["density"]
        R = xi0 * (E * tt * tt / rho0) ** 0.2
        c, rb = radial_profile(r, rho, 0.5 * dx, rmax)
        rp, rhop = peak_radius(c, rb)
        rep.rel(f"sedov t = {tt:g}: shock radius (density peak)", rp, R, 0.03)
        rep.info(f"sedov t = {tt:g}: radius where density falls through 2 (outer side)",
                 crossing(c[np.isfinite(rb)], rb[np.isfinite(rb)], 2.0), R)
        rep.info(f"sedov t = {tt:g}: radius of the half-height of the binned jump (outer side)",
                 half_height_radius(c, rb, rho0), R)
        rep.info(f"sedov t = {tt:g}: peak density (binned, dr = {0.5 * dx:g})", rhop, (gamma + 1) / (gamma - 1),
                 "resolution-limited")
        sub = slice(None, None, max(1, len(r) // 3000))
        ax.plot(r[sub], rho[sub], ".", ms=1.5, color=color, alpha=0.3, rasterized=True)
        ax.plot(c, rb, "o-", ms=2.5, lw=0.8, color=color, label=f"csph t = {tt:g} µs (shell means)")
        ax.plot(np.concatenate([[2 * R, R], lam * R]), np.concatenate([[rho0, rho0], Om * rho0]), "--",
                color=color, lw=1.2, label=f"exact t = {tt:g} µs, R = {R:.3f} mm")
    ax.set_xlabel("r (mm)")
    ax.set_ylabel("density (g/cm³)")
    ax.set_xlim(0, rmax)
    ax.set_ylim(0, 6.5)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title(f"Sedov-Taylor, γ = 1.4, E = {E:.6f} J (octant E/8), spacing {dx:g} mm")
    rep.conservation("sedov", summ)
    fig.tight_layout()
    return save_fig(fig, out, "sedov")


# ---------------------------------------------------------------------------------------------
# Flyer plate (Cu on Al)


def impedance_match(v0, f, t):
    """u solving rho_f (c_f + s_f w) w = rho_t (c_t + s_t u) u with w = v0 - u; returns (u, P)."""
    rf, cf, sf = f
    rt, ct, st = t
    # rf (cf + sf (v0 - u)) (v0 - u) - rt (ct + st u) u = 0, quadratic in u.
    a = rf * sf - rt * st
    bb = -(rf * cf + 2 * rf * sf * v0 + rt * ct)
    cc = rf * cf * v0 + rf * sf * v0 * v0
    if abs(a) < 1e-300:
        u = -cc / bb
    else:
        roots = np.roots([a, bb, cc])
        u = float([x.real for x in roots if abs(x.imag) < 1e-12 and 0 <= x.real <= v0][0])
    return u, rt * (ct + st * u) * u


def case_flyer(rep, csph, out, threads):
    deck = os.path.join(DECKS, "flyer_cu_al.toml")
    d = read_deck("flyer_cu_al.toml")
    v0 = d["bodies"][0]["velocity"][0]
    dx = d["bodies"][1]["spacing"]
    # Library sets (csph materials): cu_ofhc rho0 8.93, c0 3.94, s 1.489; al_6061 2.703, 5.24, 1.40.
    cu, al = (8.93, 3.94, 1.489), (2.703, 5.24, 1.40)
    u_ref, P_ref = impedance_match(v0, cu, al)
    rep.info("flyer: impedance-match u (deck comment 1.0425)", u_ref, 1.0425, "linear Us-up")
    rep.info("flyer: impedance-match P (deck comment 18.88)", P_ref, 18.88, "linear Us-up")

    rdir, summ = run_csph(rep, csph, deck, out, "flyer", (), threads)
    s0 = snap.at_time(rdir, 0.0)
    p_init = float(np.linalg.norm((s0["mass"][:, None] * s0["velocity"]).sum(axis=0)))
    tid = snap.material_id(rdir, d["bodies"][1]["material"])
    k = int(round(1.0 / dx ** 2))
    for tt in (0.3, d["run"]["t_end"]):
        s = snap.at_time(rdir, tt)
        m = s["material"] == tid
        x, u, p, h = s["position"][m, 0], s["velocity"][m, 0], s["pressure"][m], s["smoothing_length"][m]
        xc, pl = layer_means(x, p, k)
        x_shock = crossing(xc, pl, 0.5 * P_ref)
        x_int = x.min()
        hm = float(np.median(h))
        sel = (x > x_int + 3 * hm) & (x < x_shock - 3 * hm)
        rep.rel(f"flyer t = {tt:g}: target particle velocity (plateau)", u[sel].mean(), u_ref, 0.02)
        rep.rel(f"flyer t = {tt:g}: target pressure (plateau)", p[sel].mean(), P_ref, 0.02)
        us_ex = al[1] + al[2] * u_ref
        rep.info(f"flyer t = {tt:g}: target shock position (half P)", x_shock, us_ex * tt,
                 "Us t (info)")
    rep.conservation("flyer", summ, momentum_ref=p_init)

    fig, axs = plt.subplots(1, 2, figsize=(14, 4.8), layout="constrained")
    snaps = snap.snapshots(rdir)
    t_end = d["run"]["t_end"]
    norm = matplotlib.colors.Normalize(0.0, t_end)
    cmap = matplotlib.colors.ListedColormap(plt.cm.viridis(np.linspace(0, 0.9, 256)))
    for path in snaps:
        s = snap.load(path)
        x = s["position"][:, 0]
        color = cmap(norm(s["time"]))
        for ax, q in zip(axs, (s["pressure"], s["velocity"][:, 0])):
            c, qb = layer_means(x, q, k)
            ax.plot(c, qb, ".-", ms=2.5, lw=0.8, color=color)
    for ax in axs:
        ax.plot([], [], ".-", color="0.4", lw=0.8, label=f"csph, t = 0, 0.1, ..., {t_end:g} µs (colour)")
    axs[0].axhline(P_ref, color="k", ls="--", lw=1, label=f"impedance match P = {P_ref:.2f} GPa")
    axs[1].axhline(u_ref, color="k", ls="--", lw=1, label=f"impedance match u = {u_ref:.4f} km/s")
    for ax, ylab in zip(axs, ("pressure (GPa)", "velocity u_x (km/s)")):
        ax.axvline(0.0, color="0.6", lw=0.8)
        ax.set_xlabel("x (mm)   (Cu flyer x < 0, Al target x > 0 at t = 0)")
        ax.set_ylabel(ylab)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7.5, loc="lower left", framealpha=0.9)
    fig.suptitle(f"Cu flyer ({v0:g} km/s) on Al 6061: layer means ({k} particles each), spacing {dx:g} mm")
    fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=cmap), ax=list(axs), label="t (µs)", fraction=0.025,
                 pad=0.01)
    return save_fig(fig, out, "flyer")


CASES = {"sod": case_sod, "sod_summation": case_sod_summation, "noh": case_noh, "noh_mean": case_noh_mean, "sedov": case_sedov, "flyer": case_flyer}
# Cases of later capabilities live in their own modules beside this file (cases_*.py); each
# module has a CASES dict of its own, with functions of the same signature, and may use the
# helpers above through `import verify`.
sys.modules.setdefault("verify", sys.modules[__name__])
for _mod in ("cases_solids", "cases_b4c", "cases_explosive", "cases_burn", "cases_packing",
             "cases_shell", "cases_implosion"):
    try:
        CASES.update(__import__(_mod).CASES)
    except ModuleNotFoundError as _ex:
        if _ex.name != _mod:
            raise


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--csph", required=True, help="the csph executable")
    ap.add_argument("--case", required=True, choices=sorted(CASES))
    ap.add_argument("--out", required=True, help="output directory (runs, result.json, figure)")
    ap.add_argument("--threads", type=int, default=int(os.environ.get("OMP_NUM_THREADS", "2") or 2))
    a = ap.parse_args(argv)
    csph = os.path.abspath(a.csph)
    os.makedirs(a.out, exist_ok=True)
    rep = Report(a.case)
    t0 = time.monotonic()
    print(f"verification case '{a.case}' ({csph}, {a.threads} threads)", flush=True)
    fig = None
    error = None
    try:
        fig = CASES[a.case](rep, csph, a.out, a.threads)
    except Exception as ex:  # a failed run or analysis is a failed case, reported as such
        error = f"{type(ex).__name__}: {ex}"
        rep.check("case ran to completion", error, "", "", False)
    total = time.monotonic() - t0
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = ru.ru_utime + ru.ru_stime
    print()
    print(rep.table())
    print()
    verdict = "PASS" if rep.passed else "FAIL"
    nfail = sum(r["result"] == "FAIL" for r in rep.rows)
    print(f"case {a.case}: {verdict} ({nfail} failed of {sum(r['result'] != 'INFO' for r in rep.rows)} "
          f"criteria), {total:.1f} s wall, csph {cpu:.1f} s CPU; figure {fig}")
    with open(os.path.join(a.out, "result.json"), "w") as f:
        json.dump(dict(case=a.case, passed=rep.passed, wall_seconds=round(total, 2),
                       csph_cpu_seconds=round(cpu, 2), figure=fig,
                       error=error, runs=rep.runs, criteria=rep.rows), f, indent=2)
    return 0 if rep.passed else 1


if __name__ == "__main__":
    sys.exit(main())
