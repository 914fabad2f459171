"""Stops that must end with a status and a message, never a signal or a hang (issue 12 items 6
and 10; docs/verification.md, Reliability):

1. SIGTERM during the setup (the packing relaxation of a relaxed packing, no cache): exit 3,
   log.txt and summary.json "interrupted" naming the phase.
2. SIGHUP during the step loop: exit 3 with a checkpoint, like SIGTERM.
3. A time step below run.dt_min (E140): exit 2, summary "failed", the message naming the floor
   and the limiting particle's state.
4. `--set run.dt_max=1e-30` (below the default floor): exit 1 naming both keys; at the floor the
   ETA is printed, not a negative overflow.
5. `csph check` of /dev/zero and of a FIFO: exit 1 at once.
6. Out of memory (an address-space limit below the estimate): exit 2 naming the phase and the
   estimate, not "std::bad_alloc".
7. Outputs larger than the free space (E141): a warning with the estimate before the run.
8. SIGTERM during a restart's setup (raised by the fault shim in a read of the checkpoint, so it
   arrives at a known point): exit 3, "interrupted" in summary.json and log.txt, no step and no
   checkpoint, the run directory otherwise unchanged, and the same restart then gives the
   uninterrupted restart's probes.csv and final snapshot.
9. SIGTERM during the lighting-time solve of a programmed burn: exit 3, "interrupted" naming it.
"""
import os
import resource
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import csph_it as it  # noqa: E402

ctx = it.Context()
deck = ctx.deck("sod_tiny.toml")


def popen(args):
    return subprocess.Popen([ctx.csph] + args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            text=True, cwd=ctx.work)


# 1. SIGTERM while the bodies are relaxed (the log is not open yet).
S = ctx.path("setup")
p = popen(["run", deck, "-o", S, "--threads", "1", "--set", 'bodies.0.packing="relaxed"',
           "--set", 'bodies.1.packing="relaxed"', "--set", "packing.cache=false",
           "--set", "bodies.0.spacing=0.01", "--set", "run.max_steps=1"])
time.sleep(0.5)  # in the setup (the guard is installed at once; the relaxation takes seconds)
p.send_signal(signal.SIGTERM)
err = p.communicate(timeout=120)[1]
ctx.check(p.returncode == 3, f"SIGTERM during the packing: exit 3 (got {p.returncode})", err)
if os.path.exists(os.path.join(S, "summary.json")):
    s = it.summary(S)
    ctx.check(s["status"] == "interrupted" and "packing relaxation" in s.get("message", ""),
              "summary.json: interrupted during the packing relaxation", s.get("message", ""))
    with open(os.path.join(S, "log.txt")) as f:
        ctx.check("interrupted by signal 15" in f.read(), "log.txt names the signal")
else:
    ctx.fail("SIGTERM during the packing: summary.json written")

# 2. SIGHUP in the step loop.
H = ctx.path("hup")
p = popen(["run", deck, "-o", H, "--threads", "1", "--set", "run.t_end=3",
           "--set", "output.checkpoint_every=0", "--set", "output.progress_every_seconds=0.05"])
deadline = time.time() + 60
while time.time() < deadline and p.poll() is None:
    try:
        with open(os.path.join(H, "log.txt")) as f:
            if "\nstep " in f.read():
                break
    except OSError:
        pass
    time.sleep(0.02)
p.send_signal(signal.SIGHUP)
err = p.communicate(timeout=120)[1]
ctx.check(p.returncode == 3, f"SIGHUP in the step loop: exit 3 (got {p.returncode})", err)
ctx.check(len(it.files(H, "checkpoints")) == 1, "SIGHUP: a checkpoint written")

# 3. The time-step floor.
r = ctx.run(["run", deck, "-o", ctx.path("floor"), "--threads", "1", "--set", "run.dt_min=0.05"])
ctx.expect_rc(r, 2, "a vote below run.dt_min")
ctx.check("below run.dt_min = 0.05" in r.stderr and "particle id" in r.stderr and
          "density" in r.stderr, "the message names the floor and the particle's state",
          r.stderr[-600:])
