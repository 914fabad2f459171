"""csph restart continues a run so that it ends bitwise identical to the uninterrupted run
(design.md sections 4 and 6; same thread count).

A: the uninterrupted run of sod_tiny.toml (checkpoint_every lands checkpoints mid-run).
B: csph restart of A's first checkpoint into a new directory: its snapshots after the checkpoint
   must equal A's byte for byte, and its summary must count the same steps.
C: a copy of A's directory restarted in place from the same checkpoint (default -o): probes.csv
   and snapshots.xdmf must come out identical to A's (rows and grids after the checkpoint time are
   dropped and recomputed).
D: a restart of a checkpoint written by the restarted run B (a chain of restarts).
E: a restart with another thread count says that it is not bitwise.
F: run.max_steps stops the run with a checkpoint, counting steps from the start of the run.
G: checkpoints do not perturb a run: a run that writes a wall-clock checkpoint after every step
   ends bitwise equal to a never-checkpointed run (a checkpoint stores the neighbour-list build
   state, so neither run is forced to rebuild), and a restart from one of its mid-run checkpoints
   ends bitwise equal to the never-checkpointed run too.
"""
import os
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import csph_it as it  # noqa: E402

it.need_h5py()
import h5py  # noqa: E402

ctx = it.Context()
deck = ctx.deck("sod_tiny.toml")
A, B, C, D = (ctx.path(n) for n in "ABCD")

r = ctx.run(["run", deck, "-o", A, "--threads", "2"])
ctx.expect_rc(r, 0, "A: uninterrupted run")
sa = it.summary(A)
ckpts = it.files(A, "checkpoints")
ctx.check(len(ckpts) >= 2, "A wrote at least two checkpoints mid-run", f"{ckpts}")
if not ckpts:
    sys.exit(it.finish(ctx))
ck = os.path.join(A, "checkpoints", ckpts[0])
with h5py.File(ck, "r") as f:
    t_ck = float(f.attrs["time"])
    ctx.check(f.attrs["csph_file"] == "checkpoint", "checkpoint file says csph_file=checkpoint")
ctx.check(0 < t_ck < sa["t_end"], f"first checkpoint is mid-run (t = {t_ck})")
snaps_a = it.files(A, "snapshots")


def compare_after(run_dir, label, t_from):
    """Every snapshot of run_dir written after t_from equals A's of the same name."""
    later = []
    for s in it.files(run_dir, "snapshots"):
        with h5py.File(os.path.join(run_dir, "snapshots", s), "r") as f:
            if float(f.attrs["time"]) > t_from:
                later.append(s)
    ctx.check(len(later) > 0 and later[-1] == snaps_a[-1],
              f"{label}: snapshots after the checkpoint, ending with A's last ({snaps_a[-1]})",
              f"{later}")
    for s in later:
        if not ctx.check(s in snaps_a, f"{label}: {s} also written by A"):
            continue
        d = it.h5_datasets_equal(os.path.join(A, "snapshots", s),
                                 os.path.join(run_dir, "snapshots", s))
        ctx.check(not d, f"{label}: {s} bitwise equal to A's", "; ".join(d))


# B: restart into a new directory.
r = ctx.run(["restart", ck, "-o", B, "--threads", "2"])
ctx.expect_rc(r, 0, "B: restart into a new directory")
sb = it.summary(B)
ctx.check(sb["status"] == "completed", "B: status completed")
ctx.check(sb["steps"] == sa["steps"], "B: same step count as A", f"{sb['steps']} vs {sa['steps']}")
ctx.check(sb["t"] == sa["t"], "B: same final time as A")
compare_after(B, "B", t_ck)
ctx.check("note:" not in r.stderr, "B: no thread-count note on the same thread count", r.stderr)

# C: in-place restart of a copy of A.
shutil.copytree(A, C)
ck_c = os.path.join(C, "checkpoints", ckpts[0])
r = ctx.run(["restart", ck_c, "--threads", "2"])
ctx.expect_rc(r, 0, "C: in-place restart (default run directory)")
compare_after(C, "C", t_ck)
for name in ("probes.csv", "snapshots.xdmf"):
    with open(os.path.join(A, name)) as fa, open(os.path.join(C, name)) as fc:
        ta, tc = fa.read(), fc.read()
    ctx.check(ta == tc, f"C: {name} identical to A's",
              f"A has {ta.count(chr(10))} lines, C has {tc.count(chr(10))}")
with open(os.path.join(C, "log.txt")) as f:
    log = f.read()
ctx.check("fresh start" in log and "restart from" in log, "C: log.txt appended with the restart")

