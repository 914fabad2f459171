#!/usr/bin/python3
"""Pressure and x-velocity profiles along x of a planar-impact run, with the impedance match.

Reads every DIR/snapshots/snap_*.h5 of a run directory (design.md section 6), bins the particles
along x (bins of one initial lattice spacing, since a planar run moves in layers) and draws, for
each snapshot time, the binned mean pressure and x-velocity. The impedance-match solution of the
two Mie-Grueneisen linear Us-up Hugoniots is drawn as dashed lines: flyer f at v0 on target t
at rest, the interface velocity u solves

    rho_f (c_f + s_f w) w = rho_t (c_t + s_t u) u,   w = v0 - u,

P = rho_t (c_t + s_t u) u, the shocks run at Us_t = c_t + s_t u (into the target) and
Us_f = c_f + s_f w (into the flyer, relative to it). The dashed profile is the two-shock state; it
does not model the release from the flyer's free back surface (reached at t = L_f / Us_f).

The two materials, their Hugoniot parameters (rho0, c0, s from the resolved deck stored in every
snapshot) and v0 are read from the run itself: the flyer is the body that moves at t = 0.

Prints u, P, the shock speeds and, per snapshot, the simulated plateau (mean over the bins well
inside the shocked target) against the match. Writes DIR/figures/profiles.png.

Usage: /usr/bin/python3 tools/plot_profiles.py RUN_DIR [-o OUTPUT.png]
Needs Debian's python3-numpy, python3-h5py and python3-matplotlib (run with /usr/bin/python3).
"""
import argparse
import pathlib
import sys
import tomllib

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_snapshot(path):
    with h5py.File(path, "r") as f:
        p = f["particles"]
        snap = {
            "time": float(f.attrs["time"]),
            "x": p["position"][:, 0],
            "vx": p["velocity"][:, 0],
            "p": p["pressure"][:],
            "mat": p["material"][:],
            "mass": p["mass"][:],
            "rho": p["density"][:],
        }
        names = [n.decode() if isinstance(n, bytes) else str(n) for n in f["materials/names"][:]]
        deck = f.attrs["deck"]
        deck = deck.decode() if isinstance(deck, bytes) else str(deck)
    return snap, names, deck


def impedance_match(f, t, v0):
    """Interface velocity u (km/s) and pressure P (GPa) of flyer f at v0 on target t at rest."""
    def g(u):  # flyer pressure minus target pressure; decreasing in u
        w = v0 - u
        return f["rho0"] * (f["c0"] + f["s"] * w) * w - t["rho0"] * (t["c0"] + t["s"] * u) * u

    lo, hi = 0.0, v0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if g(mid) > 0 else (lo, mid)
    u = 0.5 * (lo + hi)
    return u, t["rho0"] * (t["c0"] + t["s"] * u) * u


