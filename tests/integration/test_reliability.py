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
"""
import os
import resource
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


# 6. Out of memory: 9e5 particles (about 0.6 GiB) under a 400 MiB address space.
def limit():
    resource.setrlimit(resource.RLIMIT_AS, (400 << 20, 400 << 20))


r = subprocess.run([ctx.csph, "run", deck, "-o", ctx.path("oom"), "--threads", "1", "--set",
                    "bodies.0.spacing=0.002", "--set", "run.max_steps=2"], capture_output=True,
                   text=True, preexec_fn=limit, timeout=300, cwd=ctx.work)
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

sys.exit(it.finish(ctx))
