#!/usr/bin/python3
"""Every verification case x every candidate scheme setting (issue 10 item 1).

    nice -n 5 /usr/bin/python3 tools/scheme_table.py --csph build/csph --out build/scheme_table \
        [--candidates A,B] [--cases sod,noh]  # runs what is missing, then prints the table
    /usr/bin/python3 tools/scheme_table.py --out build/scheme_table --table   # table only

Each cell is one `tests/verification/verify.py --case CASE` run with the candidate's settings
given to every csph run of the case through CSPH_VERIFY_SETS (after the deck's and the case's own
values, so a deck's scheme override does not count). Results accumulate in OUT/CAND/CASE/result.json;
a cell already there is not re-run. One case at a time, one thread.
"""
import argparse
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# name: (label, settings); every setting of the scheme is given, so the deck's own do not count.
CANDIDATES = {
    "A": ("riemann, Wendland C2, h 1.2", ["run.continuity=riemann", "run.kernel=wendland_c2", "run.h_factor=1.2"]),
    "B": ("mean, Wendland C2, h 1.2", ["run.continuity=mean", "run.kernel=wendland_c2", "run.h_factor=1.2"]),
    "C": ("mean, Wendland C2, h 1.0", ["run.continuity=mean", "run.kernel=wendland_c2", "run.h_factor=1.0"]),
    "D": ("mean, Wendland C2, h 1.5", ["run.continuity=mean", "run.kernel=wendland_c2", "run.h_factor=1.5"]),
    "E": ("riemann, Wendland C2, h 1.5", ["run.continuity=riemann", "run.kernel=wendland_c2", "run.h_factor=1.5"]),
    "F": ("mean, cubic spline, h 1.5", ["run.continuity=mean", "run.kernel=cubic_spline", "run.h_factor=1.5"]),
    "G": ("mean, Wendland C2, h 1.35", ["run.continuity=mean", "run.kernel=wendland_c2", "run.h_factor=1.35"]),
    "H": ("mean, cubic spline, h 1.35", ["run.continuity=mean", "run.kernel=cubic_spline", "run.h_factor=1.35"]),
    "I": ("mean, cubic spline, h 1.2", ["run.continuity=mean", "run.kernel=cubic_spline", "run.h_factor=1.2"]),
    "J": ("riemann + volume consistency 1, Wendland C2, h 1.2",
          ["run.continuity=riemann", "run.kernel=wendland_c2", "run.h_factor=1.2", "run.volume_consistency=1"]),
    "K": ("riemann + own continuity gradient, Wendland C2, h 1.2",
          ["run.continuity=riemann", "run.kernel=wendland_c2", "run.h_factor=1.2", "run.continuity_gradient=own"]),
    "L": ("riemann + own continuity gradient, Wendland C2, h 2.0",
          ["run.continuity=riemann", "run.kernel=wendland_c2", "run.h_factor=2.0", "run.continuity_gradient=own"]),
    "M": ("riemann + h from the moment's shape, Wendland C2, h 1.2",
          ["run.continuity=riemann", "run.kernel=wendland_c2", "run.h_factor=1.2", "run.h_adapt=shape"]),
    "N": ("riemann + own continuity gradient + h from the moment's shape, Wendland C2, h 1.2",
          ["run.continuity=riemann", "run.kernel=wendland_c2", "run.h_factor=1.2", "run.continuity_gradient=own",
           "run.h_adapt=shape"]),
    "O": ("riemann + volume consistency 1 + own continuity gradient + h from the moment's shape, Wendland C2, h 1.2",
          ["run.continuity=riemann", "run.kernel=wendland_c2", "run.h_factor=1.2", "run.volume_consistency=1",
           "run.continuity_gradient=own", "run.h_adapt=shape"]),
}
for _k, (_l, _s) in CANDIDATES.items():
    _s += ["run.reconstruction=muscl", "run.riemann=dukowicz"]
    if not any(s.startswith("run.volume_consistency=") for s in _s):
        _s.append("run.volume_consistency=0")
    if not any(s.startswith("run.continuity_gradient=") for s in _s):
        _s.append("run.continuity_gradient=pair")
    if not any(s.startswith("run.h_adapt=") for s in _s):
        _s.append("run.h_adapt=none")

CASES = ["sod", "noh", "sedov", "flyer", "elastic_wave", "elastic_plastic", "plate_oscillation",
         "plate_impact_b4c", "he_planar", "he_planar_programmed", "he_shock_initiation",
         "he_curved_programmed", "isotropy", "he_spherical", "shell", "he_inert_shock", "pb_implosion",
         "pb_implosion_thick"]

# The criterion shown in a cell (substring of its name), where the case has several.
HEADLINE = {
    "sod": "dx 0.005/0.01: plateau p", "noh": "post-shock density", "sedov": "t = 0.5: shock radius",
    "flyer": "t = 0.6: target pressure", "elastic_wave": "elastic wave speed",
    "elastic_plastic": "precursor sigma_x", "plate_oscillation": "period",
    "plate_impact_b4c": "rms", "he_planar": "D", "he_planar_programmed": "D",
    "he_spherical": "front speed", "he_curved_programmed": "arrival", "isotropy": "relaxed",
    "shell": "arrival", "he_inert_shock": "v = 2 km/s: p", "pb_implosion": "rms offset",
    "pb_implosion_thick": "rms offset",
}


