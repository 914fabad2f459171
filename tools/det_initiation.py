#!/usr/bin/python3
"""Initiation by a point detonator and the diverging detonation against the spacing (issue 10
items 2 and 4): decks/he_spherical.toml (ignition and growth, the run defaults) with the
detonator at the origin given radius 0, so that what it lights is the rule of E98 alone
(min_radius_spacings, booster_radius: their defaults unless --set changes them).

    nice -n 5 /usr/bin/python3 tools/det_initiation.py --csph build/csph --out build/det_init \
        [--spacings 1.5,1.0,0.5,0.2,0.1,0.05] [--threads 2] [--set detonators.0.booster_radius=4 ...] \
        [--plot docs/figures/verification/det_initiation.png]

Per spacing dx: an octant cube of edge L = max(k dx, min(6, 80 dx)) mm (k = --edge-spacings,
default 60; symmetry planes x, y, z = 0), t_end = 0.8 L / D_CJ, 16 snapshots. The front is the
radius where the mean lambda of spherical shells (width max(dx / 2, 0.05) mm) crosses 0.5; shells
within 2 dx of the cube's edge are left out. The front speed is the slope of the front over the
last quarter of the run, p_front the largest shell-mean pressure within 2 dx behind the front at
t_end. A run counts as 'detonating' when that speed is within 5 % of D_CJ and p_front is at least
0.7 P_CJ (the smeared von Neumann spike sits above P_CJ); 'building' when the speed is at least
0.6 D_CJ; 'failed' otherwise. The curvature law D(R) = D_p (1 - A / R) (E110) is a line through
the local front speeds between snapshots against 1 / R over the second half of the run; it gives
D_p, the planar speed the wave tends to, and A, the length that sets its deficit at a radius R.
With --plot the figure also shows the model's own D(R), from the 1-D reference csph_det1d
(tools/det1d.cpp, 0.02 mm cells, the same initiation; OUT/det1d_reference.csv).
--table prints the front speed over D_CJ at fixed radii (csph: over two snapshot intervals; the
1-D reference: window_speed, a line over +-0.4 us). Results go to OUT/results.json; runs that are
there are not repeated.
"""
import json
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests", "verification"))
import snap  # noqa: E402
from verify import DECKS, crossing, run_cached, study_parser, study_runs  # noqa: E402
from cases_explosive import cj_state, shell_means  # noqa: E402
from det1d_ref import det1d, local_speed, window_speed  # noqa: E402


def edge(dx, k):
    return max(k * dx, min(6.0, 80 * dx))


def front_history(rdir, dx, L):
    """Times, lambda = 0.5 front radius and the pressure just behind it, one row per snapshot."""
    rows = []
    for path in snap.snapshots(rdir):
        s = snap.load(path)
        if s["time"] <= 0:
            continue
        rc, lam, pr = shell_means(s, max(dx / 2, 0.05), L - 2 * dx)
        ok = np.isfinite(lam)
        rf = crossing(rc[ok], lam[ok], 0.5)
        near = ok & (rc > rf - 2 * dx) & (rc < rf + dx)
        rows.append((s["time"], rf, float(np.nanmax(pr[near])) if np.any(near) else float("nan")))
    return np.array(rows)


