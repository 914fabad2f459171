"""The kept deck corpus through `csph check` (docs/verification.md, Reliability): every seed deck
of tests/unit/deck_corpus and every crasher of deck_corpus/crashers (decks that once crashed or
misled check: 30000 dotted key segments, 30000 nested arrays and tables, lines over the limit, a
denormal axis and normal, dt_max = 1e-30, NUL bytes) ends with the expected exit status within
a few seconds, and a seeded batch of mutants (tools/deck_fuzz.py) ends with exit 0 or 1: never
a signal, another status or a hang. The long run of 10^5 mutants is tools/deck_fuzz.py itself.
"""
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools"))
import csph_it as it  # noqa: E402
import deck_fuzz  # noqa: E402

ctx = it.Context()
corpus = os.path.join(HERE, "..", "unit", "deck_corpus")
env = dict(os.environ, OMP_NUM_THREADS="1")


def check(path, extra=()):
    t0 = time.time()
    try:
        r = subprocess.run([ctx.csph, "check", path, *extra], capture_output=True, text=True,
                           timeout=300, cwd=ctx.work, env=env, errors="replace")
        return r.returncode, r.stderr, time.time() - t0
    except subprocess.TimeoutExpired:
        return "hang", "", time.time() - t0


# Expected exits: full.toml (every key, for the parser) has overlapping bodies, found when the
# model is built; a denormal axis is normalised (the resolved deck must check again).
EXPECT = {"full.toml": 1, "denormal_axis.toml": 0}
t_start = time.time()
for f in sorted(os.listdir(corpus)):
    if f.endswith(".toml"):
        rc, err, dt = check(os.path.join(corpus, f))
        want = EXPECT.get(f, 0)
        ctx.check(rc == want, f"seed {f}: exit {want} ({dt:.1f} s)", f"got {rc}\n{err[-1500:]}")
crash = os.path.join(corpus, "crashers")
for f in sorted(os.listdir(crash)):
    p = os.path.join(crash, f)
    rc, err, dt = check(p)
    want = EXPECT.get(f, 1)
    first = [l for l in err.splitlines() if not l.startswith("packing")][:1]
    ctx.check(rc == want and (want == 0 or "error:" in err) and dt < 10,
              f"crasher {f}: exit {want} ({dt:.1f} s) {first[0][:150] if first else ''}",
              f"got {rc}\n{err[-1500:]}")
    if rc == 0:  # its resolved deck passes check too
        r = subprocess.run([ctx.csph, "check", p], capture_output=True, timeout=300, env=env)
        resolved = ctx.path(f"resolved_{f}")
        with open(resolved, "wb") as fh:
            fh.write(r.stdout)
        rc2, err2, _ = check(resolved)
        ctx.check(rc2 == 0, f"crasher {f}: its resolved deck checks too", err2[-800:])

import random  # noqa: E402

rng = random.Random(12)
# Not the 10^6-particle shell seed: its mutants take seconds each (the long run has it).
pool = [d for d in deck_fuzz.seeds() if b"Spherical shell" not in d[:200]]
seen = {}
path = ctx.path("mutant.toml")
for k in range(100):
    with open(path, "wb") as fh:
        fh.write(deck_fuzz.mutate(pool[k % len(pool)], rng))
    extra = ["--set", rng.choice(deck_fuzz.SETS)] if rng.random() < 0.25 else []
    rc, err, _ = check(path, extra)
    seen[rc] = seen.get(rc, 0) + 1
    if rc not in (0, 1):
        with open(path, "rb") as fh:
            ctx.fail(f"mutant {k}: exit {rc} {extra}\n{fh.read()[:2000]!r}\n{err[-1500:]}")
ctx.check(set(seen) <= {0, 1}, f"100 mutants: exits {seen}")
ctx.check(time.time() - t_start < 60, f"corpus replay took {time.time() - t_start:.1f} s")
sys.exit(it.finish(ctx))