def run_cell(csph, out, cand, case):
    d = os.path.join(out, cand, case)
    if os.path.exists(os.path.join(d, "result.json")):
        return
    env = dict(os.environ, CSPH_VERIFY_SETS=";".join(CANDIDATES[cand][1]), OMP_NUM_THREADS="1",
               PYTHONDONTWRITEBYTECODE="1")
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "stdout.txt"), "w") as f:
        subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "tests/verification/verify.py"),
                        "--csph", csph, "--case", case, "--out", d, "--threads", "1"],
                       stdout=f, stderr=subprocess.STDOUT, cwd=ROOT, env=env)
    print(f"{cand} {case}: {cell(out, cand, case)}", flush=True)


def rel(r):
    m, ref = r.get("measured"), r.get("reference")
    if not str(r.get("tolerance", "")).startswith("rel.") and isinstance(m, (int, float)):
        return f"{m:.10g}" if abs(m - round(m)) < 1e-6 and m != round(m) else f"{m:.4g}"
    if isinstance(m, (int, float)) and isinstance(ref, (int, float)) and ref:
        return f"{100 * (m - ref) / abs(ref):+.1f} %"
    return f"{m:.4g}" if isinstance(m, (int, float)) else str(m)[:30]


def cell(out, cand, case):
    p = os.path.join(out, cand, case, "result.json")
    if not os.path.exists(p):
        return "not run"
    res = json.load(open(p))
    crit = [r for r in res["criteria"] if r["result"] != "INFO"]
    fails = [r for r in crit if r["result"] == "FAIL"]
    if res.get("error"):
        return "FAIL (run stopped)"
    if fails:  # a "|" in a criterion's name would split the markdown cell
        return "FAIL: " + "; ".join(f"{r['name'].split(':')[-1].strip()[:28]} {rel(r)}"
                                    for r in fails[:2]).replace("|", "\\|")
    key = HEADLINE.get(case, "")
    head = next((r for r in crit if key and key in r["name"] and "error" not in r["name"]), None)
    return "PASS" + (f" ({rel(head)})" if head else "")


def table(out, cands, cases):
    lines = ["| case | " + " | ".join(f"{c}: {CANDIDATES[c][0]}" for c in cands) + " |",
             "|---|" + "---|" * len(cands)]
    for case in cases:
        lines.append(f"| {case} | " + " | ".join(cell(out, c, case) for c in cands) + " |")
    npass = [sum(cell(out, c, k).startswith("PASS") for k in cases) for c in cands]
    nrun = [sum(cell(out, c, k) != "not run" for k in cases) for c in cands]
    lines.append("| **passing / run** | " + " | ".join(f"{n} / {r}" for n, r in zip(npass, nrun)) + " |")
    return "\n".join(lines)


def moments():
    """E107: M_xx of a cubic lattice stretched s : 1 along x (and M_yy of the Noh lattice, 4 : 1
    compressed), for the kernels and h_factors of the candidates."""
    import numpy as np
    W = {"wendland_c2": lambda q: np.where(q < 2, -105 / (16 * np.pi) * q * (1 - q / 2) ** 3, 0.0),
         "cubic_spline": lambda q: np.where(q < 1, -3 * q + 2.25 * q * q,
                                            np.where(q < 2, -0.75 * (2 - q) ** 2, 0.0)) / np.pi}
    n = np.arange(-12, 13)
    ijk = np.array(np.meshgrid(n, n, n, indexing="ij")).reshape(3, -1).T
    ijk = ijk[np.any(ijk != 0, axis=1)]
    for kern, dw in W.items():
        for eta in (1.0, 1.2, 1.35, 1.5):
            out = []
            for sp in ((2.35, 1, 1), (1, 1, 1), (0.25, 1, 1)):
                r = ijk * np.array(sp)
                d = np.linalg.norm(r, axis=1)
                V = np.prod(sp)
                h = eta * V ** (1 / 3)
                w = V * d * (-dw(d / h) / h ** 4)
                out.append((np.sum(w * (r[:, 0] / d) ** 2), np.sum(w * (r[:, 1] / d) ** 2)))
            print(f"{kern:13s} h_factor {eta:4.2f}: stretched 2.35:1 M_xx {out[0][0]:.3f}, M_yy {out[0][1]:.3f}; "
                  f"cubic M_xx {out[1][0]:.3f}; Noh 4:1 compressed M_xx {out[2][0]:.3f}, M_yy {out[2][1]:.3f}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--csph", default=os.path.join(ROOT, "build", "csph"))
    ap.add_argument("--out", required=True)
    ap.add_argument("--candidates", default=",".join(CANDIDATES))
    ap.add_argument("--cases", default=",".join(CASES))
    ap.add_argument("--table", action="store_true", help="print the table of what is there; run nothing")
    ap.add_argument("--moments", action="store_true", help="print the E107 lattice moments; run nothing")
    a = ap.parse_args()
    if a.moments:
        return moments()
    cands, cases = a.candidates.split(","), a.cases.split(",")
    if not a.table:
        for cand in cands:
            for case in cases:
                run_cell(os.path.abspath(a.csph), os.path.abspath(a.out), cand, case)
    print(table(os.path.abspath(a.out), cands, cases))


if __name__ == "__main__":
    sys.exit(main())
