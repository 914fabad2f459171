#!/usr/bin/python3
"""Boron-carbide strength limits sigma_i(P) and sigma_f(P) for the three Table I sets, like
Fig. 2 of the reference paper (shell-paper Sec. III A, Eqs. 2-3), for 0 <= P <= 20 GPa.

The formulas are re-implemented here in Python (they mirror
src/csph/materials/strength/johnson_holmquist.hpp; see docs/strength.md):
  sigma(P) = s0 + (smax - s0) (1 - exp(-alpha (P - P0)))   for P > P0      (Eq. 2)
  sigma(P) = s0 (P + T) / (P0 + T), >= 0                    for P <= P0     (Eq. 2)
  alpha    = s0 / ((smax - s0) (P0 + T))                                    (Eq. 3)
with T_i = 0.26 GPa (JH-2 T), T_f = 0, and no rate effect (eps* = 1).
Also drawn: the elastic uniaxial-strain loading path of the code's hypoelastic model with the
JH-2 B4C EOS (sigma_eq = 2G ln(1 + mu), P = K1 mu + K2 mu^2 + K3 mu^3), its first crossing with
each intact curve (the model HEL), and the JH-2 point (P_HEL, sigma_HEL) = (8.71, 15.435) GPa.

Usage: /usr/bin/python3 tools/fig2.py OUTPUT.png
"""
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

T_I, T_F = 0.26, 0.0
G, K1, K2, K3 = 197.0, 233.0, -593.0, 2800.0
# Table I: (sigma_i0, sigma_imax, P_i0), (sigma_f0, sigma_fmax, P_f0), GPa.
SETS = {
    "(a) hard": ((6.7, 14.3, 2.3), (5.0, 8.5, 5.0), "tab:red"),
    "(b) soft": ((6.7, 14.3, 2.3), (1.0, 2.0, 2.0), "tab:blue"),
    "(c) adjusted": ((10.0, 14.3, 6.0), (1.0, 2.0, 6.0), "tab:green"),
}


def strength(curve, T, P):
    s0, smax, P0 = curve
    if P <= P0:
        return max(0.0, s0 * (P + T) / (P0 + T))
    if smax <= s0:
        return s0
    alpha = s0 / ((smax - s0) * (P0 + T))
    return s0 + (smax - s0) * (1.0 - math.exp(-alpha * (P - P0)))


def eos_p(mu):
    return mu * (K1 + mu * (K2 + mu * K3)) if mu > 0 else K1 * mu


def elastic_path(mu):
    return eos_p(mu), 2.0 * G * math.log1p(mu)


def model_hel(curve):
    """First mu where 2G ln(1+mu) >= sigma_i(P(mu)) (scan in steps of 1e-6)."""
    for k in range(1, 400001):
        P, s = elastic_path(k * 1e-6)
        if s >= strength(curve, T_I, P):
            return P, s
    return None


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    ps = [20.0 * k / 400 for k in range(401)]
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for name, (ci, cf, col) in SETS.items():
        ls_i = (0, (6, 3)) if name.startswith("(b)") else "-"  # (a) and (b) intact coincide
        ax.plot(ps, [strength(ci, T_I, p) for p in ps], color=col, ls=ls_i, lw=1.8,
                label=f"$\\sigma_i$ {name}")
        ax.plot(ps, [strength(cf, T_F, p) for p in ps], color=col, ls=":", lw=1.8,
                label=f"$\\sigma_f$ {name}")
        hel = model_hel(ci)
        if hel:
            ax.plot(*hel, marker="x", color=col, ms=8, ls="none")
    path = [elastic_path(k * 1e-4) for k in range(0, 901)]
    path = [(P, s) for P, s in path if P <= 20.0]
    ax.plot([P for P, _ in path], [s for _, s in path], color="grey", lw=1.0, ls="-.",
            label="elastic uniaxial-strain path (x: model HEL)")
    ax.plot([8.71], [1.5 * (19.0 - 8.71)], marker="o", color="k", ls="none",
            label="JH-2 B4C ($P_{HEL}$, $\\sigma_{HEL}$)")
    ax.set_xlim(0, 20)
    ax.set_ylim(0, 16)
    ax.set_xlabel("Pressure P (GPa)")
    ax.set_ylabel("Strength limit $\\sigma$ (GPa)")
    ax.set_title("B$_4$C strength limits, Table I (Eqs. 2-3, $\\dot\\varepsilon^*$ = 1)")
    ax.legend(fontsize=7, loc="lower right", bbox_to_anchor=(1.0, 0.15))
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(sys.argv[1], dpi=150)


if __name__ == "__main__":
    main()
