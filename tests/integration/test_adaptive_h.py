"""run.h_adapt = "shape" (E115-E116) in whole runs, on the tiny Sod slab (sod_tiny.toml), with the
band [0.75, 0.9] so that the scale acts within its 0.1 us (the default band acts in the last step).

A: without it the snapshots hold no smoothing_scale; with it they do, every scale in [1, h_adapt_max],
   some above 1 (the rarefaction stretches the arrangement along x), and the densities
   differ from the run without it.
B: mass is kept exactly and energy to 1e-12 (the pair terms stay symmetric in h_ij).
C: a restart of the second checkpoint (t = 0.06, scales up to 1.28) ends bitwise equal: the scale
   is checkpointed.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import csph_it as it  # noqa: E402

it.need_h5py()
import h5py  # noqa: E402

ctx = it.Context()


def last_snapshot(d):
    return os.path.join(d, "snapshots", it.files(d, "snapshots")[-1])


runs = {}
for mode in ("none", "shape"):
    d = ctx.path(mode)
    r = ctx.run(["run", ctx.deck("sod_tiny.toml"), "-o", d, "--threads", "2",
                 "--set", f'run.h_adapt="{mode}"', "--set", "run.h_adapt_band=[0.75, 0.9]"])
    ctx.expect_rc(r, 0, f"run with h_adapt = {mode}")
    runs[mode] = d

with h5py.File(last_snapshot(runs["none"])) as f:
    ctx.check("smoothing_scale" not in f["particles"], "A: no smoothing_scale without h_adapt")
with h5py.File(last_snapshot(runs["shape"])) as f:
    s = f["particles/smoothing_scale"][:]
    ctx.check(s.min() >= 1.0 and s.max() <= 2.0, "A: every scale in [1, 2]",
              f"{s.min()} .. {s.max()}")
    ctx.check((s > 1.0).sum() > 0, "A: some scales grew", f"{(s > 1.0).sum()} of {len(s)}")
d = it.h5_datasets_equal(last_snapshot(runs["none"]), last_snapshot(runs["shape"]))
ctx.check(any(x.startswith("density") for x in d), "A: the densities change",
          "; ".join(d) or "identical")

c = it.summary(runs["shape"])["conservation"]
ctx.check(c["mass_relative_error"] == 0.0, "B: mass kept exactly", f"{c['mass_relative_error']}")
ctx.check(abs(c["energy_relative_error"]) <= 1e-12, "B: energy kept to 1e-12",
          f"{c['energy_relative_error']}")

ck = it.files(runs["shape"], "checkpoints")
if ctx.check(len(ck) >= 2, "C: the run wrote two checkpoints"):
    with h5py.File(os.path.join(runs["shape"], "checkpoints", ck[1])) as f:
        ctx.check(f["particles/smoothing_scale"][:].max() > 1.0, "C: the checkpoint holds grown scales")
    r = ctx.run(["restart", os.path.join(runs["shape"], "checkpoints", ck[1]), "-o",
                 ctx.path("restart"), "--threads", "2"])
    ctx.expect_rc(r, 0, "C: restart of the second checkpoint")
    d = it.h5_datasets_equal(last_snapshot(runs["shape"]), last_snapshot(ctx.path("restart")))
    ctx.check(not d, "C: the restarted run ends bitwise equal", "; ".join(d))

sys.exit(it.finish(ctx))