def run(csph, out, dx, sets, threads, k):
    L = edge(dx, k)
    cj = cj_state()
    t_end = 0.8 * L / cj["d"]
    rdir = run_cached(csph, os.path.join(DECKS, "he_spherical.toml"), out, f"dx{dx:g}_L{L:g}",
                      [f"bodies.0.spacing={dx}", f"bodies.0.shape={{box={{lo=[0,0,0],hi=[{L},{L},{L}]}}}}",
                       "detonators.0.radius=0", f"run.t_end={t_end}", f"output.snapshot_every={t_end / 16}"] + sets,
                      threads)
    h = front_history(rdir, dx, L)
    ts, rf, pf = h[:, 0], h[:, 1], h[:, 2]
    good = np.isfinite(rf)
    late = good & (ts >= 0.75 * t_end - 1e-9)
    speed = float(np.polyfit(ts[late], rf[late], 1)[0]) if np.count_nonzero(late) >= 2 else float("nan")
    # The curvature law D(R) = D_p (1 - A / R): a line through the local speeds between snapshots
    # against 1 / R over the second half of the run (E110).
    mid = good & (ts >= 0.5 * t_end - 1e-9)
    tm, rm = ts[mid], rf[mid]
    v, rc = np.diff(rm) / np.diff(tm), 0.5 * (rm[1:] + rm[:-1])
    b, d_p = np.polyfit(1.0 / rc, v, 1) if len(v) >= 3 else (float("nan"), float("nan"))
    summ = snap.summary(rdir)
    det = summ["detonators"][0]
    p_end = float(pf[-1])
    if abs(speed / cj["d"] - 1) <= 0.05 and p_end >= 0.7 * cj["p"]:
        verdict = "detonating"
    elif speed >= 0.6 * cj["d"]:
        verdict = "building"
    else:
        verdict = "failed"
    return dict(dx=dx, L=L, t_end=t_end, particles=summ.get("particles_initial"), steps=summ.get("steps"),
                lit_radius=det["radius_used"], lit=det["particles_lit"], booster_radius=det["booster_radius"],
                booster=det["booster_particles"], speed=speed, speed_err=speed / cj["d"] - 1,
                front_end=float(rf[good][-1]), p_front=p_end, verdict=verdict,
                d_planar_fit=float(d_p), curvature_length=float(-b / d_p),
                energy=summ["conservation"]["energy_relative_error"], wall_s=summ.get("wall_seconds"),
                history=[list(map(float, row)) for row in h])


