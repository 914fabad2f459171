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
                           timeout=20, cwd=ctx.work, env=env, errors="replace")
        return r.returncode, r.stderr, time.time() - t0
    except subprocess.TimeoutExpired:
        return "hang", "", time.time() - t0


t_start = time.time()
for f in sorted(os.listdir(corpus)):
    if f.endswith(".toml"):
        rc, err, dt = check(os.path.join(corpus, f))
        ctx.check(rc == 0, f"seed {f}: exit 0 ({dt:.1f} s)", f"got {rc}\n{err[-1500:]}")
crash = os.path.join(corpus, "crashers")
for f in sorted(os.listdir(crash)):
    rc, err, dt = check(os.path.join(crash, f))
    first = err.strip().splitlines()[0][:160] if err.strip() else ""
    ctx.check(rc == 1 and "error:" in err and dt < 10,
              f"crasher {f}: exit 1 with an error ({dt:.1f} s): {first}", f"got {rc}\n{err[-1500:]}")

import random  # noqa: E402

rng = random.Random(12)
pool = deck_fuzz.seeds()
seen = {}
path = ctx.path("mutant.toml")
for k in range(150):
    with open(path, "wb") as fh:
        fh.write(deck_fuzz.mutate(pool[k % len(pool)], rng))
    extra = ["--set", rng.choice(deck_fuzz.SETS)] if rng.random() < 0.25 else []
    rc, err, _ = check(path, extra)
    seen[rc] = seen.get(rc, 0) + 1
    if rc not in (0, 1):
        with open(path, "rb") as fh:
            ctx.fail(f"mutant {k}: exit {rc} {extra}\n{fh.read()[:2000]!r}\n{err[-1500:]}")
ctx.check(set(seen) <= {0, 1}, f"150 mutants: exits {seen}")
ctx.check(time.time() - t_start < 60, f"corpus replay took {time.time() - t_start:.1f} s")
sys.exit(it.finish(ctx))
