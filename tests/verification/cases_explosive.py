"""Explosive (issue 4) verification cases: PBX-9404 two-phase JWL with ignition and growth.

    /usr/bin/python3 tests/verification/verify.py --csph build/csph --case he_planar --out build/verification/he_planar

he_planar           1-D planar detonation from a wall: front speed vs D_CJ, pressure behind the reaction
                    zone vs P_CJ, profile against the ZND spike and the Taylor wave.
he_spherical        diverging spherical detonation from a point detonator (octant): front radius vs t,
                    front speed vs the 1-D reference csph_det1d from the same lit sphere (E111).
he_shock_initiation copper flyers at several speeds into unreacted PBX-9404: run distance to detonation
                    falls as the input pressure rises; no detonation at the lowest pressure.
he_inert_shock      a bar of PBX-9404 with the reaction off onto a rigid wall at 0.5, 1, 2 km/s: the
                    shocked state against the unreacted solid's Hugoniot.
inert_shock_materials
                    the same wall at 1 km/s for copper, lead, plexiglass and boron carbide (strength
                    off) against the Hugoniots of their EOS.

The reference values (CJ state, Taylor wave, unreacted Hugoniot) are computed here from shell-paper
Table II, independently of the C++ code. docs/verification.md, section "Explosive (issue 4)", has the
results.
"""
import math
import os

import numpy as np

from verify import DECKS, crossing, layer_means, plt, read_deck, run_csph, save_fig
import snap
from det1d_ref import det1d

# ---------------------------------------------------------------------------------------------
# Table II (PBX-9404) and what follows from it

RHO0 = 1.842                     # g/cm^3
V0 = 1.0 / RHO0
Q = 5.39                         # MJ/kg
GAS = dict(A=852.4, B=18.02, R1=4.6, R2=1.3, w=0.38, cv=0.571e-3)
SOLID = dict(A=6969.0, B=-172.7, R1=7.8, R2=3.9, w=0.8578, cv=1.360e-3)
D_TABLE, P_TABLE = 8.78, 36.78   # Table II


def front_history(rdir, k):
    """The planar front of every snapshot after t = 0: times, the lambda = 0.5 crossing of the
    layer means (k particles per layer) and the profiles (t, x, p, lambda)."""
    ts, xf, prof = [], [], []
    for path in snap.snapshots(rdir):
        s = snap.load(path)
        if s["time"] <= 0:
            continue
        x = s["position"][:, 0]
        xc, lc = layer_means(x, s["reaction_progress"], k)
        _, pc = layer_means(x, s["pressure"], k)
        ts.append(s["time"])
        xf.append(crossing(xc, lc, 0.5))
        prof.append((s["time"], xc, pc, lc))
    return np.array(ts), np.array(xf), prof


def shell_means(s, width, r_max):
    """Means of lambda and p over spherical shells of the given width about the origin, out to
    r_max (whole shells only): centres, lambda, p (nan where a shell is empty)."""
    nb = int(r_max / width + 1e-9)
    r = np.linalg.norm(s["position"], axis=1)
    rc, lam = snap.binned(r, s["reaction_progress"], 0.0, nb * width, nb)
    _, pr = snap.binned(r, s["pressure"], 0.0, nb * width, nb)
    return rc, lam, pr


def pressure_behind(xc, pc, lc, lo, hi):
    """The Taylor-wave pressure behind the front: a line through the layer-mean p over
    [x_f - lo, x_f - hi], extrapolated to the front x_f (lambda = 0.5)."""
    x_front = crossing(xc, lc, 0.5)
    win = (xc > x_front - lo) & (xc < x_front - hi)
    a, b = np.polyfit(xc[win], pc[win], 1)
    return float(a * x_front + b)


def density_ratio(s, k, area, x_lo, x_hi):
    """Mean over the layers (k particles each) with centres in (x_lo, x_hi) of the continuity
    density over the layer density (layer mass over the layer's volume: the area times half the
    distance between the two neighbouring layers): 1 where the continuity equation keeps the
    particles' volumes equal to the space they fill."""
    x = s["position"][:, 0]
    xc, rho = layer_means(x, s["density"], k)
    _, m = layer_means(x, s["mass"], k)
    geo = k * m[1:-1] / (area * 0.5 * (xc[2:] - xc[:-2]))
    xm = xc[1:-1]
    sel = (xm > x_lo) & (xm < x_hi)
    return float(np.mean(rho[1:-1][sel] / geo[sel]))