def main():
    ap = study_parser(__doc__, "1.5,1.0,0.5,0.2,0.1,0.05")
    ap.add_argument("--edge-spacings", type=float, default=60.0,
                    help="k in L = max(k dx, min(6, 80 dx)) mm")
    ap.add_argument("--plot")
    ap.add_argument("--table", action="store_true",
                    help="print the front speed over D_CJ at fixed radii, every run and the 1-D reference")
    a = ap.parse_args()
    path = os.path.join(a.out, "results.json")
    res = {(r["dx"], r["L"]): r for r in (json.load(open(path)) if os.path.exists(path) else [])}
    for dx, r in study_runs(a, run, a.edge_spacings):
        res[(dx, r["L"])] = r
        json.dump(sorted(res.values(), key=lambda r: (r["dx"], r["L"])), open(path, "w"), indent=1)
        print(f"dx {dx:5g} mm, L {r['L']:g} mm, {r['particles']} particles, {r['steps']} steps: lit "
              f"{r['lit_radius']:.2f} mm ({r['lit']}), booster {r['booster_radius']:g} mm ({r['booster']}); front "
              f"{r['front_end']:.2f} mm at {r['t_end']:.3f} us, speed {r['speed']:.3f} km/s "
              f"({100 * r['speed_err']:+.1f} %), p behind {r['p_front']:.1f} GPa: {r['verdict']}; "
              f"D(R) = {r['d_planar_fit']:.3f} (1 - {r['curvature_length']:.2f} mm / R)", flush=True)
    # The model's own D(R): the 1-D reference csph_det1d (E110; verification case he_det1d_reference),
    # 0.02 mm cells, the same initiation (lit 3 spacings of 0.05 mm, 2 mm booster).
    ref_path = os.path.join(a.out, "det1d_reference.csv")
    if (a.plot or a.table) and not os.path.exists(ref_path):
        h = det1d(a.csph, None, "reference", "--geometry", "spherical", "--dx", 0.02, "--length", 100,
                  "--t-end", 10.0, "--lit", 0.15, "--booster", 2, "--out-every", 0.05)
        np.savetxt(ref_path, h, delimiter=",", header="t_us,front_mm,p_peak_GPa,energy_error_Qm")
    if a.table:
        cj = cj_state()
        radii = (5, 7, 10, 15, 20, 30, 40, 60)
        print("| run | " + " | ".join(f"R = {R} mm" for R in radii) + " |")
        for r in sorted(res.values(), key=lambda r: (-r["dx"], r["L"])):
            h = np.array(r["history"])
            h = h[np.isfinite(h[:, 1])]
            rr, v = local_speed(h)  # over two snapshot intervals
            cells = [f"{np.interp(R, rr, v) / cj['d']:.3f}" if rr[0] <= R <= rr[-1] else "" for R in radii]
            print(f"| csph {r['dx']:g} mm, L {r['L']:g} mm | " + " | ".join(cells) + " |")
        h = np.loadtxt(ref_path, delimiter=",")
        cells = [f"{window_speed(h, R) / cj['d']:.3f}" if h[0, 1] < R < h[-1, 1] else "" for R in radii]
        print("| 1-D reference, 0.02 mm cells | " + " | ".join(cells) + " |")
    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        cj = cj_state()
        fig, axs = plt.subplots(1, 2, figsize=(13, 4.6), layout="constrained")
        for k, r in enumerate(sorted(res.values(), key=lambda r: (r["dx"], r["L"]))):
            h = np.array(r["history"])
            h = h[np.isfinite(h[:, 1])]
            lab = f"{r['dx']:g} mm, L {r['L']:g} mm"
            axs[0].plot(h[:, 0], h[:, 1], "o-", ms=3, color=f"C{k}",
                        label=f"{lab} ({r['verdict']}, {100 * r['speed_err']:+.1f} %)")
            tt = np.array([0.0, r["t_end"]])
            axs[0].plot(tt, cj["d"] * tt, ":", color=f"C{k}", lw=0.8)
            v, rc = np.diff(h[:, 1]) / np.diff(h[:, 0]), 0.5 * (h[1:, 1] + h[:-1, 1])
            axs[1].plot(rc, v / cj["d"], "o", ms=3, color=f"C{k}", label=lab)
            if np.isfinite(r["curvature_length"]) and r["curvature_length"] > 0 and 0.8 * cj["d"] < r["d_planar_fit"] < 1.1 * cj["d"]:
                rr = np.linspace(rc[len(rc) // 2], rc[-1], 20)
                axs[1].plot(rr, r["d_planar_fit"] * (1 - r["curvature_length"] / rr) / cj["d"], "-", color=f"C{k}",
                            lw=1, label=f"E110: {r['d_planar_fit']:.2f} (1 - {r['curvature_length']:.2f} mm / R)")
        axs[0].set_xlabel("t (µs)")
        axs[0].set_ylabel("front radius (mm)")
        axs[0].set_xscale("log")
        axs[0].set_yscale("log")
        axs[0].set_title("λ = 0.5 front (dotted: D_CJ t)")
        rr, vv = local_speed(np.loadtxt(ref_path, delimiter=","))
        axs[1].plot(rr, vv / cj["d"], "k-", lw=1.5, label="1-D reference, 0.02 mm cells (csph_det1d)")
        axs[1].axhline(1.0, color="0.5", ls="--", label="D_CJ")
        axs[1].set_xscale("log")
        axs[1].set_ylim(0.4, 1.1)
        axs[1].set_xlabel("front radius R (mm)")
        axs[1].set_ylabel("local front speed / D_CJ")
        axs[1].set_title("speed between snapshots; lines: E110 fit over the second half")
        axs[0].legend(fontsize=7, loc="upper left")
        axs[1].legend(fontsize=7, loc="lower right", ncol=2)
        for ax in axs:
            ax.grid(alpha=0.3, which="both")
        fig.suptitle("PBX-9404, point detonator at the origin (E98: lit radius and booster), ignition and growth")
        fig.savefig(a.plot, dpi=90)


if __name__ == "__main__":
    sys.exit(main())
