#!/usr/bin/python3
"""A Fig.-3-like figure (shell paper, Fig. 3): interface (VISAR) velocity histories of plate-impact
runs with different B4C strength sets, plus the measures reported in docs/verification.md.

    /usr/bin/python3 tools/fig3.py RUN_B RUN_C [-o fig3.png] [--labels "Table I(b)" "Table I(c)"]

Each RUN is a csph run directory of a decks/plate_impact_b4c_*.toml deck: probes.csv with the
interface probe "visar" (mean u_x of the first LiF layer at the B4C/LiF interface) and the tracer
"b4c_mid" (mid-target B4C particle: velocity, pressure, deviatoric stress, damage). Prints JSON
with, per run, the precursor speed (arrival at b4c_mid and at the interface, 10 % of the precursor
level), the peak interface velocity, the longitudinal stress sigma_x = p - S_xx at the mid tracer
(largest intact value, value at failure onset, precursor plateau), the optional tracer "b4c_rear"
in the last B4C layers, and, for the pair, max and rms |du| / peak u.
"""
import argparse
import csv
import json
import os
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_probes(run):
    with open(os.path.join(run, "probes.csv")) as f:
        r = csv.reader(f)
        head = next(r)
        rows = np.array([[float(v) for v in row] for row in r])
    return {h: rows[:, k] for k, h in enumerate(head)}


def arrival(t, u, level):
    """First time u reaches level (linear interpolation); nan if never."""
    k = np.nonzero(u >= level)[0]
    if len(k) == 0:
        return float("nan")
    k = k[0]
    if k == 0:
        return float(t[0])
    return float(t[k - 1] + (level - u[k - 1]) * (t[k] - t[k - 1]) / (u[k] - u[k - 1]))


