#!/usr/bin/python3
"""Sedov-Taylor blast wave (decks/sedov.toml) at several spacings: how the two shock-radius
measures of the `sedov` case converge, and with which continuity form (issue 10 item 1).

    nice -n 5 /usr/bin/python3 tools/sedov_resolution.py --csph build/csph --out build/sedov_res \
        [--spacings 0.05,0.025] [--set run.continuity=mean ...]

Per spacing dx: the deck as it is with bodies.0.spacing = dx (the energy source keeps its radius
0.15). At t = 0.2, 0.35, 0.5 it prints the radius of the density peak (the case's criterion), the
radius of the half-height of the binned jump on the outer side (the Noh case's measure), both
against R(t) of the similarity solution, and the peak density (exact 6). Bins are dx/2 wide.
Results go to OUT/results.json; runs that are there are not repeated.
"""
import json
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests", "verification"))
import verify  # noqa: E402  (before the case modules)
import exact  # noqa: E402
import snap  # noqa: E402

TIMES = (0.2, 0.35, 0.5)


def run(csph, out, dx, sets, threads):
    d = verify.read_deck("sedov.toml")
    E = 8.0 * d["energy_sources"][0]["energy"]  # the octant holds E/8
    rho0 = d["bodies"][0]["density"]
    rmax = d["bodies"][0]["shape"]["box"]["hi"][0]
    _, xi0 = exact.sedov_alpha(1.4)
    rdir = verify.run_cached(csph, os.path.join(verify.DECKS, "sedov.toml"), out, f"dx{dx:g}",
                             [f"bodies.0.spacing={dx}"] + sets, threads)
    rows = []
    for tt in TIMES:
        s = snap.at_time(rdir, tt)
        r = np.linalg.norm(s["position"], axis=1)
        R = xi0 * (E * tt * tt / rho0) ** 0.2
        c, rb = verify.radial_profile(r, s["density"], 0.5 * dx, rmax)
        rp, rhop = verify.peak_radius(c, rb)
        rh = verify.half_height_radius(c, rb, rho0)
        rows.append(dict(t=tt, R=R, r_peak=rp, r_half=rh, rho_peak=rhop))
    summ = snap.summary(rdir)
    return dict(dx=dx, particles=summ.get("particles_initial"), steps=summ.get("steps"), times=rows)


def main():
    ap = verify.study_parser(__doc__, "0.05,0.025")
    a = ap.parse_args()
    res = []
    for dx, r in verify.study_runs(a, run):
        res.append(r)
        for q in r["times"]:
            print(f"dx {dx:g}, t = {q['t']:g}: density peak at {q['r_peak']:.4f} ({100 * (q['r_peak'] / q['R'] - 1):+.1f} %), "
                  f"half-height at {q['r_half']:.4f} ({100 * (q['r_half'] / q['R'] - 1):+.1f} %), R = {q['R']:.4f}; "
                  f"peak density {q['rho_peak']:.2f} (exact 6); {r['particles']} particles, {r['steps']} steps",
                  flush=True)
    json.dump(res, open(os.path.join(a.out, "results.json"), "w"), indent=1)


if __name__ == "__main__":
    main()
