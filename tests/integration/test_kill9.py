"""kill -9 at random moments of a run that writes a checkpoint every few steps, then `csph
restart` of the newest checkpoint in place: the run ends bitwise equal to the uninterrupted one
(final snapshot) and its probes.csv equals the uninterrupted run's byte for byte: no row lost, none
repeated (issue 12 item 5: probes.csv is flushed and synced at every checkpoint, the checkpoint
records its length, the restart cuts the file to it).
"""
import os
import random
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import csph_it as it  # noqa: E402

it.need_h5py()

ctx = it.Context()
deck = ctx.deck("sod_tiny.toml")
ARGS = ["--threads", "1", "--set", "run.t_end=0.4", "--set", "output.checkpoint_every=0.01"]

R = ctx.path("R")
r = ctx.run(["run", deck, "-o", R] + ARGS, timeout=300)
ctx.expect_rc(r, 0, "the uninterrupted run")
n_ck = len(it.files(R, "checkpoints"))
ctx.check(n_ck >= 10, f"the uninterrupted run wrote {n_ck} checkpoints")
with open(os.path.join(R, "probes.csv"), "rb") as f:
    probes_r = f.read()
final = it.files(R, "snapshots")[-1]

def done_checkpoints(d):
    return [c for c in it.files(d, "checkpoints") if c.endswith(".h5")]  # not *.h5.tmp


rng = random.Random(9)
KILLS = 4
for k in range(KILLS):
    d = ctx.path(f"K{k}")
    p = subprocess.Popen([ctx.csph, "run", deck, "-o", d] + ARGS, stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL, cwd=ctx.work)
    want = rng.randint(1, max(1, n_ck // 2))  # checkpoints before the kill
    deadline = time.time() + 120
    while time.time() < deadline and p.poll() is None and len(done_checkpoints(d)) < want:
        time.sleep(0.01)
    time.sleep(rng.uniform(0.0, 0.05))
    if p.poll() is not None:
        ctx.fail(f"kill {k}: the run ended before the kill (exit {p.returncode})")
        continue
    p.send_signal(signal.SIGKILL)
    p.wait()
    cks = done_checkpoints(d)
    if not ctx.check(bool(cks), f"kill {k}: a checkpoint is left ({len(cks)})"):
        continue
    r = ctx.run(["restart", os.path.join(d, "checkpoints", cks[-1]), "--threads", "1"],
                timeout=300)
    ctx.expect_rc(r, 0, f"kill {k}: restart of {cks[-1]}")
    with open(os.path.join(d, "probes.csv"), "rb") as f:
        probes_k = f.read()
    lk, lr = probes_k.count(b"\n"), probes_r.count(b"\n")
    ctx.check(probes_k == probes_r, f"kill {k} after {cks[-1]}: probes.csv equals the "
              f"uninterrupted run's ({lk} vs {lr} lines)")
    diffs = it.h5_datasets_equal(os.path.join(d, "snapshots", final),
                                 os.path.join(R, "snapshots", final))
    ctx.check(not diffs, f"kill {k}: final snapshot {final} bitwise equal", "; ".join(diffs[:3]))

sys.exit(it.finish(ctx))
