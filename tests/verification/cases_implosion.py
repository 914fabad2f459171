"""Imploding lead shells against a 1-D Lagrangian reference (issue 10 item 6; E114).

    /usr/bin/python3 tests/verification/verify.py --csph build/csph --case pb_implosion --out build/verification/pb_implosion

pb_implosion        the lead shell of the paper (32-35 mm, pb_shell_paper, spacing 0.8 mm) imploded
                    at 1 km/s: decks/pb_shell_isotropy.toml, run to 18 us instead of its 14. Its
                    middle spalls (the 1-D solution fails 42 % of the mass in tension), the shell
                    thickens from 3 to 16 mm, and the 1-D inner surface reaches 5.3 mm.
pb_implosion_thick  a thick lead shell (20-35 mm, spacing 1 mm) imploded at 1 km/s to 6.5 us
                    (decks/pb_shell_implosion_thick.toml): the inner surface accelerates to r_in
                    3.4 mm and the shell carries 20-70 GPa; nothing fails in tension.

Both run to 0.95 of the time the 1-D inner surface takes to reach the centre (18.95 and 6.86 us).

The reference is csph_shell1d (tools/shell1d.cpp, built next to csph) with the deck's lead
parameters and 5 micron cells; its surfaces move by less than 0.005 mm between 20 and 5 micron
cells. Every particle is compared with the 1-D mass element of the same initial radius (a
Lagrangian label): delta_i(t) = |x_i(t)| - r_1D(|x_i(0)|, t). The particles are split into thirds by
their initial radius. Criteria: at every snapshot (1 us apart) the mean delta of each third within
one particle spacing, and the rms delta at t_end within one spacing. Reported: each third's median
density over the 1-D density of the same mass element at t_end. OUT/history.csv has, per snapshot,
each third's mean delta, radius and pressure (csph and 1-D) and that density ratio.
"""
import os
import tomllib

import numpy as np

from verify import DECKS, plt, run_csph, save_fig
import snap
from timing import run_timed

TOL_SPACINGS = 1.0
CELL = 0.005  # mm, the 1-D cells


def shell1d(csph, rep, lead, inner, outer, v0, t_end, out_every):
    """Node radii, cell densities and pressures of csph_shell1d: {t: (r0, r, rho, p)} at every
    output time."""
    exe = os.path.join(os.path.dirname(os.path.abspath(csph)), "csph_shell1d")
    cmd = [exe, "--inner", inner, "--outer", outer, "--v0", v0, "--t-end", t_end, "--dx", CELL,
           "--rho0", lead["rho0"], "--c0", lead["c0"], "--s", lead["s"], "--gamma0", lead["gamma0"],
           "--q", lead.get("gruneisen_q", 0.0), "--p-cav", lead.get("cavitation_pressure", 0.0),
           "--out-every", out_every, "--profiles", 1]
    cmd = [str(c) for c in cmd]
    proc, wall, cpu = run_timed(cmd, merge_stderr=False)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} exited with status {proc.returncode}: {proc.stderr[-2000:]}")
    rep.runs["shell1d"] = dict(command=" ".join([os.path.basename(exe)] + cmd[1:]),
                               wall_seconds=round(wall, 2), cpu_seconds=round(cpu, 2))
    rows = np.array([[float(v) for v in ln.split(",")[1:]] for ln in proc.stdout.splitlines()
                     if ln.startswith("P,")])
    summary = [ln.split(",") for ln in proc.stdout.splitlines() if ln and ln[0].isdigit()]
    prof = {}
    for t in np.unique(rows[:, 0]):
        sel = rows[:, 0] == t
        prof[float(t)] = (rows[sel, 1], rows[sel, 2], rows[sel, 3], rows[sel, 4])
    failed = max(float(r[6]) for r in summary)
    rep.check("1-D reference: largest total energy error over the initial kinetic energy (E111c)",
              max(abs(float(r[7])) for r in summary), 0.0, "<= 1e-12",
              max(abs(float(r[7])) for r in summary) <= 1e-12)
    return prof, failed


