#!/usr/bin/python3
"""How consistent a run's particle arrangement is with its densities (E113), per snapshot.

    /usr/bin/python3 tools/kernel_sums.py RUN_DIR --material lead [--times 0,10,20,30,33]
        [--profile-x X0,X1,N]

For the particles of one material it prints the median and 10 % quantile of the nearest-neighbour
distance over the spacing their volumes imply, (m/rho)^(1/3), and the median kernel sum of the
volumes S_i = sum_j V_j W(r_ij, h_ij) (E113a, Wendland C2; about 1.02 on a relaxed or cubic
arrangement whose densities fit it). The symmetry planes and periodic boundaries of the run's
used_deck.toml are included as images. With --profile-x, S and the density are also averaged in N
bins of x over [X0, X1] (a 1-D slab such as the planar detonation).
"""
import argparse
import itertools
import os
import sys
import tomllib

import numpy as np
from scipy.spatial import cKDTree

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests", "verification"))
import snap  # noqa: E402


def W(r, h):
    q = r / h
    t = np.clip(1 - 0.5 * q, 0, None)
    return 21 / (16 * np.pi * h ** 3) * t ** 4 * (2 * q + 1)


def images(x, boundaries):
    """x and its images under the deck's symmetry planes and periodic boundaries (one shift each)."""
    ops = []
    for b in boundaries:
        if b["kind"] == "symmetry":
            n, c = np.array(b["normal"], float), b.get("offset", 0.0)
            n /= np.linalg.norm(n)
            ops.append([lambda y: y, lambda y, n=n, c=c: y - 2 * ((y @ n) - c)[:, None] * n])
        elif b["kind"] == "periodic":
            k, L = "xyz".index(b["axis"]), b["hi"] - b["lo"]
            e = np.eye(3)[k] * L
            ops.append([lambda y: y, lambda y, e=e: y + e, lambda y, e=e: y - e])
    out = []
    for combo in itertools.product(*ops):
        y = x
        for f in combo:
            y = f(y)
        out.append(y)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--material", required=True)
    ap.add_argument("--times", help="snapshot times (us), nearest snapshot each; default all")
    ap.add_argument("--profile-x")
    a = ap.parse_args()
    with open(os.path.join(a.run, "used_deck.toml"), "rb") as f:
        deck = tomllib.load(f)
    mat = snap.material_id(a.run, a.material)
    for p in snap.nearest(a.run, a.times.split(",") if a.times else None):
        s = snap.load(p)
        mine = np.where(s["material"] == mat)[0]
        x, V, h = s["position"], s["mass"] / s["density"], s["smoothing_length"]
        imgs = images(x, deck.get("boundaries", []))
        X, VV, HH = np.vstack(imgs), np.tile(V, len(imgs)), np.tile(h, len(imgs))
        tree = cKDTree(X)
        d, _ = tree.query(x[mine], k=2)
        nn = d[:, 1] / V[mine] ** (1 / 3)
        S = np.empty(len(mine))
        for k, i in enumerate(mine):
            j = np.array(tree.query_ball_point(x[i], 2 * max(h[i], HH.max())))
            r = np.linalg.norm(X[j] - x[i], axis=1)
            hij = 0.5 * (h[i] + HH[j])
            S[k] = np.sum(VV[j] * W(r, hij))
        print(f"t {s['time']:.4g} us, {a.material} ({len(mine)}): nearest neighbour / (m/rho)^(1/3) median "
              f"{np.median(nn):.3f}, p10 {np.quantile(nn, 0.1):.3f}; kernel sum S median {np.median(S):.3f}; "
              f"density median {np.median(s['density'][mine]):.4g}")
        if a.profile_x:
            x0, x1, n = (float(v) for v in a.profile_x.split(","))
            edges = np.linspace(x0, x1, int(n) + 1)
            b = np.digitize(x[mine, 0], edges) - 1
            for q in range(int(n)):
                m = b == q
                if m.any():
                    print(f"  x {0.5 * (edges[q] + edges[q + 1]):8.3f}: S {S[m].mean():.4f}, "
                          f"density {s['density'][mine][m].mean():.4f}")


if __name__ == "__main__":
    main()
