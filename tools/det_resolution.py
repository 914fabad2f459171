#!/usr/bin/python3
"""Planar detonation speed and the pressure behind the reaction zone against the spacing
(issue 10 item 2): decks/he_planar.toml (ignition and growth, the run defaults) at several spacings.

    nice -n 5 /usr/bin/python3 tools/det_resolution.py --csph build/csph --out build/det_res \
        [--spacings 0.05,0.1,0.2,0.5,1.0] [--set run.h_factor=1.2 ...] [--plot docs/figures/verification/det_resolution.png]

Per spacing dx: bar length L = max(16, 64 dx) mm, a periodic cross-section of 4 dx (the kernel
support stays inside one period), t_end = 0.9 L / D_CJ, ten snapshots. D is the slope of the
lambda = 0.5 front over t >= 0.4 t_end (as in he_planar); P behind the zone is the Taylor-wave
profile fitted over [x_f - max(1.5, 6 dx), x_f - max(0.4, 2 dx)] and extrapolated to the front.
rho/rho_layer is the products' continuity density over their layer density (cases_explosive.density_ratio)
from a quarter of the front's distance to 4 spacings behind the front.
Results go to OUT/results.json; runs that are there are not repeated.
"""
import json
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests", "verification"))
import snap  # noqa: E402
from verify import DECKS, run_cached, study_parser, study_runs  # noqa: E402
from cases_explosive import cj_state, density_ratio, front_history, pressure_behind  # noqa: E402


def run(csph, out, dx, sets, threads):
    L = max(16.0, 64 * dx)
    w = 4 * dx
    cj = cj_state()
    t_end = 0.9 * L / cj["d"]
    rdir = run_cached(csph, os.path.join(DECKS, "he_planar.toml"), out, f"dx{dx:g}",
                      [f"bodies.0.spacing={dx}", f"bodies.0.shape={{box={{lo=[0,0,0],hi=[{L},{w},{w}]}}}}",
                       f"boundaries.1.hi={w}", f"boundaries.2.hi={w}", f"detonators.0.position=[0,{w / 2},{w / 2}]",
                       f"run.t_end={t_end}", f"output.snapshot_every={t_end / 10}"] + sets, threads)
    ts, xf, prof = front_history(rdir, 16)
    late = ts >= 0.4 * t_end
    D = float(np.polyfit(ts[late], xf[late], 1)[0])
    _, xc, pc, lc = prof[-1]
    P = pressure_behind(xc, pc, lc, max(1.5, 6 * dx), max(0.4, 2 * dx))
    summ = snap.summary(rdir)
    return dict(dx=dx, L=L, particles=summ.get("particles_initial"), steps=summ.get("steps"),
                D=D, D_err=D / cj["d"] - 1, P=P, P_err=P / cj["p"] - 1,
                rho_ratio=density_ratio(snap.last(rdir), 16, w * w, 0.25 * xf[-1], xf[-1] - 4 * dx),
                p_peak=float(pc.max()), energy=summ["conservation"]["energy_relative_error"])


def main():
    ap = study_parser(__doc__, "1.0,0.5,0.2,0.1,0.05")
    ap.add_argument("--plot")
    ap.add_argument("--label", default="run defaults")
    ap.add_argument("--extra", action="append", default=[],
                    help="OUT=LABEL: also plot the results.json of another --out (another scheme)")
    a = ap.parse_args()
    res = []
    for dx, r in study_runs(a, run):
        res.append(r)
        print(f"dx {dx:5g} mm: D {r['D']:.4f} km/s ({100 * r['D_err']:+.2f} %), P behind {r['P']:.2f} GPa "
              f"({100 * r['P_err']:+.1f} %), peak {r['p_peak']:.1f}, rho/rho_layer {r['rho_ratio']:.3f}, "
              f"{r['particles']} particles, {r['steps']} steps",
              flush=True)
    json.dump(res, open(os.path.join(a.out, "results.json"), "w"), indent=1)
    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(7.2, 4.4))
        sets = [(res, a.label)] + [(json.load(open(os.path.join(e.split("=")[0], "results.json"))),
                                    e.split("=", 1)[1]) for e in a.extra]
        for k, (rs, label) in enumerate(sets):
            rs = sorted(rs, key=lambda r: r["dx"])
            dx = [r["dx"] for r in rs]
            ax.semilogx(dx, [100 * r["D_err"] for r in rs], "o-", color=f"C{k}", label=f"D / D_CJ - 1, {label}")
            ax.semilogx(dx, [100 * r["P_err"] for r in rs], "s--", color=f"C{k}", ms=4,
                        label=f"P behind the zone / P_CJ - 1, {label}")
        ax.axhspan(-1, 1, color="0.85", zorder=0, label="±1 %")
        ax.set_xlabel("spacing (mm)")
        ax.set_ylabel("error (%)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        ax.set_title("PBX-9404 planar detonation, ignition and growth")
        fig.tight_layout()
        fig.savefig(a.plot, dpi=90)


if __name__ == "__main__":
    sys.exit(main())
