"""Output write failures end a run with exit status 2, a message naming the file and the
operating system's cause, the last good checkpoint kept and no temporary file left; never a
signal (HDF5's exit handler once crashed on the half-closed file: exit 139).

EFBIG (everywhere): a file-size limit (RLIMIT_FSIZE, as `ulimit -f`) between the snapshot and
the checkpoint size, SIGXFSZ left at its default (csph ignores it, so that the write fails):
  F: a fresh run fails at its first checkpoint ("no checkpoint written");
  R: a restart fails at its first checkpoint and names the checkpoint it started from as the last
     good one, which is left byte for byte as it was and restarts to completion without the limit.
EIO (fault injection by LD_PRELOAD of fault_shim.cpp; skipped in a sanitizer build):
  E: a restart whose checkpoint writes fail: as R;
  Y: a snapshot whose fsync fails: exit 2, the file is not renamed into place.
ENOSPC (only where a tmpfs can be mounted, i.e. as root; skipped otherwise): a tiny tmpfs as the
run directory:
  S: 64 kB: the initial snapshot does not fit;
  T: room for the initial snapshot but not a checkpoint, SIGTERM while stepping: the interrupt's
     checkpoint fails, exit 2 naming the signal.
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

it.need_h5py()

ctx = it.Context()
deck = ctx.deck("sod_tiny.toml")


def run_limited(args, fsize=None, timeout=120):
    def limit():
        if fsize is not None:
            resource.setrlimit(resource.RLIMIT_FSIZE, (fsize, fsize))
    return subprocess.run([ctx.csph] + args, capture_output=True, text=True, timeout=timeout,
                          cwd=ctx.work, preexec_fn=limit)


def no_tmp(d, label):
    left = [f for _, _, fs in os.walk(d) for f in fs if f.endswith(".tmp")]
    ctx.check(not left, f"{label}: no temporary file left", f"{left}")


def failed_cleanly(r, d, label, cause):
    ctx.check(r.returncode == 2, f"{label}: exit status 2 (not a signal)",
              f"got {r.returncode}\n{r.stderr[-2000:]}")
    ctx.check(cause in r.stderr and "runtime failure" in r.stderr,
              f"{label}: stderr names the cause '{cause}'", r.stderr[-2000:])
    no_tmp(d, label)


# The reference run: file sizes and a mid-run checkpoint.
A = ctx.path("A")
r = ctx.run(["run", deck, "-o", A, "--threads", "2"])
ctx.expect_rc(r, 0, "A: reference run")
ckpts = it.files(A, "checkpoints")
if not ctx.check(len(ckpts) >= 2, "A: checkpoints written", f"{ckpts}"):
    sys.exit(it.finish(ctx))
snap_size = os.path.getsize(os.path.join(A, "snapshots", "snap_000000.h5"))
ck_size = os.path.getsize(os.path.join(A, "checkpoints", ckpts[0]))
ctx.check(snap_size < ck_size, f"snapshot {snap_size} B smaller than checkpoint {ck_size} B")
limit = (snap_size + ck_size) // 2

# F: a fresh run under the file-size limit.
F = ctx.path("F")
r = run_limited(["run", deck, "-o", F, "--threads", "2"], fsize=limit)
failed_cleanly(r, F, "F (EFBIG)", "File too large")
ctx.check("no checkpoint written" in r.stderr, "F: says that no checkpoint was written")
ctx.check(it.files(F, "snapshots") == ["snap_000000.h5"] and it.files(F, "checkpoints") == [],
          "F: the snapshots that fit are written, no partial checkpoint",
          f"{it.files(F, 'snapshots')} {it.files(F, 'checkpoints')}")
if os.path.isfile(os.path.join(F, "summary.json")):
    s = it.summary(F)
    ctx.check(s["status"] == "failed" and "File too large" in s.get("message", ""),
              "F: summary status failed with the cause")

# R: a restart under the limit keeps the checkpoint it started from.
R = ctx.path("R")
os.makedirs(os.path.join(R, "checkpoints"))
ck = os.path.join(R, "checkpoints", ckpts[0])
shutil.copy(os.path.join(A, "checkpoints", ckpts[0]), ck)
with open(ck, "rb") as f:
    before = f.read()
r = run_limited(["restart", ck, "--threads", "2"], fsize=limit)
failed_cleanly(r, R, "R (EFBIG on restart)", "File too large")
ctx.check(f"last checkpoint: {ck}" in r.stderr, "R: names the checkpoint it started from",
          r.stderr[-1000:])
with open(ck, "rb") as f:
    ctx.check(f.read() == before, "R: that checkpoint is unchanged")
ctx.check(it.files(R, "checkpoints") == [ckpts[0]], "R: no other checkpoint file",
          f"{it.files(R, 'checkpoints')}")
r = ctx.run(["restart", ck, "--threads", "2"])
ctx.expect_rc(r, 0, "R: the kept checkpoint restarts to completion without the limit")
last = it.files(A, "snapshots")[-1]
d = it.h5_datasets_equal(os.path.join(A, "snapshots", last), os.path.join(R, "snapshots", last))
ctx.check(not d, f"R: its {last} equals the reference run's", "; ".join(d))

# EIO (fault injection, tests/integration/fault_shim.cpp via LD_PRELOAD): every write to a new
# checkpoint fails (E), or only the sync of the first snapshot (Y: a write error the kernel
# reports late).
shim = os.environ.get("CSPH_FAULT_SHIM", "")
if not os.path.isfile(shim):
    print("skipped: EIO checks (CSPH_FAULT_SHIM is not built)")
else:
    def run_faulty(args, **env):
        e = dict(os.environ, LD_PRELOAD=shim, **env)
        return subprocess.run([ctx.csph] + args, capture_output=True, text=True, timeout=120,
                              cwd=ctx.work, env=e)
    E = ctx.path("E")
    os.makedirs(os.path.join(E, "checkpoints"))
    ck_e = os.path.join(E, "checkpoints", ckpts[0])
    shutil.copy(os.path.join(A, "checkpoints", ckpts[0]), ck_e)
    r = run_faulty(["restart", ck_e, "--threads", "2"], CSPH_FAULT_PATH=E + "/checkpoints/ckpt_")
    if "does not come first" in r.stderr:  # a sanitizer build: ASan refuses a preloaded library
        print("skipped: EIO checks (sanitizer build)")
    else:
        failed_cleanly(r, E, "E (EIO on a checkpoint)", "Input/output error")
        ctx.check(f"last checkpoint: {ck_e}" in r.stderr, "E: names the checkpoint it started from")
        with open(ck_e, "rb") as f:
            ctx.check(f.read() == before, "E: that checkpoint is unchanged")
        ctx.check(len(it.files(E, "snapshots")) >= 1, "E: the snapshots before the failure written")
        Y = ctx.path("Y")
        r = run_faulty(["run", deck, "-o", Y, "--threads", "2"], CSPH_FAULT_PATH=Y + "/snapshots/",
                       CSPH_FAULT_SYNC_ONLY="1")
        failed_cleanly(r, Y, "Y (EIO on fsync)", "cannot sync to disk (Input/output error)")
        ctx.check(it.files(Y, "snapshots") == [], "Y: the unsynced snapshot is not renamed into place",
                  f"{it.files(Y, 'snapshots')}")

# ENOSPC on a tmpfs, where this process may mount one.
M = ctx.path("tmpfs")
os.makedirs(M)


def mount(size):
    subprocess.run(["umount", M], capture_output=True)
    return subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", M],
                          capture_output=True).returncode == 0


if os.geteuid() != 0 or not mount("64k"):
    print("skipped: ENOSPC checks (cannot mount a tmpfs here: needs root)")
else:
    try:
        S = os.path.join(M, "S")
        r = run_limited(["run", deck, "-o", S, "--threads", "2"])
        failed_cleanly(r, S, "S (ENOSPC, 64 kB)", "No space left on device")
        ctx.check("snap_000000.h5" in r.stderr, "S: names the snapshot", r.stderr[-1000:])

        page = 4096
        small = 16 * page  # log, deck, probes, XDMF, summary
        size = (snap_size + page - 1) // page * page + small + ck_size // 4
        if ctx.check(size - snap_size - small < ck_size, "T: the tmpfs cannot hold a checkpoint") \
                and mount(str(size)):
            T = os.path.join(M, "T")
            p = subprocess.Popen([ctx.csph, "run", deck, "-o", T, "--threads", "2",
                                  "--set", "run.t_end=1.0", "--set", "output.checkpoint_every=0",
                                  "--set", "output.snapshot_times=[]",
                                  "--set", "output.progress_every_seconds=0.05"],
                                 stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                                 cwd=ctx.work)
            log = os.path.join(T, "log.txt")
            deadline = time.time() + 60
            while time.time() < deadline and p.poll() is None:
                if os.path.exists(log) and "\nstep " in open(log).read():
                    break
                time.sleep(0.02)
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
            _, err = p.communicate(timeout=120)
            ctx.check(p.returncode in (2, 3), "T (SIGTERM on a full disk): exit status 2 or 3",
                      f"got {p.returncode}\n{err[-2000:]}")
            if p.returncode == 2:
                ctx.check("No space left on device" in err and "after signal 15" in err,
                          "T: stderr names the cause and the signal", err[-2000:])
            no_tmp(T, "T")
    finally:
        subprocess.run(["umount", M], capture_output=True)

sys.exit(it.finish(ctx))