def jwl_F(k, x):
    return (k["A"] * (x / k["w"] - 1 / k["R1"]) * np.exp(-k["R1"] * x)
            + k["B"] * (x / k["w"] - 1 / k["R2"]) * np.exp(-k["R2"] * x))


def hugoniot_p(k, e0, x):
    """Pressure on the Hugoniot from (x = 1, E = 0, P = 0): e = P (1 - x)/2 in Eq. 6/7."""
    return (jwl_F(k, x) - e0) / (x / k["w"] - 0.5 * (1 - x))


def cj_state():
    e0 = -RHO0 * Q
    x = np.linspace(0.5, 0.95, 400001)
    d2 = V0 * hugoniot_p(GAS, e0, x) / (1 - x)
    i = int(np.argmin(d2))
    xc = x[i]
    p = hugoniot_p(GAS, e0, xc)
    d = math.sqrt(d2[i])
    e = 0.5 * p * (1 - xc)
    C = RHO0 * GAS["cv"]
    G = GAS["A"] / GAS["R1"] * math.exp(-GAS["R1"] * xc) + GAS["B"] / GAS["R2"] * math.exp(-GAS["R2"] * xc)
    T = (e - G - e0) / C
    return dict(x=xc, p=p, d=d, u=d * (1 - xc), T=T)


def von_neumann(d):
    """Point of the unreacted Hugoniot with shock speed d."""
    e0 = float(jwl_F(SOLID, 1.0))
    x = np.linspace(0.5, 0.999999, 400001)
    p = hugoniot_p(SOLID, e0, x)
    us = np.sqrt(np.maximum(V0 * p / (1 - x), 0))
    ok = (p > 0) & (x > SOLID["w"] / (2 + SOLID["w"]))
    i = int(np.argmin(np.abs(np.where(ok, us, 1e9) - d)))
    return dict(p=p[i], x=x[i], u=us[i] * (1 - x[i]))


def unreacted_hugoniot():
    """(u_p, P, x = rho0/rho) on the unreacted solid's Hugoniot (corrected Eq. 16)."""
    e0 = float(jwl_F(SOLID, 1.0))
    x = np.linspace(0.55, 0.9999, 20000)
    p = hugoniot_p(SOLID, e0, x)
    us = np.sqrt(np.maximum(V0 * p / (1 - x), 0))
    return us * (1 - x), p, x


def taylor_wave(cj):
    """Self-similar Taylor wave behind a planar CJ detonation from a rigid wall.

    Along the CJ isentrope of the products (T x^w = const) the C- invariant u - int c dx/x is constant
    (u = u_CJ - int_{x_CJ}^{x} c dx'/x'); the C+ characteristics are the rays xi = x/t = u + c. The wave
    ends where u = 0; behind it the products are at rest. Returns xi (decreasing from D), p, u."""
    k = GAS
    C = RHO0 * k["cv"]
    x = np.linspace(cj["x"], 2.5, 40001)
    T = cj["T"] * (cj["x"] / x) ** k["w"]
    c2 = V0 * (k["w"] * (1 + k["w"]) * C * T + x * x * (k["R1"] * k["A"] * np.exp(-k["R1"] * x)
                                                       + k["R2"] * k["B"] * np.exp(-k["R2"] * x)))
    c = np.sqrt(c2)
    p = k["w"] * C * T / x + k["A"] * np.exp(-k["R1"] * x) + k["B"] * np.exp(-k["R2"] * x)
    f = c / x
    u = cj["u"] - np.concatenate([[0.0], np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(x))])
    j = int(np.argmax(u <= 0))
    xi = u[:j + 1] + c[:j + 1]
    return xi, p[:j + 1], np.maximum(u[:j + 1], 0)


