#!/usr/bin/python3
"""How exact the continuity rate is on a run's particle arrangement (E34, E37, E104).

    /usr/bin/python3 tools/continuity_check.py RUN_DIR --material lead [--times 4,8]

For each snapshot it puts a divergence-free field on the particles, the incompressible
implosion v = -(R/r)^2 r_hat about the origin (R: the median radius of the material's particles),
and evaluates the velocity divergence the way the continuity equation does, with the snapshot's
positions, volumes and h (Wendland C2):
  uncorrected    sum_j V_j (v_j - v_i) . grad W_ij;
  own M^-1       the same with M_i^-1 grad W (E34: exact for linear fields);
  symmetric      with (M_i^-1 + M_j^-1)/2 grad W, the pair direction G_ij of E37.
M^-1 is taken as the code takes it: I where det M <= 0.05, blended towards I where
tr M^-1 > 6.5 (E104). The material's particles are split into fifths by radius. Each fifth's mean
is printed in units of 2|v|/r at R, the size of each of the two parts that cancel (tangential
compression, radial stretch). The exact value is 0.
"""
import argparse
import os
import sys
import tomllib

import numpy as np
from scipy.spatial import cKDTree

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests", "verification"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import snap  # noqa: E402
from kernel_sums import images  # noqa: E402


def dWdr(r, h):
    """|dW/dr| of the Wendland C2 kernel (E10), support 2h."""
    q = r / h
    t = np.clip(1 - 0.5 * q, 0, None)
    return 5 * q * 21 / (16 * np.pi * h ** 3) * t ** 3 / h


def inverse_as_the_code(M):
    """M^-1 with the determinant floor and the trace blend of E104."""
    if not np.linalg.det(M) > 0.05:
        return np.eye(3)
    Mi = np.linalg.inv(M)
    tau = np.trace(Mi)
    if tau > 6.5:
        w = (6.5 - 3.0) / (tau - 3.0)
        Mi = w * Mi + (1 - w) * np.eye(3)
    return Mi


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--material", required=True)
    ap.add_argument("--times", help="snapshot times (us), nearest snapshot each; default all")
    a = ap.parse_args()
    with open(os.path.join(a.run, "used_deck.toml"), "rb") as f:
        deck = tomllib.load(f)
    if deck["run"].get("kernel", "wendland_c2") != "wendland_c2":
        sys.exit("continuity_check.py: only the Wendland C2 kernel")
    mat = snap.material_id(a.run, a.material)
    for p in snap.nearest(a.run, a.times.split(",") if a.times else None):
        s = snap.load(p)
        x, V, h = s["position"], s["mass"] / s["density"], s["smoothing_length"]
        mine = np.where(s["material"] == mat)[0]
        R = float(np.median(np.linalg.norm(x[mine], axis=1)))

        def field(y):
            r = np.linalg.norm(y, axis=1)
            return -((R / r) ** 2 / r)[:, None] * y

        imgs = images(x, deck.get("boundaries", []))
        # Each image's orthogonal map Q (a mirror image's M^-1 is Q M^-1 Q^T).
        basis = images(np.vstack([np.zeros(3), np.eye(3)]), deck.get("boundaries", []))
        Q = [(b[1:] - b[0]).T for b in basis]
        X, VV, HH = np.vstack(imgs), np.tile(V, len(imgs)), np.tile(h, len(imgs))
        vX, n = field(X), len(x)
        tree = cKDTree(X)
        # Every particle within reach of the material needs its M^-1 (the symmetric form).
        near = np.unique(np.concatenate([tree.query_ball_point(x[i], 4 * h.max()) for i in mine]))
        near = np.unique(near % n)
        Minv, pairs = {}, {}
        for i in near:
            j = np.array(tree.query_ball_point(x[i], 2 * max(h[i], HH.max())))
            d = X[j] - x[i]
            r = np.linalg.norm(d, axis=1)
            hij = 0.5 * (h[i] + HH[j])
            ok = (r > 0) & (r < 2 * hij)
            j, d, r, hij = j[ok], d[ok], r[ok], hij[ok]
            e = d / r[:, None]
            w = VV[j] * dWdr(r, hij)
            Minv[i] = inverse_as_the_code(np.einsum("k,ka,kb->ab", w * r, e, e))
            pairs[i] = (j, e, w)
        D = np.zeros((3, len(mine)))
        for k, i in enumerate(mine):
            j, e, w = pairs[i]
            dv = vX[j] - vX[i]
            gi = e @ Minv[i].T
            gj = np.array([Q[jj // n] @ Minv[jj % n] @ Q[jj // n].T @ ee for jj, ee in zip(j, e)])
            D[0, k] = np.sum(w * np.einsum("ka,ka->k", dv, e))
            D[1, k] = np.sum(w * np.einsum("ka,ka->k", dv, gi))
            D[2, k] = np.sum(w * np.einsum("ka,ka->k", dv, 0.5 * (gi + gj)))
        r = np.linalg.norm(x[mine], axis=1)
        fifth = np.clip(np.digitize(r, np.quantile(r, [0.2, 0.4, 0.6, 0.8])), 0, 4)
        unit = 2.0 / R
        print(f"t {s['time']:.4g} us, {a.material} ({len(mine)}), R {R:.3f} mm; divergence per fifth "
              f"(inner to outer) over 2|v|/r = {unit:.4g} /us; exact 0:")
        for name, d in zip(("uncorrected", "own M^-1", "symmetric (E37)"), D):
            print(f"  {name:16s} " + " ".join(f"{np.mean(d[fifth == q]) / unit:+.3f}" for q in range(5)))


if __name__ == "__main__":
    main()
