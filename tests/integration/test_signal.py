"""SIGINT and SIGTERM write a checkpoint and exit with status 3, summary.json status
"interrupted" (design.md section 4); the checkpoint restarts the run to completion.

The run is sod_tiny.toml made longer (t_end = 1 us, no scheduled checkpoints). The signal is sent
once the run has written its first progress line, so it arrives inside the step loop.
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
deck = ctx.deck("sod_tiny.toml")
LONG = ["--threads", "2", "--set", "run.t_end=1.0", "--set", "output.checkpoint_every=0",
        "--set", "output.progress_every_seconds=0.05"]


def interrupt(run_dir, sig):
    """Starts a run, sends `sig` once it is stepping; returns (exit status, stderr)."""
    err = open(run_dir + ".stderr", "w+")
    p = subprocess.Popen([ctx.csph, "run", deck, "-o", run_dir] + LONG,
                         stdout=subprocess.DEVNULL, stderr=err, cwd=ctx.work)
    log = os.path.join(run_dir, "log.txt")
    deadline = time.time() + 60
    while time.time() < deadline and p.poll() is None:
        if os.path.exists(log):
            with open(log) as f:
                if "\nstep " in f.read():
                    break
        time.sleep(0.02)
    if p.poll() is None:
        p.send_signal(sig)
    try:
        rc = p.wait(timeout=120)
    except subprocess.TimeoutExpired:
        p.kill()
        rc = None
    err.seek(0)
    return rc, err.read()


for sig, name in ((signal.SIGINT, "SIGINT"), (signal.SIGTERM, "SIGTERM")):
    d = ctx.path(name)
    rc, err = interrupt(d, sig)
    if not ctx.check(rc == 3, f"{name}: exit status 3", f"got {rc}\n{err[-2000:]}"):
        if rc == 0:
            print("     the run finished before the signal: make it longer")
        continue
    s = it.summary(d)
    ctx.check(s["status"] == "interrupted", f"{name}: summary status interrupted")
    ctx.check(f"signal {int(sig)}" in s.get("message", ""), f"{name}: message names the signal",
              s.get("message", ""))
    ctx.check(0 < s["t"] < s["t_end"], f"{name}: stopped mid-run (t = {s['t']})")
    ck = it.files(d, "checkpoints")
    ctx.check(len(ck) == 1, f"{name}: exactly one checkpoint written", f"{ck}")
    leftovers = [f for r, _, fs in os.walk(d) for f in fs if f.endswith(".tmp")]
    ctx.check(not leftovers, f"{name}: no temporary files left", f"{leftovers}")
    if ck:
        p = os.path.join(d, "checkpoints", ck[0])
        ctx.check(p in s.get("message", ""), f"{name}: message names the checkpoint")
        with h5py.File(p, "r") as f:
            ctx.check(f.attrs["csph_file"] == "checkpoint" and int(f.attrs["step"]) == s["steps"],
                      f"{name}: checkpoint holds the step the run stopped at")

# Continue the SIGINT run in place to the end.
d = ctx.path("SIGINT")
ck = it.files(d, "checkpoints")
if ck:
    t_stop = it.summary(d)["t"]
    r = ctx.run(["restart", os.path.join(d, "checkpoints", ck[0]), "--threads", "2"], timeout=300)
    ctx.expect_rc(r, 0, "restart of the interrupted run")
    s = it.summary(d)
    ctx.check(s["status"] == "completed" and s["t"] == s["t_end"], "restarted run completed")
    with open(os.path.join(d, "probes.csv")) as f:
        times = [float(l.split(",")[0]) for l in f.read().splitlines()[1:]]
    ctx.check(all(b > a for a, b in zip(times, times[1:])),
              "probes.csv times strictly increasing across the restart")
    ctx.check(any(t <= t_stop for t in times) and times[-1] == s["t_end"],
              "probes.csv spans the whole run")
    import xml.etree.ElementTree as ET
    root = ET.parse(os.path.join(d, "snapshots.xdmf")).getroot()
    grids = [g for g in root.iter("Grid") if g.get("GridType") == "Uniform"]
    tv = [float(g.find("Time").get("Value")) for g in grids]
    ctx.check(tv == sorted(set(tv)) and tv[0] == 0.0 and tv[-1] == s["t_end"],
              "snapshots.xdmf: one grid per snapshot time from 0 to t_end", f"{tv}")

sys.exit(it.finish(ctx))