def implosion(rep, csph, out, threads, deck_name, case, sets=()):
    deck = os.path.join(DECKS, deck_name)
    rdir, summ = run_csph(rep, csph, deck, out, "run", sets=sets, threads=threads)
    rep.conservation("run", summ)
    with open(os.path.join(rdir, "used_deck.toml"), "rb") as f:
        used = tomllib.load(f)
    body = used["bodies"][0]
    dx = body["spacing"]
    sh = body["shape"]["spherical_shell"]
    prof, failed = shell1d(csph, rep, used["materials"][body["material"]], sh["inner"], sh["outer"],
                           -body["radial_velocity"], used["run"]["t_end"], 1.0)
    rep.info("1-D reference: largest fraction of the mass failed in tension", failed)
    paths = snap.snapshots(rdir)
    s0 = snap.load(paths[0])
    o0 = np.argsort(s0["id"])
    r0 = np.linalg.norm(s0["position"], axis=1)[o0]
    third = np.empty(r0.size, int)
    third[np.argsort(r0, kind="stable")] = np.arange(r0.size) * 3 // r0.size
    names = ("inner third", "mid third", "outer third")
    # Per snapshot at a 1-D output time: t; per third (inner, mid, outer) the mean delta, the mean
    # radius (csph, 1-D), the mean pressure (csph, 1-D) and the median density over the 1-D
    # density of the same mass element; the rms delta over all particles.
    cols = ["t", "rms"] + [f"{q}_{k}" for q in ("delta", "r", "r1d", "p", "p1d", "rho_ratio")
                           for k in range(3)]
    h = {c: [] for c in cols}
    for p in paths[1:]:
        s = snap.load(p)
        t = float(s["time"])
        tk = min(prof, key=lambda u: abs(u - t))
        if abs(tk - t) > 1e-2:
            continue
        o = np.argsort(s["id"])
        if not np.array_equal(s["id"][o], s0["id"][o0]):
            raise RuntimeError(f"{p}: not the particles of the first snapshot (the comparison needs every one)")
        rq0, rq, rhoq, pq = prof[tk]
        r, ref = np.linalg.norm(s["position"], axis=1)[o], np.interp(r0, rq0, rq)
        d = r - ref
        per = {"delta": d, "r": r, "r1d": ref, "p": s["pressure"][o], "p1d": np.interp(r0, rq0, pq)}
        h["t"].append(t)
        h["rms"].append(float(np.sqrt(np.mean(d * d))))
        for k in range(3):
            sel = third == k
            for q, v in per.items():
                h[f"{q}_{k}"].append(float(v[sel].mean()))
            h[f"rho_ratio_{k}"].append(float(np.median(s["density"][o][sel] / np.interp(r0[sel], rq0, rhoq))))
    h = {c: np.array(v) for c, v in h.items()}
    if h["t"].size == 0:
        rep.check("snapshots at the 1-D output times", 0, 1, ">= 1", False)
        return None
    np.savetxt(os.path.join(out, "history.csv"), np.column_stack([h[c] for c in cols]), delimiter=",",
               header=",".join(cols), comments="", fmt="%.6g")
    for k in range(3):
        worst = h[f"delta_{k}"][np.argmax(np.abs(h[f"delta_{k}"]))] / dx
        rep.check(f"{names[k]}, mean of |x| - r_1D, largest over the snapshots (spacings): "
                  f"offset of {names[k]}, worst", worst, 0.0, f"abs <= {TOL_SPACINGS:g}",
                  abs(worst) <= TOL_SPACINGS)
    te = h["t"][-1]
    rms = h["rms"][-1] / dx
    rep.check(f"t = {te:g} us, rms of |x| - r_1D over all particles (spacings): rms offset",
              rms, 0.0, f"<= {TOL_SPACINGS:g}", rms <= TOL_SPACINGS)
    for k in range(3):
        rep.info(f"t = {te:g} us: {names[k]}, median density / 1-D density of the same mass element",
                 h[f"rho_ratio_{k}"][-1])

    fig, ax = plt.subplots(1, 3, figsize=(15, 4.2), layout="constrained")
    for k, c in enumerate(("C0", "C1", "C2")):
        ax[0].plot(h["t"], h[f"r_{k}"], "o", color=c, ms=4, label=f"{names[k]}: csph")
        ax[0].plot(h["t"], h[f"r1d_{k}"], "-", color=c, lw=1, label=f"{names[k]}: 1-D")
        ax[1].plot(h["t"], h[f"delta_{k}"] / dx, "o-", color=c, ms=3, label=names[k])
        ax[2].plot(h["t"], h[f"p_{k}"], "o", color=c, ms=4, label=f"{names[k]}: csph")
        ax[2].plot(h["t"], h[f"p1d_{k}"], "-", color=c, lw=1, label=f"{names[k]}: 1-D")
    ax[1].plot(h["t"], h["rms"] / dx, "k--", lw=1, label="rms over all particles")
    ax[1].axhspan(-TOL_SPACINGS, TOL_SPACINGS, color="0.9", zorder=0)
    ax[0].set_xlabel("t (us)")
    ax[0].set_ylabel("mean radius (mm)")
    ax[1].set_xlabel("t (us)")
    ax[1].set_ylabel("|x| - r_1D (spacings)")
    ax[2].set_xlabel("t (us)")
    ax[2].set_ylabel("mean pressure of the third (GPa)")
    for a in ax:
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    fig.suptitle(f"Lead shell {sh['inner']:g}-{sh['outer']:g} mm imploded at {-body['radial_velocity']:g} km/s, "
                 f"spacing {dx:g} mm, against the 1-D Lagrangian solution")
    return save_fig(fig, out, case)


def case_pb_implosion(rep, csph, out, threads):
    return implosion(rep, csph, out, threads, "pb_shell_isotropy.toml", "pb_implosion", ["run.t_end=18.0"])


def case_pb_implosion_thick(rep, csph, out, threads):
    return implosion(rep, csph, out, threads, "pb_shell_implosion_thick.toml", "pb_implosion_thick")


CASES = {"pb_implosion": case_pb_implosion, "pb_implosion_thick": case_pb_implosion_thick}