def he_share(summary):
    ph = summary["phase_seconds"]
    step = sum(v for k, v in ph.items() if k != "output")
    return (ph.get("materials", 0) + ph.get("reaction", 0)) / step, ph.get("reaction", 0) / step


def energy_check(rep, name, summary, mass):
    """The explosive starts at rest with e = 0 (total energy 0): the scale is the heat of reaction."""
    c = summary["conservation"]
    qm = Q * mass
    err = abs(c["energy_final"] + c["energy_removed"] - c["energy_initial"]) / qm
    rep.check(f"{name}: |energy change| / (Q m_HE)", err, 0.0, "<= 5e-3", err <= 5e-3)
    m = c["mass_relative_error"]
    rep.check(f"{name}: mass relative error (removed mass booked)", m, 0.0, "<= 1e-14", m <= 1e-14)


# ---------------------------------------------------------------------------------------------
# Planar detonation


def case_he_planar(rep, csph, out, threads):
    return planar(rep, csph, out, threads, "he_planar", ())


def case_he_planar_mean(rep, csph, out, threads):
    """he_planar with the pair-mean continuity (E47) and h_factor 1.0: the case with the run defaults
    is a known failure (docs/verification.md, "One default scheme"); this keeps the option verified."""
    return planar(rep, csph, out, threads, "he_planar_mean", ("run.continuity=mean", "run.h_factor=1.0"))


def case_he_planar_programmed(rep, csph, out, threads):
    """The he_planar deck with burn = "programmed" at spacing 0.5 mm (one particle per layer)."""
    return planar(rep, csph, out, threads, "he_planar_programmed",
                  ('materials.he.burn="programmed"', "bodies.0.spacing=0.5"), dx=0.5)


def planar(rep, csph, out, threads, name, sets, dx=None):
    deck = os.path.join(DECKS, "he_planar.toml")
    d = read_deck("he_planar.toml")
    cj = cj_state()
    vn = von_neumann(cj["d"])
    rep.info("CJ from Table II JWL: D (Table II 8.78)", cj["d"], D_TABLE, "computed here")
    rep.info("CJ from Table II JWL: P (Table II 36.78)", cj["p"], P_TABLE, "computed here")
    rep.info("von Neumann spike P (unreacted Hugoniot at U_s = D_CJ)", vn["p"], "", "computed here")
    rdir, summ = run_csph(rep, csph, deck, out, name, sets, threads)
    dx = dx or d["bodies"][0]["spacing"]
    w = d["bodies"][0]["shape"]["box"]["hi"][1]
    k = int(round((w / dx) ** 2))
    t_end = d["run"]["t_end"]
    ts, xf, prof = front_history(rdir, k)
    late = ts >= 0.4 * t_end
    D = np.polyfit(ts[late], xf[late], 1)[0]
    rep.rel(f"{name}: steady front speed (lambda = 0.5, t >= 0.4 t_end)", D, cj["d"], 0.01)
    # Pressure behind the reaction zone. The zone (about 0.25 mm at P_CJ) spans 1-2 particles, so the
    # layer-mean peak mixes the spike and the CJ point. The CJ pressure is taken as the Taylor-wave
    # profile behind the front, fitted by a line over [x_f - 1.5, x_f - 0.4] mm and extrapolated to
    # the front x_f (lambda = 0.5).
    t, xc, pc, lc = prof[-1]
    p_behind = pressure_behind(xc, pc, lc, 1.5, 0.4)
    rep.rel(f"{name} t = {t:g}: p behind the reaction zone (Taylor wave extrapolated to the front)",
            p_behind, cj["p"], 0.05)
    rep.info(f"{name} t = {t:g}: peak layer-mean p (spike, unresolved)", pc.max(), vn["p"], "von Neumann")
    xi, pt, ut = taylor_wave(cj)
    rep.info("Taylor wave: plateau p at the wall (u = 0)", pt[-1], "", "computed here")
    sel = (xc > 0.3 * xi[-1] * t) & (xc < 0.6 * xi[-1] * t)  # well inside the plateau
    rep.rel(f"{name} t = {t:g}: plateau p at the wall side", pc[sel].mean(), pt[-1], 0.05)
    rho = snap.at_time(rdir, t)
    energy_check(rep, name, summ, float(rho["mass"].sum()))
    share, share_r = he_share(summ)
    rep.info(f"{name}: HE share of step time (materials + reaction)", share, "<= 0.30", "target, not asserted")
    rep.info(f"{name}: reaction phase share of step time", share_r, "", "")

    fig, axs = plt.subplots(1, 2, figsize=(14, 4.8), layout="constrained")
    for (tt, xc_, pc_, lc_) in prof:
        axs[0].plot(xc_, pc_, "-", lw=0.9, label=f"t = {tt:.2g} µs" if tt in (prof[0][0], prof[-1][0]) else None)
        axs[1].plot(xc_ / tt, pc_, "-", lw=0.8, color=plt.cm.viridis(tt / t_end))
    axs[1].plot(xi, pt, "k--", lw=1.5, label="Taylor wave behind CJ (Table II JWL)")
    axs[1].plot([cj["d"], cj["d"]], [cj["p"], vn["p"]], "r:", lw=1.5, label=f"ZND spike {vn['p']:.1f} GPa at D_CJ")
    axs[1].axhline(cj["p"], color="0.5", ls=":", lw=1, label=f"P_CJ = {cj['p']:.2f} GPa")
    axs[1].set_xlim(0, 1.15 * cj["d"])
    axs[0].set_xlabel("x (mm)")
    axs[1].set_xlabel("x / t (km/s)")
    for ax in axs:
        ax.set_ylabel("pressure (GPa), layer means")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper left")
    fig.suptitle(f"PBX-9404 planar detonation from a wall: front speed {D:.3f} km/s (D_CJ {cj['d']:.3f}), "
                 f"spacing {dx:g} mm")
    return save_fig(fig, out, name)


