"""csph restart checks a checkpoint as strictly as a deck: a damaged one is refused with exit 1
and a message naming the file, the dataset (or attribute, or state entry) and, for a particle,
its index and id; nothing is created. --set on a restart takes run.*, output.* and meta.* keys
only; the others (bodies, materials, ...) made the state and are refused, naming the key.
Older explosive checkpoints without reaction_time or lighting_time load with -1 (a note says
so), unless a programmed burn needs the lighting times.

Each case copies a good checkpoint of sod_tiny.toml (or shell_tiny.toml) and damages it with
h5py. Before these checks, a material id of 7 or -1 crashed (heap corruption, 134/139), NaN
time or density ran ("completed" or "internal error"), and garbage probe state was ignored.
"""
import os
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import csph_it as it  # noqa: E402

it.need_h5py()
import h5py  # noqa: E402
import numpy as np  # noqa: E402

ctx = it.Context()
out = ctx.path("out")


def good_checkpoint(deck, name, extra=()):
    d = ctx.path(name)
    r = ctx.run(["run", ctx.deck(deck), "-o", d, "--threads", "2", "--set", "run.max_steps=3"]
                + list(extra))
    ctx.expect_rc(r, 0, f"{name}: a short run for a checkpoint")
    return os.path.join(d, "checkpoints", "ckpt_000003.h5")


def refused(ck, what, phrases, sets=()):
    args = ["restart", ck, "-o", out, "--threads", "2"]
    for s in sets:
        args += ["--set", s]
    r = ctx.run(args, timeout=60)
    if ctx.expect_rc(r, 1, what):
        missing = [p for p in ["error:"] + phrases if p not in r.stderr]
        ctx.check(not missing, f"{what}: message names {phrases}",
                  f"missing {missing} in: {r.stderr.strip()[-1500:]}")
    ctx.check(not os.path.exists(out), f"{what}: nothing created")
    shutil.rmtree(out, ignore_errors=True)


def damaged(src, name, change):
    p = ctx.path(name + ".h5")
    shutil.copy(src, p)
    with h5py.File(p, "r+") as f:
        change(f)
    return p


def set_row(field, i, value):
    def change(f):
        d = f["particles"][field]
        a = d[()]
        a[i] = value
        d[...] = a
    return change


def replace(field, data):
    def change(f):
        a = data(f)
        del f["particles"][field]
        f["particles"].create_dataset(field, data=a)
    return change


ck = good_checkpoint("sod_tiny.toml", "sod")
if not ctx.check(os.path.isfile(ck), "sod: checkpoint written"):
    sys.exit(it.finish(ctx))
with h5py.File(ck, "r") as f:
    ids = f["particles"]["id"][()]
    n = len(ids)
    t_ck = float(f.attrs["time"])

per_particle = [
    ("material", 5, 7, "material id 7 is not in [0, 1)"),
    ("material", 6, -1, "material id -1 is not in [0, 1)"),
    ("density", 3, np.nan, "nan is not finite"),
    ("density", 4, -1.0, "-1 is not > 0"),
    ("mass", 9, 0.0, "0 is not > 0"),
    ("position", 0, [np.inf, 0, 0], "component 0 inf is not finite"),
    ("velocity", 2, [0, np.nan, 0], "component 1 nan is not finite"),
    ("specific_energy", 8, np.nan, "nan is not finite"),
    ("id", 11, int(ids[10]), f"id {int(ids[10])} is also particle 10's"),
]
for field, i, v, msg in per_particle:
    p = damaged(ck, f"bad_{field}_{i}", set_row(field, i, v))
    pid = int(ids[i]) if field != "id" else int(ids[10])
    refused(p, f"{field}[{i}] = {v}",
            [os.path.basename(p), f"/particles/{field}", f"particle {i} (id {pid})", msg])

attrs = [("time", np.nan, "attribute time"), ("time", -1.0, "attribute time"),
         ("time", 1e300, "not before run.t_end"), ("step", np.int64(-1), "attribute step")]