# D: restart a checkpoint of the restarted run B.
later = [c for c in it.files(B, "checkpoints")]
if ctx.check(len(later) >= 1, "B wrote checkpoints of its own", f"{later}"):
    r = ctx.run(["restart", os.path.join(B, "checkpoints", later[0]), "-o", D, "--threads", "2"])
    ctx.expect_rc(r, 0, "D: restart of a restarted run's checkpoint")
    with h5py.File(os.path.join(B, "checkpoints", later[0]), "r") as f:
        compare_after(D, "D", float(f.attrs["time"]))

# E: another thread count is allowed but reported.
r = ctx.run(["restart", ck, "-o", ctx.path("E"), "--threads", "1"])
ctx.expect_rc(r, 0, "E: restart on 1 thread")
ctx.check("not bitwise" in r.stderr, "E: stderr says the continuation is not bitwise", r.stderr)
with open(ctx.path("E", "log.txt")) as f:
    ctx.check("not bitwise" in f.read(), "E: log.txt says the continuation is not bitwise")

# F: max_steps is a resumable stop counted from the start of the run.
F = ctx.path("F")
r = ctx.run(["run", deck, "-o", F, "--threads", "2", "--set", "run.max_steps=10"])
ctx.expect_rc(r, 0, "F: run stopped by max_steps")
sf = it.summary(F)
ctx.check(sf["steps"] == 10 and "max_steps" in sf.get("message", ""),
          "F: 10 steps, message names max_steps", f"{sf.get('steps')} {sf.get('message')}")
ctx.check("ckpt_000010.h5" in it.files(F, "checkpoints"), "F: checkpoint at the stop")
r = ctx.run(["restart", os.path.join(F, "checkpoints", "ckpt_000010.h5"), "--threads", "2"])
ctx.expect_rc(r, 0, "F: restart with the same max_steps")
ctx.check(it.summary(F)["steps"] == 10, "F: max_steps counts from the run's start (no more steps)")
r = ctx.run(["restart", os.path.join(F, "checkpoints", "ckpt_000010.h5"), "--threads", "2",
             "--set", "run.max_steps=0"])
ctx.expect_rc(r, 0, "F: restart with max_steps lifted")
sf = it.summary(F)
ctx.check(sf["status"] == "completed" and sf["t"] == sf["t_end"], "F: continued to t_end")

# G: a never-checkpointed run N, and a run W with a wall-clock checkpoint after every step (both
# with checkpoint_every = 0, so that no step is shortened to land on a checkpoint time).
N, W, WR = ctx.path("N"), ctx.path("W"), ctx.path("WR")
no_ckpt = ["--set", "output.checkpoint_every=0", "--set", "output.checkpoint_every_minutes=0"]
r = ctx.run(["run", deck, "-o", N, "--threads", "2"] + no_ckpt)
ctx.expect_rc(r, 0, "G: never-checkpointed run N")
ctx.check(it.files(N, "checkpoints") == [], "G: N wrote no checkpoint", f"{it.files(N, 'checkpoints')}")
r = ctx.run(["run", deck, "-o", W, "--threads", "2", "--set", "output.checkpoint_every=0",
             "--set", "output.checkpoint_every_minutes=1e-9"])
ctx.expect_rc(r, 0, "G: run W with a wall-clock checkpoint after every step")
ck_w = it.files(W, "checkpoints")
ctx.check(len(ck_w) >= 10, "G: W wrote a checkpoint after (nearly) every step", f"{len(ck_w)}")
sn, sw = it.summary(N), it.summary(W)
ctx.check(sn["steps"] == sw["steps"], "G: W takes the same steps as N", f"{sw['steps']} vs {sn['steps']}")
snaps_n = it.files(N, "snapshots")
ctx.check(snaps_n == it.files(W, "snapshots"), "G: W writes the snapshots N writes")
for s in snaps_n:
    d = it.h5_datasets_equal(os.path.join(N, "snapshots", s), os.path.join(W, "snapshots", s))
    ctx.check(not d, f"G: W's {s} bitwise equal to N's", "; ".join(d))
if ck_w:
    mid = ck_w[len(ck_w) // 2]
    r = ctx.run(["restart", os.path.join(W, "checkpoints", mid), "-o", WR, "--threads", "2"] + no_ckpt)
    ctx.expect_rc(r, 0, f"G: restart of W's mid-run checkpoint {mid}")
    last = snaps_n[-1]
    ctx.check(last in it.files(WR, "snapshots"), f"G: the restart writes the final snapshot {last}")
    if last in it.files(WR, "snapshots"):
        d = it.h5_datasets_equal(os.path.join(N, "snapshots", last), os.path.join(WR, "snapshots", last))
        ctx.check(not d, f"G: restarted final {last} bitwise equal to the never-checkpointed run's",
                  "; ".join(d))
    ctx.check(it.summary(WR)["steps"] == sn["steps"], "G: the restart ends at N's step count")

sys.exit(it.finish(ctx))
