"""Distributed runs through the csph command (issue 11, item 5): a run at 4 ranks and restarts
across rank counts (4 -> 2, 1 -> 4) end at the serial run's state within 1e-10 (the largest
difference of density and of a velocity component over the particles, relative to the largest
value), and a runtime failure on one rank stops every rank with exit 2."""
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from csph_it import Context, finish, files, need_h5py, summary  # noqa: E402

ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMP_NUM_THREADS="1")
TOL = 1e-10


def mpirun(ctx, n, args, timeout=240):
    cmd = ["mpirun", "--oversubscribe", "-n", str(n), ctx.csph] + [str(a) for a in args]
    try:
        return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, cwd=ctx.work,
                              env=ENV)
    except subprocess.TimeoutExpired:
        ctx.fail(f"timed out (a hang?) after {timeout} s: {' '.join(cmd)}")
        raise SystemExit(finish(ctx))


def final_state(run_dir):
    import h5py
    import numpy as np
    snap = os.path.join(run_dir, "snapshots", files(run_dir, "snapshots")[-1])
    with h5py.File(snap, "r") as f:
        order = np.argsort(f["particles/id"][:])
        return (float(f.attrs["time"]), f["particles/id"][:][order],
                f["particles/density"][:][order], f["particles/velocity"][:][order])


def compare(ctx, what, ref, got):
    import numpy as np
    t0, id0, r0, v0 = ref
    t1, id1, r1, v1 = got
    if not ctx.check(t0 == t1 and np.array_equal(id0, id1), f"{what}: same time and particles",
                     f"t {t0} / {t1}, {len(id0)} / {len(id1)} particles"):
        return
    dr = np.max(np.abs(r1 - r0)) / np.max(np.abs(r0))
    dv = np.max(np.abs(v1 - v0)) / np.max(np.abs(v0))
    print(f"     {what}: density {dr:.2e}, velocity {dv:.2e}")
    ctx.check(dr <= TOL and dv <= TOL, f"{what}: within {TOL:g} of the serial run",
              f"density {dr:.3e}, velocity {dv:.3e}")


def main():
    ctx = Context()
    need_h5py()
    if shutil.which("mpirun") is None:
        print("skipped: no mpirun")
        return 77
    deck = ctx.deck("solid_tiny.toml")
    serial = ctx.path("serial")
    r = ctx.run(["run", deck, "-o", serial, "--threads", "1"])
    ctx.expect_rc(r, 0, "serial run")
    ref = final_state(serial)

    np4 = ctx.path("np4")
    r = mpirun(ctx, 4, ["run", deck, "-o", np4])
    ctx.expect_rc(r, 0, "run at 4 ranks")
    s = summary(np4)
    ctx.check(s.get("ranks") == 4 and sum(s["parallel"]["rank_particles"]) == s["particles_final"],
              "summary: 4 ranks, the per-rank counts add up to the particles")
    compare(ctx, "4 ranks", ref, final_state(np4))

    # 4 -> 2: the 4-rank run's first checkpoint, continued by 2 ranks in a copy of its directory.
    r42 = ctx.path("restart_4_to_2")
    shutil.copytree(np4, r42)
    ck = os.path.join(r42, "checkpoints", files(r42, "checkpoints")[0])
    r = mpirun(ctx, 2, ["restart", ck, "-o", r42])
    ctx.expect_rc(r, 0, "restart 4 -> 2")
    compare(ctx, "restart 4 -> 2", ref, final_state(r42))

    # 1 -> 4: the serial run's first checkpoint, continued by 4 ranks.
    r14 = ctx.path("restart_1_to_4")
    shutil.copytree(serial, r14)
    ck = os.path.join(r14, "checkpoints", files(r14, "checkpoints")[0])
    r = mpirun(ctx, 4, ["restart", ck, "-o", r14])
    ctx.expect_rc(r, 0, "restart 1 -> 4")
    compare(ctx, "restart 1 -> 4", ref, final_state(r14))

    # A non-physical state found on one rank: one message, exit 2 on every rank, no hang.
    r = mpirun(ctx, 4, ["run", ctx.deck("runaway.toml"), "-o", ctx.path("runaway")], timeout=120)
    ctx.expect_rc(r, 2, "runaway at 4 ranks")
    ctx.check(r.stderr.count("runtime failure") >= 1, "runaway at 4 ranks: the failure is named",
              r.stderr[-2000:])
    return finish(ctx)


if __name__ == "__main__":
    sys.exit(main())
