"""Read csph snapshots (HDF5, design.md section 6) with h5py."""
import glob
import json
import os

import h5py
import numpy as np


def load(path):
    with h5py.File(path, "r") as f:
        d = {k: f["particles"][k][()] for k in f["particles"].keys()}
        d["time"] = float(f.attrs["time"])
        d["step"] = int(f.attrs["step"])
    return d


def snapshots(run_dir):
    return sorted(glob.glob(os.path.join(run_dir, "snapshots", "snap_*.h5")))


def last(run_dir):
    return load(snapshots(run_dir)[-1])


def at_time(run_dir, t, tol=1e-9):
    for p in snapshots(run_dir):
        with h5py.File(p, "r") as f:
            if abs(float(f.attrs["time"]) - t) <= tol * max(1.0, abs(t)):
                return load(p)
    raise KeyError(f"no snapshot at t = {t} in {run_dir}")


def nearest(run_dir, times):
    """The snapshot paths nearest to each of `times` (us), in that order; all of them if None."""
    paths = snapshots(run_dir)
    if times is None:
        return paths
    have = np.array([float(h5py.File(p, "r").attrs["time"]) for p in paths])
    return [paths[int(np.argmin(np.abs(have - float(t))))] for t in times]


def material_id(run_dir, name):
    """The material index of `name` in the run's snapshots."""
    with h5py.File(snapshots(run_dir)[0], "r") as f:
        names = [n.decode() if isinstance(n, bytes) else str(n) for n in f["materials"]["names"][()]]
    return names.index(name)


def summary(run_dir):
    with open(os.path.join(run_dir, "summary.json")) as f:
        return json.load(f)


def binned(x, q, lo, hi, nbins):
    """Mean of q in nbins equal bins of x over [lo, hi]; returns centres and means (nan if empty)."""
    edges = np.linspace(lo, hi, nbins + 1)
    idx = np.clip(np.digitize(x, edges) - 1, 0, nbins - 1)
    ok = (x >= lo) & (x < hi)
    s = np.bincount(idx[ok], weights=q[ok], minlength=nbins)
    n = np.bincount(idx[ok], minlength=nbins)
    with np.errstate(invalid="ignore"):
        return 0.5 * (edges[1:] + edges[:-1]), s / n
