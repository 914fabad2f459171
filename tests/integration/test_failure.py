"""A non-physical state (NaN or negative density) stops the run with exit status 2, a diagnostic
naming the particle id, material, position and state, the last checkpoint kept and summary.json
status "failed" (design.md section 4).

decks/runaway.toml (see its header) writes a checkpoint after step 1 and goes to negative density
in step 2. Restarting that checkpoint fails the same way, and names it as the last checkpoint.
"""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import csph_it as it  # noqa: E402

it.need_h5py()
import h5py  # noqa: E402

ctx = it.Context()
deck = ctx.deck("runaway.toml")
DIAG = re.compile(r"non-physical state at t = \S+ us, step (\d+): particle id (\d+) "
                  r"\(material 'gas'\) at \[[^\]]+\] mm: density (\S+) g/cm\^3, specific energy "
                  r"\S+ MJ/kg, pressure \S+ GPa, velocity \[[^\]]+\] km/s")


def check_failed(run_dir, r, label, ckpt):
    ctx.expect_rc(r, 2, f"{label}: runtime failure")
    m = DIAG.search(r.stderr)
    if not ctx.check(m is not None, f"{label}: stderr names particle id, material, position, state",
                     r.stderr[-2000:]):
        return None
    rho = float(m.group(3))
    ctx.check(not (rho > 0), f"{label}: the reported density is NaN or negative ({rho})")
    ctx.check(ckpt in r.stderr, f"{label}: stderr names the last checkpoint", r.stderr[-2000:])
    s = it.summary(run_dir)
    ctx.check(s["status"] == "failed", f"{label}: summary status failed")
    ctx.check(m.group(0) in s.get("message", "") and ckpt in s.get("message", ""),
              f"{label}: summary message holds the diagnostic and the checkpoint")
    with open(os.path.join(run_dir, "log.txt")) as f:
        ctx.check(m.group(0) in f.read(), f"{label}: log.txt holds the diagnostic")
    ctx.check(os.path.isfile(ckpt), f"{label}: the last checkpoint is kept")
    return m.group(0)


A = ctx.path("A")
ck = os.path.join(A, "checkpoints", "ckpt_000001.h5")
r = ctx.run(["run", deck, "-o", A, "--threads", "2"])
diag_a = check_failed(A, r, "run", ck)
ctx.check(it.summary(A)["steps"] == 2, "run: failed in step 2, after the step-1 checkpoint")
if os.path.isfile(ck):
    with h5py.File(ck, "r") as f:
        rho = f["particles"]["density"][()]
        ctx.check(f.attrs["csph_file"] == "checkpoint" and (rho > 0).all(),
                  "the kept checkpoint is a healthy state")
    B = ctx.path("B")
    r = ctx.run(["restart", ck, "-o", B, "--threads", "2"])
    diag_b = check_failed(B, r, "restart", ck)
    ctx.check(diag_a is not None and diag_a == diag_b,
              "restart fails with the same diagnostic (deterministic)")

# A state that is non-physical before the first step (an energy source so large that e = inf)
# still gets a run directory: log, summary "failed" with the diagnostic, and the initial snapshot.
with open(deck) as f:
    text = f.read()
bad = ctx.path("start.toml")
with open(bad, "w") as f:
    f.write(text + "\n[[energy_sources]]\nposition = [0.06, 0.06, 0.06]\nradius = 0.03\n"
            "energy = 1e308\n")
C = ctx.path("C")
r = ctx.run(["run", bad, "-o", C, "--threads", "2"])
ctx.expect_rc(r, 2, "failure at start: runtime failure")
ctx.check("step 0" in r.stderr and "specific energy inf" in r.stderr,
          "failure at start: stderr names the state at step 0", r.stderr[-2000:])
if ctx.check(os.path.isfile(os.path.join(C, "summary.json")), "failure at start: summary.json written"):
    s = it.summary(C)
    ctx.check(s["status"] == "failed" and "non-physical state" in s.get("message", ""),
              "failure at start: summary status failed with the diagnostic")
ctx.check(os.path.isfile(os.path.join(C, "snapshots", "snap_000000.h5")),
          "failure at start: the initial state is kept as a snapshot")

# A runaway to a huge but finite position (a near-vacuum body in a box that is periodic in y and
# z): exit 2 naming the particle before the next rebuild, at once (the periodic wrap of a huge
# coordinate once looped for ever, and the cell grid of such a box cannot be allocated).
sod = ctx.deck("sod_tiny.toml")
D = ctx.path("D")
r = ctx.run(["run", sod, "-o", D, "--threads", "1", "--set", "bodies.0.density=1e-30",
             "--set", "bodies.0.pressure=1e3"], timeout=60)
ctx.expect_rc(r, 2, "runaway position: runtime failure")
# The time-step floor (E140) may see the near-vacuum particle's vote first: also a stop that names
# the particle.
ctx.check(re.search(r"(position out of range|non-physical state|below run\.dt_min = \S+ us "
                    r"\(limiter \w+, E140\)) at t = .*particle id \d+", r.stderr)
          is not None, "runaway position: the message names the particle", r.stderr[-2000:])

sys.exit(it.finish(ctx))
