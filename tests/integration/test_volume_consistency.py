"""run.volume_consistency (E113) in whole runs.

A: a solid (solid_tiny.toml, von Mises aluminium) run with volume_consistency = 1 ends bitwise
   equal to the same run with 0: E113 leaves the materials with a strength model alone.
B: a gas (sod_tiny.toml) run with volume_consistency = 1 differs from the run with 0 (E113 acts on
   a fluid), keeps mass to round-off and energy to 1e-12 (E113 changes only densities), and a
   restart of its first checkpoint ends bitwise equal to it (the reference S_i^0 is checkpointed).
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import csph_it as it  # noqa: E402

it.need_h5py()

ctx = it.Context()


def last_snapshot(d):
    return os.path.join(d, "snapshots", it.files(d, "snapshots")[-1])


def pair(deck, name):
    out = []
    for a in ("0", "1"):
        d = ctx.path(f"{name}_{a}")
        r = ctx.run(["run", ctx.deck(deck), "-o", d, "--threads", "2",
                     "--set", f"run.volume_consistency={a}"])
        ctx.expect_rc(r, 0, f"{name}: run with volume_consistency = {a}")
        out.append(d)
    return out


s0, s1 = pair("solid_tiny.toml", "solid")
d = it.h5_datasets_equal(last_snapshot(s0), last_snapshot(s1))
ctx.check(not d, "A: a solid run is bitwise unchanged by volume_consistency = 1", "; ".join(d))

g0, g1 = pair("sod_tiny.toml", "gas")
d = it.h5_datasets_equal(last_snapshot(g0), last_snapshot(g1))
ctx.check(any(x.startswith("density") for x in d), "B: the gas's densities change with E113",
          "; ".join(d) or "identical")
c = it.summary(g1)["conservation"]
ctx.check(c["mass_relative_error"] == 0.0, "B: mass kept exactly", f"{c['mass_relative_error']}")
ctx.check(abs(c["energy_relative_error"]) <= 1e-12, "B: energy kept to 1e-12",
          f"{c['energy_relative_error']}")
ck = it.files(g1, "checkpoints")
if ctx.check(len(ck) >= 1, "B: the run wrote a checkpoint"):
    r = ctx.run(["restart", os.path.join(g1, "checkpoints", ck[0]), "-o", ctx.path("gas_restart"),
                 "--threads", "2"])
    ctx.expect_rc(r, 0, "B: restart of the first checkpoint")
    d = it.h5_datasets_equal(last_snapshot(g1), last_snapshot(ctx.path("gas_restart")))
    ctx.check(not d, "B: the restarted run ends bitwise equal", "; ".join(d))

sys.exit(it.finish(ctx))
