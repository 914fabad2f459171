"""The 1-D detonation reference csph_det1d (tools/det1d.cpp, E111) for the verification cases and
tools/det_initiation.py: run it, read its front history, take local speeds."""
import os

import numpy as np

from timing import run_timed


def det1d(csph, rep, name, *args):
    """Run csph_det1d (built next to csph) with the given options; rows t, front, p_peak, energy
    error. The run's time goes into the report."""
    exe = os.path.join(os.path.dirname(os.path.abspath(csph)), "csph_det1d")
    cmd = [exe] + [str(a) for a in args]
    proc, wall, cpu = run_timed(cmd, merge_stderr=False)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} exited with status {proc.returncode}: {proc.stderr[-2000:]}")
    if rep is not None:
        rep.runs[name] = dict(command=" ".join([os.path.basename(exe)] + cmd[1:]),
                              wall_seconds=round(wall, 2), cpu_seconds=round(cpu, 2))
    rows = [ln for ln in proc.stdout.splitlines() if ln and ln[0].isdigit()]
    return np.array([[float(v) for v in ln.split(",")] for ln in rows])


def local_speed(h):
    """Front speed over two output intervals against the front radius (rows of det1d)."""
    t, r = h[:, 0], h[:, 1]
    return r[1:-1], (r[2:] - r[:-2]) / (t[2:] - t[:-2])


def window_speed(h, radius, half=0.4):
    """Front speed where the front passes `radius`: the slope of a line through the front over
    +-half us around that time (smooths the cell-by-cell steps of a coarse grid)."""
    t, r = h[:, 0], h[:, 1]
    sel = np.abs(t - t[np.argmin(np.abs(r - radius))]) <= half
    return float(np.polyfit(t[sel], r[sel], 1)[0])


def main():
    """One csph_det1d run, summarised (docs/verification.md, "Diverging detonation against the
    spacing"): the front speed over D_CJ at --radii (window_speed) for a spherical run, the slope
    of the front over t >= 0.4 t_end for a planar one, and the peak pressure at the end. Options
    after the known ones go to csph_det1d unchanged, e.g.

        tests/verification/det1d_ref.py --csph build/csph --radii 5,10,20 -- --geometry spherical \\
            --dx 0.5 --length 70 --t-end 7.5 --lit 1.5 --booster 2 --out-every 0.02 --q-quad 8
    """
    import argparse
    import sys
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import verify  # noqa: F401  (the case modules, for cj_state)
    from cases_explosive import cj_state
    ap = argparse.ArgumentParser(description=main.__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--csph", required=True)
    ap.add_argument("--radii", default="5,7,10,15,20,30,40,60")
    ap.add_argument("--window", type=float, default=0.4, help="half width of window_speed, us")
    ap.add_argument("args", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    args = [x for x in a.args if x != "--"]
    h = det1d(a.csph, None, "run", *args)
    d = cj_state()["d"]
    if "planar" in args:
        late = h[:, 0] >= 0.4 * h[-1, 0]
        print(f"planar D {np.polyfit(h[late, 0], h[late, 1], 1)[0] / d:.4f} D_CJ", end="")
    else:
        radii = [float(x) for x in a.radii.split(",")]
        print(" ".join(f"R {R:g}: {window_speed(h, R, a.window) / d:.3f}" if h[0, 1] < R < h[-1, 1] else f"R {R:g}: -"
                       for R in radii), end="")
    print(f"; peak pressure at the end {h[-1, 2]:.1f} GPa; energy {np.max(np.abs(h[:, 3])):.1e} of Q m")


if __name__ == "__main__":
    main()
