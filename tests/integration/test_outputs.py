"""The files of a run directory (design.md section 6): summary.json with every field, the log
banner, used_deck.toml, probes.csv columns, the snapshot layout, and snapshots.xdmf naming
snapshots/snap_NNNNNN.h5 files that exist; checkpoints named ckpt_NNNNNN.h5, no temporary files.
Also: an output interval far below the time tolerance does not stall the run loop.
"""
import math
import os
import re
import sys
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import csph_it as it  # noqa: E402

it.need_h5py()
import h5py  # noqa: E402

ctx = it.Context()
deck = ctx.deck("sod_tiny.toml")
A = ctx.path("A")
r = ctx.run(["run", deck, "-o", A, "--threads", "2"])
ctx.expect_rc(r, 0, "run sod_tiny")

# summary.json
s = it.summary(A)
num = (int, float)
fields = {"csph_version": str, "git": str, "deck": str, "title": str, "status": str,
          "t_end": num, "steps": int, "particles_initial": int, "particles_final": int,
          "threads": int, "ranks": int, "wall_seconds": num, "particle_steps_per_second": num,
          "phase_seconds": dict, "conservation": dict, "memory_peak_bytes": int}
for k, ty in fields.items():
    ctx.check(k in s and isinstance(s[k], ty), f"summary.json: {k} ({ty})", f"{s.get(k)!r}")
for k in ("mass_relative_error", "momentum_abs_change", "energy_relative_error"):
    v = s.get("conservation", {}).get(k)
    ctx.check(isinstance(v, num) and math.isfinite(v) and v >= 0, f"summary.json: conservation.{k}",
              f"{v!r}")
# Health figures (E105-E106): closest pair over the local spacing, lowest e per material, the
# symmetry planes' impulse (momentum_abs_change is the rest).
hl = s.get("health", {})
cp = hl.get("closest_pair_over_spacing")
ctx.check(isinstance(cp, num) and 0 < cp < 2, "summary.json: health.closest_pair_over_spacing", f"{cp!r}")
me = hl.get("min_specific_energy", {})
ctx.check(isinstance(me, dict) and len(me) >= 1 and all(isinstance(v, num) and math.isfinite(v)
                                                        for v in me.values()),
          "summary.json: health.min_specific_energy per material", f"{me!r}")
bi = s.get("conservation", {}).get("boundary_impulse")
ctx.check(isinstance(bi, list) and len(bi) == 3 and all(isinstance(v, num) for v in bi),
          "summary.json: conservation.boundary_impulse 3-vector", f"{bi!r}")
ph = s.get("phase_seconds", {})
ctx.check(len(ph) >= 3 and all(isinstance(v, num) and v >= 0 for v in ph.values()),
          "summary.json: phase_seconds has per-phase times", f"{ph}")
ctx.check(s.get("status") == "completed" and s.get("t") == s.get("t_end") == 0.1,
          "summary.json: completed at t_end")
ctx.check(s.get("threads") == 2 and s.get("ranks") == 1, "summary.json: threads 2, ranks 1")
ctx.check(s.get("title") == "Tiny Sod slab (integration tests)", "summary.json: deck title")
ctx.check(os.path.samefile(s.get("deck", ""), deck), "summary.json: deck path")
ctx.check(s.get("steps", 0) > 0 and s.get("wall_seconds", 0) > 0 and
          s.get("particle_steps_per_second", 0) > 0 and s.get("memory_peak_bytes", 0) > 0,
          "summary.json: steps, wall time, throughput and memory are positive")

# log.txt banner and progress lines
with open(os.path.join(A, "log.txt")) as f:
    log = f.read().splitlines()
ctx.check(bool(log) and re.match(r"^csph \S+ \(git \S+\), build: \S", log[0]) is not None,
          "log.txt: banner with version, git hash and build flags", log[0] if log else "")
ctx.check(any(re.search(r"threads: 2\s+ranks: 1", l) for l in log[:5]),
          "log.txt: banner with threads and ranks")
ctx.check(any(re.match(r"step\s+\d+\s+t \S+/0.1 us\s+dt \S+ \(\w+\)\s+N \d+\s+ETA \S+\s+\S+ "
                       r"particle-steps/s", l) for l in log),
          "log.txt: progress lines (step, t/t_end, dt and limiter, N, ETA, particle-steps/s)")
ctx.check(any(l.startswith("finished: status completed") for l in log), "log.txt: final line")

# used_deck.toml is a valid deck with the same meaning
used = os.path.join(A, "used_deck.toml")
r = ctx.run(["check", used])
ctx.expect_rc(r, 0, "used_deck.toml passes csph check")

# probes.csv
with open(os.path.join(A, "probes.csv")) as f:
    rows = f.read().splitlines()
want = ("time_us,mid_velocity_x,mid_velocity_y,mid_velocity_z,mid_pressure,mid_density,"
        "left_pressure")
ctx.check(rows[0] == want, "probes.csv: time_us then one column per probe field component",
          rows[0])
vals = [[float(x) for x in row.split(",")] for row in rows[1:]]
ctx.check(all(len(v) == 7 for v in vals), "probes.csv: every row has 7 numbers")
t = [v[0] for v in vals]
ctx.check(t[0] == 0 and t[-1] == 0.1 and all(b > a for a, b in zip(t, t[1:])),
          "probes.csv: rows from t = 0 to t_end, time increasing")