# ---------------------------------------------------------------------------------------------
# Spherical detonation


def case_he_spherical(rep, csph, out, threads):
    deck = os.path.join(DECKS, "he_spherical.toml")
    d = read_deck("he_spherical.toml")
    cj = cj_state()
    rdir, summ = run_csph(rep, csph, deck, out, "he_spherical", (), threads)
    L = d["bodies"][0]["shape"]["box"]["hi"][0]
    dx = d["bodies"][0]["spacing"]
    ts, rf, prof = [], [], []
    for path in snap.snapshots(rdir):
        s = snap.load(path)
        if s["time"] <= 0:
            continue
        rc, lam, pr = shell_means(s, dx, L)
        ok = np.isfinite(lam) & (rc < L - 2 * dx)
        ts.append(s["time"])
        rf.append(crossing(rc[ok], lam[ok], 0.5))
        prof.append((s["time"], rc, pr))
    ts, rf = np.array(ts), np.array(rf)
    good = np.isfinite(rf) & (rf < L - 3 * dx)
    late = good & (ts >= ts[good].max() - 0.1 - 1e-9)
    D = np.polyfit(ts[late], rf[late], 1)[0]
    # The oracle is the model's own diverging wave from the same lit sphere, not D_CJ: the 1-D
    # reference (E111, 0.01 mm cells) is 8 % below D_CJ over the same window (R of 4-5 mm).
    det = d["detonators"][0]
    t_end = d["run"]["t_end"]
    h1 = det1d(csph, rep, "det1d_reference", "--geometry", "spherical", "--dx", 0.01, "--length", 2 * L,
               "--t-end", t_end, "--lit", det["radius"], "--booster", max(det["radius"], 2.0),
               "--out-every", d["output"]["snapshot_every"])
    late1 = h1[:, 0] >= ts[late].min() - 1e-9
    D1 = float(np.polyfit(h1[late1, 0], h1[late1, 1], 1)[0])
    rep.rel("he_spherical: front speed dR/dt (last 0.1 us) vs the 1-D reference over the same times", D, D1, 0.05)
    rep.info("he_spherical: front speed dR/dt (last 0.1 us) vs D_CJ", D, cj["d"], "km/s")
    rep.info("he_spherical: front radius at the end vs the 1-D reference", float(rf[good][-1]),
             float(np.interp(ts[good][-1], h1[:, 0], h1[:, 1])), "mm")
    rep.check("he_spherical: front radius increases monotonically", float(np.min(np.diff(rf[good]))), 0.0,
              "> 0", bool(np.all(np.diff(rf[good]) > 0)))
    s0 = snap.at_time(rdir, 0.0)
    energy_check(rep, "he_spherical", summ, float(s0["mass"].sum()))
    fig, axs = plt.subplots(1, 2, figsize=(14, 4.8), layout="constrained")
    axs[0].plot(ts, rf, "o-", label="csph: radius where the shell-mean lambda = 0.5")
    tt = np.linspace(0, ts.max(), 10)
    axs[0].plot(tt, rf[late][0] + cj["d"] * (tt - ts[late][0]), "k--", label=f"slope D_CJ = {cj['d']:.3f} km/s")
    axs[0].plot(h1[:, 0], h1[:, 1], "-", color="C1", label="1-D reference, 0.01 mm cells (csph_det1d)")
    axs[0].set_xlabel("t (µs)")
    axs[0].set_ylabel("front radius (mm)")
    for (t, rc, pr) in prof:
        axs[1].plot(rc, pr, "-", lw=0.9, color=plt.cm.viridis(t / ts.max()))
    axs[1].axhline(cj["p"], color="0.5", ls=":", label="P_CJ")
    axs[1].set_xlabel("r (mm)")
    axs[1].set_ylabel("shell-mean pressure (GPa)")
    for ax in axs:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"PBX-9404 diverging detonation from a point (octant, spacing {dx:g} mm): dR/dt = {D:.3f} km/s")
    return save_fig(fig, out, "he_spherical")