def binned(x, q, lo, width):
    k = np.floor((x - lo) / width).astype(np.int64)
    n = int(k.max()) + 1
    cnt = np.bincount(k, minlength=n)
    sx = np.bincount(k, weights=x, minlength=n)
    sq = np.bincount(k, weights=q, minlength=n)
    ok = cnt > 0
    return sx[ok] / cnt[ok], sq[ok] / cnt[ok]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_dir", type=pathlib.Path)
    ap.add_argument("-o", "--output", type=pathlib.Path, help="default: RUN_DIR/figures/profiles.png")
    args = ap.parse_args()

    files = sorted((args.run_dir / "snapshots").glob("snap_*.h5"))
    if not files:
        sys.exit(f"plot_profiles: no snapshots in {args.run_dir / 'snapshots'}")
    snaps, names, deck_text = [], None, None
    for path in files:
        s, names, deck_text = read_snapshot(path)
        snaps.append(s)
    snaps.sort(key=lambda s: s["time"])
    s0 = snaps[0]
    deck = tomllib.loads(deck_text)
    mats = np.unique(s0["mat"])
    if len(mats) != 2:
        sys.exit(f"plot_profiles: expected a flyer and a target (2 materials), found {len(mats)}")

    # Flyer: the material moving fastest at t = 0 (relative to the other). Hugoniots from the deck.
    mean_v = {m: float(s0["vx"][s0["mat"] == m].mean()) for m in mats}
    mf, mt = sorted(mats, key=lambda m: -abs(mean_v[m]))
    hug = {}
    for m in (mf, mt):
        md = deck["materials"][names[m]]
        if md.get("eos") != "mie_gruneisen":
            sys.exit(f"plot_profiles: material '{names[m]}' is not Mie-Grueneisen")
        hug[m] = {"rho0": md["rho0"], "c0": md["c0"], "s": md["s"]}
    v_rel = mean_v[mf] - mean_v[mt]
    sign = 1.0 if v_rel > 0 else -1.0
    v0 = abs(v_rel)
    u, P = impedance_match(hug[mf], hug[mt], v0)
    us_t = hug[mt]["c0"] + hug[mt]["s"] * u
    us_f = hug[mf]["c0"] + hug[mf]["s"] * (v0 - u)

    # Geometry at t = 0: spacing (m = rho dx^3), interface, flyer thickness.
    dx = float(np.min(np.cbrt(s0["mass"] / s0["rho"])))
    xf, xt = s0["x"][s0["mat"] == mf], s0["x"][s0["mat"] == mt]
    if sign > 0:
        x0, lf = 0.5 * (xf.max() + xt.min()), xf.max() - xf.min() + dx
    else:
        x0, lf = 0.5 * (xf.min() + xt.max()), xf.max() - xf.min() + dx
    t_back = lf / us_f  # flyer shock reaches the flyer's free back surface
    vt0, vf0 = mean_v[mt], mean_v[mf]

    print(f"flyer  {names[mf]}: rho0 {hug[mf]['rho0']} g/cm^3, c0 {hug[mf]['c0']} km/s, "
          f"s {hug[mf]['s']}, v0 = {v0:.4g} km/s, thickness {lf:.4g} mm")
    print(f"target {names[mt]}: rho0 {hug[mt]['rho0']} g/cm^3, c0 {hug[mt]['c0']} km/s, s {hug[mt]['s']}")
    print(f"impedance match: u = {u:.4f} km/s (particle velocity in the target), P = {P:.3f} GPa")
    print(f"  shock speeds: {us_t:.4f} km/s into the target, {us_f:.4f} km/s into the flyer "
          f"(relative to it); flyer shock reaches the back surface at t = {t_back:.3f} us")

    # Plot.
    fig, (axp, axv) = plt.subplots(2, 1, figsize=(10, 7.5), sharex=True, constrained_layout=True)
    cmap = plt.get_cmap("viridis")
    times = [s["time"] for s in snaps]
    tmax = max(times) if max(times) > 0 else 1.0
    print(f"{'t (us)':>7} {'P sim (GPa)':>12} {'P match':>8} {'dP':>7} {'u sim (km/s)':>13} {'u match':>8} {'du':>7}")
    xlo = min(float(s["x"].min()) for s in snaps)
    xhi = max(float(s["x"].max()) for s in snaps)
    for s in snaps:
        t = s["time"]
        col = cmap(0.9 * t / tmax)
        xb, pb = binned(s["x"], s["p"], xlo - dx, dx)
        _, vb = binned(s["x"], s["vx"], xlo - dx, dx)
        axp.plot(xb, pb, "-", color=col, lw=1.6, label=f"t = {t:.2g} µs")
        axv.plot(xb, vb, "-", color=col, lw=1.6)
        if t <= 0:
            continue
        # Two-shock state: flyer | shocked flyer | shocked target | target (lab frame, Eulerian).
        xi = x0 + sign * (vt0 * sign + u) * t  # interface
        xs_t = x0 + sign * (vt0 * sign + us_t) * t
        xs_f = x0 + sign * (vt0 * sign + v0 - us_f) * t
        back0 = x0 - sign * lf
        if t <= t_back:
            xback = back0 + vf0 * t
            xs = [xback, xs_f, xs_f, xs_t, xs_t, xlo if sign < 0 else xhi]
            ps = [0.0, 0.0, P, P, 0.0, 0.0]
            vs = [vf0, vf0, vt0 + sign * u, vt0 + sign * u, vt0, vt0]
        else:  # plateau only: the release from the back surface is not modelled
            xback = back0 + vf0 * t_back + (vt0 + sign * u) * (t - t_back)
            xs = [xback, xs_t, xs_t, xlo if sign < 0 else xhi]
            ps = [P, P, 0.0, 0.0]
            vs = [vt0 + sign * u] * 2 + [vt0] * 2
        axp.plot(xs, ps, "--", color=col, lw=1.0, alpha=0.9)
        axv.plot(xs, vs, "--", color=col, lw=1.0, alpha=0.9)
        # Simulated plateau: bins in the shocked target, 3 spacings from the interface and front.
        a, b = sorted((xi + sign * 3 * dx, xs_t - sign * 3 * dx))
        sel = (xb > a) & (xb < b)
        if sel.sum() >= 2:
            pm, um = float(pb[sel].mean()), float(abs(vb[sel] - vt0).mean())
            print(f"{t:7.3f} {pm:12.3f} {P:8.3f} {100 * (pm / P - 1):+6.1f}% {um:13.4f} {u:8.4f} "
                  f"{100 * (um / u - 1):+6.1f}%")
        else:
            print(f"{t:7.3f} {'(shocked target still too thin)':>40}")

    axp.plot([], [], "k--", lw=1.0, label=f"impedance match\nP = {P:.2f} GPa, u = {u:.3f} km/s")
    axp.set_ylabel("pressure P (GPa)")
    axv.set_ylabel("x-velocity $v_x$ (km/s)")
    axv.set_xlabel("x (mm)")
    for ax in (axp, axv):
        ax.grid(alpha=0.3)
        ax.axvline(x0, color="0.6", lw=0.8, ls=":")
    left, right = (names[mf], names[mt]) if sign > 0 else (names[mt], names[mf])
    axp.text(x0, 1.01, f"{left} \u2190  initial interface  \u2192 {right}",
             transform=axp.get_xaxis_transform(), fontsize=8, color="0.35", ha="center", va="bottom")
    # The velocity panel has room in its upper corner away from the flyer (the flyer side holds v0).
    axv.legend(*axp.get_legend_handles_labels(), loc="upper right" if sign > 0 else "upper left",
               fontsize=8, ncol=2, framealpha=0.9)
    title = deck.get("meta", {}).get("title", "") or args.run_dir.name
    fig.suptitle(f"{title}\n{names[mf]} flyer at {v0:g} km/s on {names[mt]}: binned means "
                 f"(bin {dx:g} mm), dashed: two-shock impedance match (release not modelled)",
                 fontsize=10)
    out = args.output or (args.run_dir / "figures" / "profiles.png")
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=130)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