def measures(run, x_mid, x_int, u_pre):
    p = read_probes(run)
    t = p["time_us"]
    u_int = p["visar_velocity_x"]
    u_mid = p["b4c_mid_velocity_x"]
    m = {"run": run}
    m["peak_interface_velocity"] = float(u_int.max())
    m["t_peak"] = float(t[np.argmax(u_int)])
    t_mid = arrival(t, u_mid, 0.1 * u_pre)
    t_int = arrival(t, u_int, 0.1 * u_pre)
    m["precursor_arrival_mid"] = t_mid
    m["precursor_arrival_interface"] = t_int
    m["precursor_speed"] = (x_int - x_mid) / (t_int - t_mid)
    # Main-wave arrival at the interface (half the peak) and the precursor level ahead of it
    # (median over the middle of the interval between the two arrivals).
    t50 = arrival(t, u_int, 0.5 * m["peak_interface_velocity"])
    m["main_wave_arrival_interface"] = t50
    w = (t > t_int + 0.3 * (t50 - t_int)) & (t < t50 - 0.2 * (t50 - t_int))
    m["precursor_interface_velocity"] = float(np.median(u_int[w])) if w.any() else float("nan")
    if "b4c_pre_pressure" in p:
        # Tracer b4c_pre (0.5 mm before the interface): the precursor that arrives there, median
        # sigma_x over the last 40 % of the interval from its arrival (10 %) to the return of the
        # wave reflected at the interface (as long again as the way there: 2 t_int - t_pre), i.e.
        # after its front has passed and before the reflection.
        sp = p["b4c_pre_pressure"] - p["b4c_pre_deviatoric_stress_xx"]
        t10p = arrival(t, p["b4c_pre_velocity_x"], 0.1 * u_pre)
        t_back = 2.0 * t_int - t10p
        wp = (t > t10p + 0.6 * (t_back - t10p)) & (t < t_back)
        m["precursor_sigma_x_pre"] = float(np.median(sp[wp])) if wp.any() else float("nan")
        m["peak_sigma_x_pre"] = float(sp[t < t_back].max())
    if "b4c_rear_pressure" in p:
        # Last B4C layers (tracer b4c_rear) at the same times: the state behind the wave reflected
        # at the interface, i.e. the B4C side of the interface (its sigma_x is the LiF stress).
        sr = p["b4c_rear_pressure"] - p["b4c_rear_deviatoric_stress_xx"]
        m["sigma_x_rear_during_precursor"] = float(np.median(sr[w])) if w.any() else float("nan")
        m["peak_sigma_x_rear_precursor"] = float(sr[t < t_int + 0.5 * (t50 - t_int)].max())
    if "b4c_mid_damage" in p:
        sx = p["b4c_mid_pressure"] - p["b4c_mid_deviatoric_stress_xx"]
        k = np.nonzero(p["b4c_mid_damage"] > 0)[0]
        # The run's HEL: the largest sigma_x the intact (D = 0) mid tracer carries (the elastic
        # precursor's amplitude), and sigma_x when it starts to fail.
        m["hel_sigma_x"] = float(sx[: k[0]].max()) if len(k) else float("nan")
        m["sigma_x_failure_onset"] = float(sx[k[0]]) if len(k) else float("nan")
        m["t_failure_mid"] = float(t[k[0]]) if len(k) else float("nan")
        # The precursor plateau at the mid tracer: median sigma_x over the middle of the interval
        # between the precursor (10 %) and the main wave (half peak u) at the tracer, the same
        # window rule as the interface level above.
        t10m = arrival(t, u_mid, 0.1 * u_pre)
        t50m = arrival(t, u_mid, 0.5 * u_mid.max())
        wm = (t > t10m + 0.3 * (t50m - t10m)) & (t < t50m - 0.2 * (t50m - t10m))
        m["precursor_sigma_x_mid"] = float(np.median(sx[wm])) if wm.any() else float("nan")
        m["peak_sigma_x_mid"] = float(sx.max())
        m["final_damage_mid"] = float(p["b4c_mid_damage"][-1])
    m["final_interface_velocity"] = float(u_int[-1])
    return m, t, u_int


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("-o", "--out", default="fig3.png")
    ap.add_argument("--labels", nargs="*")
    ap.add_argument("--x-mid", type=float, default=2.0, help="mm, mid tracer position")
    ap.add_argument("--x-int", type=float, default=4.0, help="mm, B4C/LiF interface")
    ap.add_argument("--u-pre", type=float, default=0.4,
                    help="km/s, rough precursor level for the 10 %% arrival threshold")
    a = ap.parse_args(argv)
    labels = a.labels or [os.path.basename(os.path.normpath(r)) for r in a.runs]
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(13, 4.8), layout="constrained")
    out = {"runs": []}
    hist = []
    for run, lab in zip(a.runs, labels):
        m, t, u = measures(run, a.x_mid, a.x_int, a.u_pre)
        m["label"] = lab
        out["runs"].append(m)
        hist.append((t, u))
        line, = ax.plot(t, u, lw=1.4, label=lab)
        p = read_probes(run)
        if "b4c_mid_damage" in p:
            sx = p["b4c_mid_pressure"] - p["b4c_mid_deviatoric_stress_xx"]
            ax2.plot(p["time_us"], sx, lw=1.4, color=line.get_color(), label=f"{lab}: sigma_x")
            ax2.plot(p["time_us"], 10 * p["b4c_mid_damage"], lw=1.0, ls="--", color=line.get_color(),
                     label=f"{lab}: 10 x damage")
    if len(hist) >= 2:
        (t0, u0), (t1, u1) = hist[0], hist[1]
        tt = np.linspace(max(t0[0], t1[0]), min(t0[-1], t1[-1]), 2000)
        du = np.abs(np.interp(tt, t0, u0) - np.interp(tt, t1, u1))
        peak = max(u0.max(), u1.max())
        out["max_abs_du"] = float(du.max())
        out["max_abs_du_over_peak"] = float(du.max() / peak)
        out["t_max_abs_du"] = float(tt[np.argmax(du)])
        out["rms_du_over_peak"] = float(np.sqrt(np.mean(du ** 2)) / peak)
        ax.plot(tt, du, color="0.5", lw=0.8, ls=":", label="|difference|")
    ax.set_xlabel("t (µs)")
    ax.set_ylabel("B4C/LiF interface velocity (km/s)")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8.5)
    title = "Plate impact: Cu flyer 2 km/s → B4C 4 mm → LiF (cf. shell paper Fig. 3)"
    if "max_abs_du_over_peak" in out:
        title += f"\nmax |Δu| / peak u = {out['max_abs_du_over_peak']:.3f}"
    ax.set_title(title, fontsize=10)
    ax2.set_xlabel("t (µs)")
    ax2.set_ylabel("mid-target B4C tracer: sigma_x = p - S_xx (GPa); 10 x damage")
    ax2.set_title("x = 2 mm: elastic precursor, then failure (damage -> 1) with the main wave",
                  fontsize=10)
    ax2.grid(alpha=0.3)
    ax2.legend(loc="center right", fontsize=8.5)
    fig.savefig(a.out, dpi=130)
    out["figure"] = a.out
    json.dump(out, sys.stdout, indent=1)
    print()
    return out


if __name__ == "__main__":
    main()