# ---------------------------------------------------------------------------------------------
# Shock initiation by a flyer

FLYER_SPEEDS = (0.05, 0.1, 0.2, 0.35, 0.6, 1.0)   # km/s, copper
T_EARLY = 0.2  # us: the snapshot at which he_shock_initiation reports what carries the wave
CU = (8.93, 3.94, 1.489)                     # cu_ofhc library set: rho0, c0, s


def input_pressure(v):
    """Impedance match of the copper flyer (linear Us-up) with the unreacted PBX-9404 Hugoniot."""
    up, p, _ = unreacted_hugoniot()
    o = np.argsort(up)
    up, p = up[o], p[o]
    rho, c, s = CU
    w = v - up  # copper's particle-velocity jump
    pf = rho * (c + s * w) * w
    i = int(np.argmax(p - pf >= 0))
    a, b = i - 1, i
    fa, fb = p[a] - pf[a], p[b] - pf[b]
    t = -fa / (fb - fa)
    return p[a] + t * (p[b] - p[a]), up[a] + t * (up[b] - up[a])


def case_he_shock_initiation(rep, csph, out, threads):
    deck = os.path.join(DECKS, "he_shock_initiation.toml")
    d = read_deck("he_shock_initiation.toml")
    cj = cj_state()
    dx = d["bodies"][1]["spacing"]
    w = d["bodies"][1]["shape"]["box"]["hi"][1]
    L = d["bodies"][1]["shape"]["box"]["hi"][0]
    k = int(round((w / dx) ** 2))
    p_det = 0.8 * cj["p"]
    results, tracks = [], []
    for v in FLYER_SPEEDS:
        name = f"he_si_v{v:g}"
        rdir, summ = run_csph(rep, csph, deck, out, name, (f"bodies.0.velocity=[{v},0,0]",), threads)
        hid = snap.material_id(rdir, d["bodies"][1]["material"])
        p_in, u_in = input_pressure(v)
        ts, xs, pm = [], [], []
        run = float("nan")
        t_run = float("nan")
        early = None  # (t, peak layer-mean p, lambda of the first layer) at the snapshot nearest 0.2 us
        for path in snap.snapshots(rdir):
            s = snap.load(path)
            m = s["material"] == hid
            if s["time"] <= 0 or not np.any(m):
                continue
            xc, pc = layer_means(s["position"][m, 0], s["pressure"][m], k)
            if early is None or abs(s["time"] - T_EARLY) < abs(early[0] - T_EARLY):
                _, lc = layer_means(s["position"][m, 0], s["reaction_progress"][m], k)
                early = (s["time"], pc.max(), lc[0])
            if pc.max() <= 0.5 * p_in:
                continue
            # Leading shock: rightmost crossing of half the input pressure (the explosive ahead is at 0).
            xs_ = crossing(xc, pc, 0.5 * p_in)
            ts.append(s["time"])
            xs.append(xs_)
            pm.append(pc.max())
            if math.isnan(run) and pc.max() >= p_det and xs_ < L - 3 * dx:
                run, t_run = xs_, s["time"]
        results.append((v, p_in, run, t_run))
        tracks.append((v, p_in, np.array(ts), np.array(xs), np.array(pm)))
        rep.info(f"he_si v = {v:g} km/s: input pressure (impedance match, unreacted Hugoniot)", p_in, "", "GPa")
        rep.info(f"he_si v = {v:g} km/s: run distance to detonation (p >= 0.8 P_CJ)", run, "",
                 "mm (nan: none in the sample)")
        if early is not None:
            # What carries the wave early on: the input shock (ratio near 1) or the reaction (above 1).
            rep.info(f"he_si v = {v:g} km/s: peak layer-mean p over the input at t = {early[0]:g} us",
                     early[1] / p_in, "", f"(lambda of the impact-face layer {early[2]:.3g})")
    det = [(p, r) for (_, p, r, _) in results if not math.isnan(r)]
    none = [p for (_, p, r, _) in results if math.isnan(r)]
    mono = len(det) >= 3 and all(det[i + 1][1] < det[i][1] for i in range(len(det) - 1))
    rep.check("he_si: run distance falls as the input pressure rises (detonating runs)",
              len(det), ">= 3 runs", "strictly decreasing", mono)
    thr_ok = len(none) >= 1 and max(none) < min(p for p, _ in det) if det else False
    rep.check("he_si: no detonation below a threshold pressure (lowest speeds)",
              max(none) if none else float("nan"), "below every detonating input", "", bool(thr_ok))

    fig, axs = plt.subplots(1, 2, figsize=(14, 4.8), layout="constrained")
    for (v, p_in, ts, xs, pm) in tracks:
        axs[0].plot(ts, xs, ".-", ms=3, lw=0.8, label=f"v = {v:g} km/s, P_in = {p_in:.1f} GPa")
    axs[0].plot([0, 1.2], [0, 1.2 * cj["d"]], "k:", lw=1, label="slope D_CJ")
    axs[0].set_xlabel("t (µs)")
    axs[0].set_ylabel("leading-shock position in the explosive (mm)")
    axs[0].set_ylim(0, L)
    pp = [p for p, _ in det]
    rr = [r for _, r in det]
    axs[1].loglog(pp, rr, "o-", label="csph: run distance to detonation")
    if none:
        axs[1].plot(none, [L] * len(none), "v", color="C3", label=f"no detonation within {L:g} mm")
    axs[1].set_xlabel("input pressure (GPa)")
    axs[1].set_ylabel("run distance (mm)")
    for ax in axs:
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    fig.suptitle(f"PBX-9404 shock initiation by copper flyers (spacing {dx:g} mm): Pop plot")
    return save_fig(fig, out, "he_shock_initiation")


