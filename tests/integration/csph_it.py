"""Shared helpers of the run-driver integration tests (tests/integration/test_*.py).

Each test script is run by ctest as
    python3 test_NAME.py --csph PATH/TO/csph --decks tests/integration/decks --work BUILD/work/NAME
and exits 0 (pass), 1 (fail) or 77 (skipped: a Python module it needs is missing).
"""
import argparse
import json
import os
import shutil
import subprocess
import sys


class Context:
    def __init__(self):
        p = argparse.ArgumentParser()
        p.add_argument("--csph", required=True)
        p.add_argument("--decks", required=True)
        p.add_argument("--work", required=True)
        a = p.parse_args()
        self.csph = os.path.abspath(a.csph)
        self.decks = os.path.abspath(a.decks)
        self.work = os.path.abspath(a.work)
        if not os.access(self.csph, os.X_OK):
            print(f"skipped: {self.csph} is not built")
            sys.exit(77)
        shutil.rmtree(self.work, ignore_errors=True)
        os.makedirs(self.work)
        self.failures = []

    def deck(self, name):
        return os.path.join(self.decks, name)

    def path(self, *parts):
        return os.path.join(self.work, *parts)

    def run(self, args, timeout=120, cwd=None):
        """Runs csph with `args`; returns the CompletedProcess (text stdout/stderr)."""
        cmd = [self.csph] + [str(a) for a in args]
        try:
            r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout,
                               cwd=cwd or self.work)
        except subprocess.TimeoutExpired:
            self.fail(f"timed out after {timeout} s: {' '.join(cmd)}")
            raise SystemExit(finish(self))
        return r

    def check(self, cond, what, detail=""):
        if cond:
            print(f"ok   {what}")
        else:
            print(f"FAIL {what}" + (f"\n     {detail}" if detail else ""))
            self.failures.append(what)
        return cond

    def fail(self, what):
        self.check(False, what)

    def expect_rc(self, r, rc, what):
        return self.check(r.returncode == rc, f"{what}: exit status {rc}",
                          f"got {r.returncode}\n--- stderr:\n{r.stderr[-3000:]}")


def finish(ctx):
    if ctx.failures:
        print(f"\n{len(ctx.failures)} check(s) failed:")
        for f in ctx.failures:
            print(f"  {f}")
        return 1
    print("\nall checks passed")
    return 0


def need_h5py():
    try:
        import h5py  # noqa: F401
        import numpy  # noqa: F401
    except ImportError as e:
        print(f"skipped: {e} (install python3-h5py and python3-numpy)")
        sys.exit(77)


def summary(run_dir):
    with open(os.path.join(run_dir, "summary.json")) as f:
        return json.load(f)


def files(run_dir, sub):
    d = os.path.join(run_dir, sub)
    return sorted(os.listdir(d)) if os.path.isdir(d) else []


def h5_datasets_equal(a_path, b_path):
    """Byte-for-byte comparison of every /particles dataset and the time/step attributes.
    Returns a list of differences (empty when identical)."""
    import h5py
    import numpy as np
    diffs = []
    with h5py.File(a_path, "r") as a, h5py.File(b_path, "r") as b:
        ka, kb = sorted(a["particles"].keys()), sorted(b["particles"].keys())
        if ka != kb:
            diffs.append(f"dataset names differ: {ka} vs {kb}")
        for k in sorted(set(ka) & set(kb)):
            x, y = a["particles"][k][()], b["particles"][k][()]
            if x.dtype != y.dtype or x.shape != y.shape:
                diffs.append(f"{k}: {x.dtype}{x.shape} vs {y.dtype}{y.shape}")
            elif not np.array_equal(x.view(np.uint8), y.view(np.uint8)):
                n = int(np.count_nonzero(x != y))
                diffs.append(f"{k}: {n} values differ")
        for attr in ("time", "step"):
            if a.attrs[attr] != b.attrs[attr]:
                diffs.append(f"attribute {attr}: {a.attrs[attr]} vs {b.attrs[attr]}")
    return diffs