ctx.check(it.summary(ctx.path("floor"))["status"] == "failed", "summary.json: failed")

# 4. dt_max below the floor.
r = ctx.run(["check", deck, "--set", "run.dt_max=1e-30"])
ctx.expect_rc(r, 1, "--set run.dt_max=1e-30")
ctx.check("run.dt_max" in r.stderr and "run.dt_min" in r.stderr, "the error names both keys",
          r.stderr[-400:])

# 4b. The smallest step the floor allows: the ETA (about 10^9 times the wall time so far) prints.
r = ctx.run(["run", deck, "-o", ctx.path("eta"), "--threads", "1", "--set", "run.dt_min=1e-12",
             "--set", "run.dt_max=1e-12", "--set", "run.max_steps=3",
             "--set", "output.progress_every_seconds=1e-6"])
ctx.expect_rc(r, 0, "dt_max = dt_min = 1e-12, 3 steps")
etas = [l.split("ETA ")[1].split("  ")[0] for l in r.stderr.splitlines() if "ETA " in l]
ctx.check(etas and all(not e.startswith("-") for e in etas), f"the ETA is not negative: {etas}")

# 5. Files that are not decks.
fifo = ctx.path("deck.fifo")
os.mkfifo(fifo)
for path in ("/dev/zero", fifo):
    t0 = time.time()
    r = ctx.run(["check", path], timeout=20)
    ctx.expect_rc(r, 1, f"csph check {path}")
    ctx.check(time.time() - t0 < 5, f"csph check {path}: at once ({time.time() - t0:.2f} s)")


# A sanitizer build (scripts/test.sh runs these tests with it too) reserves terabytes of address
# space for its shadow memory and refuses a preloaded library: parts 6 and 8 need neither.
SANITIZED = "libasan" in subprocess.run(["ldd", ctx.csph], capture_output=True, text=True).stdout


# 6. Out of memory: 9e5 particles (about 0.6 GiB) under a 400 MiB address space.
def limit():
    resource.setrlimit(resource.RLIMIT_AS, (400 << 20, 400 << 20))


if SANITIZED:
    print("skipped: out of memory under an address-space limit (sanitizer build)")
else:
    r = subprocess.run([ctx.csph, "run", deck, "-o", ctx.path("oom"), "--threads", "1", "--set",
                        "bodies.0.spacing=0.002", "--set", "run.max_steps=2"],
                       capture_output=True, text=True, preexec_fn=limit, timeout=300,
                       cwd=ctx.work)
    ctx.expect_rc(r, 2, "out of memory")
    ctx.check("out of memory while setting up" in r.stderr and "GiB" in r.stderr and
              "bad_alloc" not in r.stderr, "the message names the phase and the estimate",
              r.stderr[-600:])

# 7. The free-space warning: 10^7 snapshots of ~1000 particles.
r = ctx.run(["run", deck, "-o", ctx.path("space"), "--threads", "1", "--set",
             "output.snapshot_every=1e-8", "--set", "run.max_steps=1"])
ctx.expect_rc(r, 0, "a run whose schedule exceeds the disk (stopped after one step)")
ctx.check("warning: the run's snapshots and checkpoints need about" in r.stderr,
          "the run warns with the estimate of its outputs", r.stderr[-600:])

# 8. SIGTERM in the restart setup: the shim raises it in the first read of the checkpoint (the
# deck read in main) or a later one (reading the particles).
it.need_h5py()
shim = os.environ.get("CSPH_FAULT_SHIM", "")
R = ctx.path("rs")
r = ctx.run(["run", deck, "-o", R, "--threads", "1"])
ctx.expect_rc(r, 0, "the run to restart")
ck = it.files(R, "checkpoints")
if not shim or not os.path.exists(shim) or SANITIZED:
    print("skipped: SIGTERM in the restart setup (no CSPH_FAULT_SHIM, or a sanitizer build)")