# ---------------------------------------------------------------------------------------------
# Inert shock in the unreacted explosive

INERT_SPEEDS = (0.5, 1.0, 2.0)   # km/s, the bar onto the wall


def unreacted_state(up):
    """Rankine-Hugoniot state of the unreacted solid (Table II JWL at lambda = 0) with particle
    velocity jump up: (P, rho, Us), by interpolation on unreacted_hugoniot()."""
    u, p, x = unreacted_hugoniot()
    o = np.argsort(u)
    P = float(np.interp(up, u[o], p[o]))
    xs = float(np.interp(up, u[o], x[o]))
    return P, RHO0 / xs, up / (1.0 - xs)


# The same wall test for the other materials of the shell and copper: library set (rho0, c0, s) of
# the linear Us-up Mie-Grueneisen sets, or the B4C polynomial (rho0, K1, K2, K3); strength off.
INERT_OTHERS = {"cu_ofhc": ("mg", CU), "pb_shell_paper": ("mg", (11.35, 2.58, 1.26)),
                "pmma_shell_paper": ("mg", (1.19, 3.5, 1.15)),
                "b4c_adjusted": ("poly", (2.51, 233.0, -593.0, 2800.0))}
INERT_OTHER_SPEED = 1.0  # km/s
INERT_OTHER_T_END = 1.2  # us: the B4C shock (8.5 km/s from the wall) stays inside the 12 mm bar