for a, v, msg in attrs:
    def change(f, a=a, v=v):
        f.attrs[a] = v
        f["state"]["scalars" if a == "time" else "integers"].attrs[a] = v
    p = damaged(ck, f"bad_{a}_{v}", change)
    refused(p, f"{a} = {v}", [os.path.basename(p), msg])


def state(group, key, v):
    def change(f):
        f["state"][group].attrs[key] = v
    return change


for name, change, msg in [
        ("probes", state("strings", "probes", "garbage"), "/state/strings/probes: probe 0 'mid'"),
        ("probes_tail", lambda f: f["state"]["strings"].attrs.__setitem__(
            "probes", f["state"]["strings"].attrs["probes"] + " 7"), "text after the state"),
        ("dt", state("scalars", "dt", 0.0), "/state/scalars/dt"),
        ("scalar_nan", state("scalars", "initial_mass", np.nan), "/state/scalars/initial_mass"),
        ("count", state("integers", "removed_count", np.int64(-3)), "/state/integers/removed_count"),
        ("names", lambda f: f["materials"]["names"].__setitem__(0, "steel"), "/materials/names"),
        ("missing", lambda f: f["particles"].__delitem__("density"), "lacks required field 'density'"),
        ("shape", replace("density", lambda f: f["particles"]["density"][1:]), "does not have"),
        ("type", replace("density", lambda f: f["particles"]["density"][()].astype(np.float32)),
         "wrong element type"),
        ("itype", replace("material", lambda f: f["particles"]["material"][()].astype(np.int64)),
         "wrong element type")]:
    p = damaged(ck, "bad_" + name, change)
    refused(p, f"damaged {name}", [os.path.basename(p), msg])

# --set on restart.
refused(ck, "--set run.t_end before the checkpoint", ["not before run.t_end"],
        sets=[f"run.t_end={t_ck / 2!r}"])
refused(ck, "--set bodies on restart", ["--set bodies.0.spacing=0.05", "'bodies.0.spacing' cannot "
        "change on restart"], sets=["bodies.0.spacing=0.05"])
refused(ck, "--set materials on restart", ["'materials.gas.library' cannot change on restart"],
        sets=["materials.gas.library=ideal_gas_1.4"])
r = ctx.run(["restart", ck, "-o", ctx.path("ok_set"), "--threads", "2", "--set",
             "output.snapshot_every=0.002", "--set", "run.t_end=" + repr(t_ck * 2),
             "--set", "run.max_steps=0"])
ctx.expect_rc(r, 0, "--set output.* and run.t_end after the checkpoint are accepted")

# Explosive checkpoints: older ones without reaction_time / lighting_time load with -1.
he = good_checkpoint("shell_tiny.toml", "shell")
if os.path.isfile(he):
    with h5py.File(he, "r") as f:
        have = [k for k in ("reaction_time", "lighting_time") if k in f["particles"]]
    ctx.check(have == ["reaction_time", "lighting_time"], "shell: both fields checkpointed", f"{have}")
    p = damaged(he, "he_old", lambda f: [f["particles"].__delitem__(k) for k in have])
    r = ctx.run(["restart", p, "-o", ctx.path("he_old_run"), "--threads", "2",
                 "--set", "run.max_steps=5"])
    ctx.expect_rc(r, 0, "older explosive checkpoint (no reaction_time, lighting_time) restarts")
    ctx.check("lacks /particles/reaction_time" in r.stderr and "starts with -1" in r.stderr,
              "the restart notes the defaulted fields", r.stderr[-1500:])
    p = damaged(he, "he_det", state("strings", "detonators", "1 2 x"))
    refused(p, "garbage detonator state", ["/state/strings/detonators", "detonator 0"])
pb = good_checkpoint("shell_tiny.toml", "shell_pb", ["--set", 'materials.he.burn="programmed"'])
if os.path.isfile(pb):
    p = damaged(pb, "pb_old", lambda f: f["particles"].__delitem__("lighting_time"))
    refused(p, "programmed-burn checkpoint without lighting_time",
            ["lacks dataset /particles/lighting_time", "programmed burn of material 'he'"])

sys.exit(it.finish(ctx))