elif ctx.check(len(ck) >= 2, f"checkpoints to restart from: {ck}"):
    ref = ctx.path("rs_ref")
    shutil.copytree(R, ref)
    name = ck[0]

    def snapshot_of(d):
        out = {}
        for root, _, fs in os.walk(d):
            for f in fs:
                if f not in ("log.txt", "summary.json", ".csph.lock"):
                    with open(os.path.join(root, f), "rb") as fh:
                        out[os.path.relpath(os.path.join(root, f), d)] = fh.read()
        return out

    for skip in ("0", "12"):
        before = snapshot_of(R)
        with open(os.path.join(R, "log.txt")) as f:
            log_before = f.read()
        env = dict(os.environ, LD_PRELOAD=shim, CSPH_SIGNAL_READ_PATH="checkpoints/ckpt_",
                   CSPH_SIGNAL_READ_SKIP=skip)
        t0 = time.time()
        r = subprocess.run([ctx.csph, "restart", os.path.join(R, "checkpoints", name),
                            "--threads", "1"], capture_output=True, text=True, env=env,
                           timeout=60, cwd=ctx.work)
        what = f"SIGTERM in the restart setup (read {skip})"
        ctx.check(r.returncode == 3, f"{what}: exit 3 (got {r.returncode}, "
                  f"{time.time() - t0:.2f} s)", r.stderr[-800:])
        s = it.summary(R)
        msg = s.get("message", "")
        ctx.check(s["status"] == "interrupted" and "signal 15" in msg and
                  "restart setup" in msg, f"{what}: summary.json interrupted", msg)
        with open(os.path.join(R, "log.txt")) as f:
            log_after = f.read()
        ctx.check(log_after.startswith(log_before) and "restart setup" in log_after[len(
            log_before):], f"{what}: log.txt kept and the interrupt appended")
        after = snapshot_of(R)
        changed = sorted(k for k in set(before) | set(after) if before.get(k) != after.get(k))
        ctx.check(not changed, f"{what}: no other file written or changed", f"{changed}")
    # The same restart, now without a signal, against a restart never interrupted.
    for d in (R, ref):
        r = ctx.run(["restart", os.path.join(d, "checkpoints", name), "--threads", "1"])
        ctx.expect_rc(r, 0, f"restart of {os.path.basename(d)}")
    with open(os.path.join(R, "probes.csv"), "rb") as a, open(os.path.join(ref, "probes.csv"),
                                                              "rb") as b:
        ctx.check(a.read() == b.read(), "probes.csv equal to the uninterrupted restart's")
    snaps = it.files(R, "snapshots")
    ctx.check(snaps == it.files(ref, "snapshots") and snaps, "the same snapshots written")
    if snaps:
        diffs = it.h5_datasets_equal(os.path.join(R, "snapshots", snaps[-1]),
                                     os.path.join(ref, "snapshots", snaps[-1]))
        ctx.check(not diffs, "final snapshot bitwise equal to the uninterrupted restart's",
                  f"{diffs}")

# 9. SIGTERM before the lighting-time solve ends (shell_tiny with a programmed burn, the HE at
# 1.5 mm: 92 608 explosive particles; the setup up to the end of the solve takes more than 2.5 s
# on a loaded 2-core machine, the solve itself 0.2 s). The solve checks the flag at its start and
# every 65 536 heap pops, so the run stops there and names it.
L = ctx.path("lighting")
p = popen(["run", ctx.deck("shell_tiny.toml"), "-o", L, "--threads", "1",
           "--set", 'materials.he.burn="programmed"', "--set", "bodies.1.spacing=1.5",
           "--set", "run.max_steps=1"])
time.sleep(0.5)  # after the guard (installed at once), well before the solve ends
p.send_signal(signal.SIGTERM)
err = p.communicate(timeout=120)[1]
ctx.check(p.returncode == 3, f"SIGTERM before the lighting solve ends: exit 3 (got {p.returncode})",
          err[-800:])
if os.path.exists(os.path.join(L, "summary.json")):
    s = it.summary(L)
    ctx.check(s["status"] == "interrupted" and "lighting-time solve" in s.get("message", ""),
              "summary.json: interrupted during the lighting-time solve", s.get("message", ""))
    ctx.check(s["steps"] == 0, "no step taken")
else:
    ctx.fail("SIGTERM in the lighting solve: summary.json written")

sys.exit(it.finish(ctx))