def other_state(kind, q, up):
    """(P, rho, Us) at rest behind a shock of particle-velocity jump up: the linear Us-up Hugoniot,
    or for P(mu) = K1 mu + K2 mu^2 + K3 mu^3 the root of P(mu) = rho0 up^2 (1 + mu) / mu."""
    if kind == "mg":
        rho0, c0, s = q
        us = c0 + s * up
        return rho0 * us * up, rho0 * us / (us - up), us
    rho0, k1, k2, k3 = q
    mu = np.linspace(1e-4, 1.0, 200001)
    f = k1 * mu + k2 * mu ** 2 + k3 * mu ** 3 - rho0 * up ** 2 * (1 + mu) / mu
    i = int(np.argmax(f > 0))
    m = mu[i - 1] - f[i - 1] * (mu[i] - mu[i - 1]) / (f[i] - f[i - 1])
    return k1 * m + k2 * m ** 2 + k3 * m ** 3, rho0 * (1 + m), up * (1 + m) / m


def wall_shock(rdir, k, v):
    """The bar on the wall: the shock position (layer-mean u_x at -v/2) in every snapshot from
    0.4 us on, and the layer means x, p, rho of the last snapshot."""
    ts, xs = [], []
    for path in snap.snapshots(rdir):
        s = snap.load(path)
        if s["time"] < 0.4 - 1e-9:
            continue
        xc, u = layer_means(s["position"][:, 0], s["velocity"][:, 0], k)
        ts.append(s["time"])
        xs.append(crossing(xc, u, -0.5 * v))
    x = s["position"][:, 0]
    xc, pc = layer_means(x, s["pressure"], k)
    _, rc = layer_means(x, s["density"], k)
    return np.array(ts), np.array(xs), xc, pc, rc, s


def wall_criteria(rep, label, ts, xs, xc, pc, rc, dx, P, rho, us, v):
    """p 5 %, rho 1 % over [5 dx, x_s - 5 dx] and the shock speed 2 % against the Hugoniot."""
    win = (xc > 5 * dx) & (xc < xs[-1] - 5 * dx)
    rep.rel(f"{label}: p at rest behind the shock (GPa)", float(np.mean(pc[win])), P, 0.05)
    rep.rel(f"{label}: density at rest behind the shock", float(np.mean(rc[win])), rho, 0.01)
    rep.rel(f"{label}: shock speed from the wall, t >= 0.4 us (km/s)", float(np.polyfit(ts, xs, 1)[0]), us - v, 0.02)