ctx.check(len(t) == s["steps"] + 1, "probes.csv: 'every = 0' probe sampled at every step",
          f"{len(t)} rows, {s['steps']} steps")
ctx.check(all(math.isfinite(x) for v in vals for x in v), "probes.csv: all values finite")

# snapshots: layout and files
snaps = it.files(A, "snapshots")
ctx.check(snaps and all(re.fullmatch(r"snap_\d{6}\.h5", n) for n in snaps),
          "snapshots/ holds snap_NNNNNN.h5 files", f"{snaps}")
ctx.check([int(n[5:11]) for n in snaps] == list(range(len(snaps))),
          "snapshots are numbered 0, 1, 2, ...")
with h5py.File(os.path.join(A, "snapshots", snaps[-1]), "r") as f:
    for a in ("time", "step", "csph_version"):
        ctx.check(a in f.attrs, f"snapshot: root attribute {a}")
    p = f["particles"]
    n = p["id"].shape[0]
    ctx.check(n == s["particles_final"], "snapshot: N equals particles_final")
    ctx.check(p["id"].dtype.kind == "i" and p["id"].dtype.itemsize == 8, "snapshot: id int64")
    ctx.check(p["material"].dtype.kind == "i", "snapshot: material int")
    for k in ("position", "velocity"):
        ctx.check(p[k].shape == (n, 3), f"snapshot: {k} N x 3")
    for k in ("mass", "density", "pressure", "specific_energy", "smoothing_length",
              "sound_speed"):
        ctx.check(k in p and p[k].shape == (n,), f"snapshot: {k} N")
    ctx.check("materials" in f, "snapshot: /materials group")

ckpts = it.files(A, "checkpoints")
ctx.check(ckpts and all(re.fullmatch(r"ckpt_\d{6}\.h5", n) for n in ckpts),
          "checkpoints/ holds ckpt_NNNNNN.h5 files", f"{ckpts}")
tmp = [f for _, _, fs in os.walk(A) for f in fs
       if f.endswith(".tmp") or (f.startswith(".csph") and f != ".csph.lock")]
ctx.check(not tmp, "no temporary files left in the run directory", f"{tmp}")

# snapshots.xdmf
xd = os.path.join(A, "snapshots.xdmf")
root = ET.parse(xd).getroot()
coll = [g for g in root.iter("Grid") if g.get("GridType") == "Collection"]
ctx.check(len(coll) == 1 and coll[0].get("CollectionType") == "Temporal",
          "snapshots.xdmf: one Temporal collection")
grids = [g for g in root.iter("Grid") if g.get("GridType") == "Uniform"]
ctx.check(len(grids) == len(snaps), "snapshots.xdmf: one grid per snapshot file",
          f"{len(grids)} grids, {len(snaps)} files")
named, times = set(), []
for g in grids:
    tv = float(g.find("Time").get("Value"))
    times.append(tv)
    topo = g.find("Topology")
    ne = int(topo.get("NumberOfElements"))
    ctx.check(topo.get("TopologyType") == "Polyvertex", f"grid t={tv}: Polyvertex topology")
    ctx.check(g.find("Geometry").get("GeometryType") == "XYZ", f"grid t={tv}: XYZ geometry")
    for item in g.iter("DataItem"):
        m = re.fullmatch(r"(snapshots/snap_\d{6}\.h5):/particles/(\w+)", item.text.strip())
        if not ctx.check(m is not None, f"grid t={tv}: HDF item names snapshots/snap_NNNNNN.h5",
                         item.text):
            continue
        named.add(m.group(1))
        h5 = os.path.join(os.path.dirname(xd), m.group(1))
        if not os.path.isfile(h5):
            ctx.fail(f"grid t={tv}: {m.group(1)} exists")
            continue
        with h5py.File(h5, "r") as f:
            ds = f["particles"].get(m.group(2))
            dims = tuple(int(x) for x in item.get("Dimensions").split())
            ctx.check(ds is not None and ds.shape == dims and dims[0] == ne,
                      f"grid t={tv}: {m.group(2)} has the stated dimensions")
            ctx.check(float(f.attrs["time"]) == tv, f"grid t={tv}: file time matches")
ctx.check(named == {"snapshots/" + n for n in snaps}, "snapshots.xdmf names exactly the files")
ctx.check(times == [0.0, 0.05, 0.1], "snapshots.xdmf: times 0 (initial), 0.05, 0.1 (final)",
          f"{times}")

# An output interval below the time tolerance (1e-12 t_end) must not stall the loop.
B = ctx.path("B")
r = ctx.run(["run", deck, "-o", B, "--threads", "2", "--set", "output.snapshot_every=1e-100",
             "--set", "output.checkpoint_every=1e-100", "--set", "run.max_steps=2"], timeout=60)
ctx.expect_rc(r, 0, "tiny snapshot_every and checkpoint_every: run finishes")
ctx.check(it.summary(B).get("steps") == 2, "tiny output intervals: 2 steps")

sys.exit(it.finish(ctx))
