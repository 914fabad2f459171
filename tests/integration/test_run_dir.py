"""A run directory belongs to one process, and a fresh run into a used directory never mixes with
the earlier run (docs/architecture.md section 8, issue 12 items 4 and 10).

1. While a run holds DIR (DIR/.csph.lock, flock, its PID), a second `csph run` and a `csph
   restart` into DIR are refused at once with exit 1, naming the holder's PID; once the holder
   has stopped (SIGTERM: exit 3), the restart into its own directory continues the run.
2. A lock left by a process killed with SIGKILL does not block the next run (the kernel drops
   the flock with the process).
3. A fresh run into a used directory first removes the earlier run's outputs: after another deck
   ran there, the directory holds exactly what a run into an empty directory holds (same file
   names, snapshots of the new deck only, the new probes.csv header), and during the new run the
   earlier "completed" summary.json is gone.
4. log.txt or used_deck.toml that cannot be written (here: a directory, or /dev/full) gives exit
   2, not 0.
"""
import os
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import csph_it as it  # noqa: E402

it.need_h5py()
import h5py  # noqa: E402

ctx = it.Context()
sod = ctx.deck("sod_tiny.toml")
solid = ctx.deck("solid_tiny.toml")
LONG = ["--threads", "1", "--set", "run.t_end=3.0", "--set", "output.checkpoint_every=0.03",
        "--set", "output.progress_every_seconds=0.05"]


def start(args, d):
    err = open(d + ".stderr", "w+")
    p = subprocess.Popen([ctx.csph] + args, stdout=subprocess.DEVNULL, stderr=err, cwd=ctx.work)
    return p, err


def wait_for_checkpoint(p, d, timeout=120):
    """Waits until p's log.txt (of the sod deck, not an earlier run's) names a checkpoint."""
    deadline = time.time() + timeout
    log = os.path.join(d, "log.txt")
    while time.time() < deadline and p.poll() is None:
        try:
            with open(os.path.join(d, ".csph.lock")) as f:
                mine = f.read().strip() == str(p.pid)
            with open(log) as f:
                text = f.read()
                if mine and f"deck: {sod}" in text and "\ncheckpoint " in text:
                    return True
        except OSError:
            pass
        time.sleep(0.05)
    return False


def stop(p, sig=signal.SIGTERM):
    if p.poll() is None:
        p.send_signal(sig)
    try:
        return p.wait(timeout=120)
    except subprocess.TimeoutExpired:
        p.kill()
        return None


# 1. The lock.
A = ctx.path("A")
pa, _ = start(["run", sod, "-o", A] + LONG, A)
if ctx.check(wait_for_checkpoint(pa, A), "A is running and wrote a checkpoint"):
    with open(os.path.join(A, ".csph.lock")) as f:
        ctx.check(f.read().strip() == str(pa.pid), "A/.csph.lock holds A's PID")
    t0 = time.time()
    r = ctx.run(["run", sod, "-o", A, "--threads", "1"])
    dt = time.time() - t0
    ctx.expect_rc(r, 1, "a second run into A while A runs")
    ctx.check(f"PID {pa.pid}" in r.stderr, "the refusal names the holder's PID", r.stderr[-500:])
    ctx.check(dt < 5, f"refused at once ({dt:.2f} s)")
    ck = os.path.join(A, "checkpoints", it.files(A, "checkpoints")[0])
    r = ctx.run(["restart", ck, "--threads", "1"])
    ctx.expect_rc(r, 1, "a restart into A while A runs")
    ctx.check(f"PID {pa.pid}" in r.stderr, "the restart's refusal names the holder's PID")
    ctx.check(pa.poll() is None, "A still running after the refused attempts")
    ctx.check(os.path.exists(os.path.join(A, "summary.json")) is False,
              "the refused run wrote no summary.json into A")
    rc = stop(pa)
    ctx.check(rc == 3, f"A stopped by SIGTERM: exit 3 (got {rc})")
    last = os.path.join(A, "checkpoints", it.files(A, "checkpoints")[-1])
    r = ctx.run(["restart", last, "--threads", "1", "--set", "run.t_end=0.2"], timeout=300)
    ctx.expect_rc(r, 0, "restart into A once A has stopped")
    ctx.check(it.summary(A)["status"] == "completed", "A completed after the restart")