def case_he_inert_shock(rep, csph, out, threads):
    """The bar of decks/he_inert_shock.toml onto the wall at INERT_SPEEDS: the state at rest behind
    the reflected shock against the unreacted Hugoniot (p 5 %, rho 1 %, shock speed 2 %)."""
    deck = os.path.join(DECKS, "he_inert_shock.toml")
    d = read_deck("he_inert_shock.toml")
    b = d["bodies"][0]
    dx = b["spacing"]
    area = b["shape"]["box"]["hi"][1] ** 2
    k = int(round(area / dx ** 2))
    fig, axs = plt.subplots(1, 2, figsize=(13, 4.6), layout="constrained")
    for n, v in enumerate(INERT_SPEEDS):
        name = f"he_inert_v{v:g}"
        rdir, summ = run_csph(rep, csph, deck, out, name, (f"bodies.0.velocity=[{-v},0,0]",), threads)
        ts, xs, xc, pc, rc, s = wall_shock(rdir, k, v)
        P, rho, us = unreacted_state(v)
        wall_criteria(rep, f"he_inert v = {v:g} km/s", ts, xs, xc, pc, rc, dx, P, rho, us, v)
        rep.info(f"he_inert v = {v:g} km/s: continuity density / layer density behind the shock",
                 density_ratio(s, k, area, 5 * dx, xs[-1] - 5 * dx), 1.0)
        rep.conservation(name, summ)
        x_ref = (us - v) * s["time"]       # from the wall at t = 0, in the wall's frame
        c = f"C{n}"
        axs[0].plot(xc, pc, ".-", ms=2.5, lw=0.8, color=c, label=f"csph, v = {v:g} km/s")
        axs[0].plot([0, x_ref, x_ref], [P, P, 0], "--", color=c, lw=1.0, label=f"Hugoniot, P = {P:.2f} GPa")
        axs[1].plot(xc, rc, ".-", ms=2.5, lw=0.8, color=c, label=f"csph, v = {v:g} km/s")
        axs[1].plot([0, x_ref, x_ref], [rho, rho, RHO0], "--", color=c, lw=1.0,
                    label=f"Hugoniot, ρ = {rho:.3f} g/cm³")
    for ax, lab in zip(axs, ("layer-mean pressure (GPa)", "layer-mean density (g/cm³)")):
        ax.set_xlabel("x (mm), the wall at 0")
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"Inert shock in unreacted PBX-9404 (reaction off), spacing {dx:g} mm, t = {s['time']:g} µs")
    return save_fig(fig, out, "he_inert_shock")


def case_inert_shock_materials(rep, csph, out, threads):
    """The wall test of he_inert_shock at 1 km/s for the shell's other materials and copper
    (INERT_OTHERS: the deck's material replaced by the library set, strength off), against the
    Hugoniot of each set's EOS: p 5 %, rho 1 %, shock speed 2 %."""
    deck = os.path.join(DECKS, "he_inert_shock.toml")
    b = read_deck("he_inert_shock.toml")["bodies"][0]
    dx = b["spacing"]
    k = int(round((b["shape"]["box"]["hi"][1] / dx) ** 2))
    text = open(deck).read()
    a, z = text.index("[materials.he]"), text.index("[[bodies]]")
    v = INERT_OTHER_SPEED
    fig, ax = plt.subplots(figsize=(7.5, 4.6), layout="constrained")
    for n, (lib, (kind, q)) in enumerate(INERT_OTHERS.items()):
        name = f"inert_{lib}"
        path = os.path.join(out, f"{name}.toml")
        with open(path, "w") as f:
            f.write(text[:a] + f'[materials.he]\nlibrary = "{lib}"\nstrength = "none"\n\n' + text[z:])
        rdir, summ = run_csph(rep, csph, path, out, name,
                              (f"bodies.0.velocity=[{-v},0,0]", f"run.t_end={INERT_OTHER_T_END}"), threads)
        ts, xs, xc, pc, rc, s = wall_shock(rdir, k, v)
        P, rho, us = other_state(kind, q, v)
        wall_criteria(rep, f"{lib} v = {v:g} km/s", ts, xs, xc, pc, rc, dx, P, rho, us, v)
        rep.conservation(name, summ)
        ax.plot(xc, pc / P, ".-", ms=2.5, lw=0.8, color=f"C{n}", label=f"{lib} (Hugoniot P = {P:.2f} GPa)")
        x_ref = (us - v) * s["time"]
        ax.plot([0, x_ref, x_ref], [1, 1, 0], "--", color=f"C{n}", lw=1.0)
    ax.set_xlabel("x (mm), the wall at 0")
    ax.set_ylabel("layer-mean p / Hugoniot P")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"Bar onto a rigid wall at {v:g} km/s, strength off, spacing {dx:g} mm, t = {INERT_OTHER_T_END:g} µs")
    return save_fig(fig, out, "inert_shock_materials")


CASES = {"he_planar": case_he_planar, "he_planar_mean": case_he_planar_mean,
         "he_planar_programmed": case_he_planar_programmed, "he_spherical": case_he_spherical,
         "he_shock_initiation": case_he_shock_initiation, "he_inert_shock": case_he_inert_shock,
         "inert_shock_materials": case_inert_shock_materials}
