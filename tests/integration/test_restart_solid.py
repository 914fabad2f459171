"""csph restart of a run with strength (von Mises) ends bitwise identical to the uninterrupted
run: the deviatoric stress, its Jaumann rate (a rate field) and the plastic strain are in the
checkpoint (docs/strength.md section 10; same thread count)."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import csph_it as it  # noqa: E402

it.need_h5py()
import h5py  # noqa: E402

ctx = it.Context()
deck = ctx.deck("solid_tiny.toml")
A, B = ctx.path("A"), ctx.path("B")
r = ctx.run(["run", deck, "-o", A, "--threads", "2"])
ctx.expect_rc(r, 0, "A: uninterrupted run")
ckpts = it.files(A, "checkpoints")
ctx.check(len(ckpts) >= 1, "A wrote a checkpoint mid-run", f"{ckpts}")
if ckpts:
    ck = os.path.join(A, "checkpoints", ckpts[0])
    with h5py.File(ck, "r") as f:
        names = set(f["particles"].keys())
    for n in ("deviatoric_stress", "deviatoric_stress_rate", "plastic_strain"):
        ctx.check(n in names, f"checkpoint holds {n}", f"{sorted(names)}")
    r = ctx.run(["restart", ck, "-o", B, "--threads", "2"])
    ctx.expect_rc(r, 0, "B: restart into a new directory")
    last = it.files(A, "snapshots")[-1]
    d = it.h5_datasets_equal(os.path.join(A, "snapshots", last), os.path.join(B, "snapshots", last))
    ctx.check(not d, f"B: {last} bitwise equal to A's", "; ".join(d))
    with h5py.File(os.path.join(A, "snapshots", last), "r") as f:
        ctx.check(float(f["particles"]["plastic_strain"][()].max()) > 0,
                  "the impact is plastic (max plastic strain > 0)")
sys.exit(it.finish(ctx))