else:
    stop(pa)

# 2. A SIGKILLed holder leaves no lock behind.
K = ctx.path("K")
pk, _ = start(["run", sod, "-o", K] + LONG, K)
if wait_for_checkpoint(pk, K):
    stop(pk, signal.SIGKILL)
    r = ctx.run(["run", sod, "-o", K, "--threads", "1", "--set", "run.t_end=0.02"])
    ctx.expect_rc(r, 0, "a run into the directory of a SIGKILLed run")
else:
    stop(pk, signal.SIGKILL)
    ctx.fail("K did not start")

# 3. A fresh run into a used directory.
U, F = ctx.path("U"), ctx.path("F")
r = ctx.run(["run", solid, "-o", U, "--threads", "1"], timeout=300)
ctx.expect_rc(r, 0, "the earlier run (solid_tiny) into U")
os.makedirs(os.path.join(U, "analysis"), exist_ok=True)
with open(os.path.join(U, "analysis", "history.csv"), "w") as f:
    f.write("old\n")
with open(os.path.join(U, "notes.txt"), "w") as f:
    f.write("the user's own file\n")
# The new run, killed after its first checkpoint: the old summary must be gone already.
pu, _ = start(["run", sod, "-o", U] + LONG, U)
if wait_for_checkpoint(pu, U):
    ctx.check(not os.path.exists(os.path.join(U, "summary.json")),
              "during the new run U holds no summary.json of the earlier run")
stop(pu, signal.SIGKILL)
r = ctx.run(["run", sod, "-o", U, "--threads", "1"], timeout=300)
ctx.expect_rc(r, 0, "the new run (sod_tiny) into U")
r = ctx.run(["run", sod, "-o", F, "--threads", "1"], timeout=300)
ctx.expect_rc(r, 0, "the same run into an empty directory F")
for sub in ("snapshots", "checkpoints"):
    ctx.check(it.files(U, sub) == it.files(F, sub), f"U/{sub} holds what F/{sub} holds",
              f"{it.files(U, sub)} vs {it.files(F, sub)}")
top_u = sorted(set(os.listdir(U)) - {"notes.txt"})
ctx.check(top_u == sorted(os.listdir(F)), "U holds the files F holds (the old analysis/ gone)",
          f"{top_u} vs {sorted(os.listdir(F))}")
ctx.check(os.path.exists(os.path.join(U, "notes.txt")), "a file csph does not write is kept")
for s in it.files(U, "snapshots"):
    d = it.h5_datasets_equal(os.path.join(U, "snapshots", s), os.path.join(F, "snapshots", s))
    ctx.check(not d, f"U/snapshots/{s} equals F's", "; ".join(d[:3]))
with open(os.path.join(U, "probes.csv")) as a, open(os.path.join(F, "probes.csv")) as b:
    ctx.check(a.read() == b.read(), "U/probes.csv equals F's (header of the new deck)")

# 4. log.txt and used_deck.toml that cannot be written (a restart keeps the directory).
for name, how in (("log.txt", "dir"), ("used_deck.toml", "dir"), ("log.txt", "full"),
                  ("used_deck.toml", "full")):
    W = ctx.path(f"W_{name}_{how}")
    r = ctx.run(["run", sod, "-o", W, "--threads", "1"], timeout=300)
    ck = os.path.join(W, "checkpoints", it.files(W, "checkpoints")[0])
    p = os.path.join(W, name)
    os.remove(p)
    if how == "dir":
        os.makedirs(p)
    else:
        os.symlink("/dev/full", p)
    r = ctx.run(["restart", ck, "--threads", "1"], timeout=300)
    ctx.expect_rc(r, 2, f"restart with {name} unwritable ({how})")
    ctx.check(name in r.stderr, f"the error names {name}", r.stderr[-400:])

sys.exit(it.finish(ctx))
