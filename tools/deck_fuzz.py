#!/usr/bin/env python3
"""Mutation fuzzer of the deck grammar through `csph check` (docs/verification.md, Reliability).

Each mutant is a seed deck (tests/unit/deck_corpus/*.toml and crashers/*) with 1-4 random byte,
line, value or structure mutations; `csph check` must end with exit 0 or 1 within --timeout
seconds: never a signal, another status or a hang. Failing mutants are written to --keep (add
them to tests/unit/deck_corpus/crashers/ once fixed).

    tools/deck_fuzz.py --csph build/csph --count 100000 --seed 1 --keep /tmp/fuzz_fail
prints a progress line every 1000 mutants and a summary: count, rate, exits seen, failures.
Run it again whenever the deck grammar grows.
"""
import argparse
import os
import random
import re
import resource
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
CORPUS = os.path.join(HERE, "..", "tests", "unit", "deck_corpus")
CHARS = "[]{}=\".,#'\\\n -+_0123456789eEabxyz"
VALUES = ["-1", "0", "1e400", "nan", "-inf", "-0.0", "99999999999999999999", "\"x\"", "[]",
          "{}", "true", "[1, 2, 3]", "1979-05-27", "1e-320", "[1e-320, 0, 0]", "1e-30", "1e300",
          "\"\"", "[[1]]", "{ a = 1 }", "9223372036854775807", "-9223372036854775808"]
SETS = ["run.cfl=0.5", "bodies.0.spacing=-1", "materials.x.eos=ideal_gas", "bodies.1.shape=1",
        "probes.0.position=[0,0,0]", "run=3", "a..b=1", "boundaries.0.kind=periodic",
        "output.snapshot_times.0=2", "run.dt_max=1e-30", "run.dt_min=1", "run.t_end=1e-300",
        "bodies.0.shape.box.hi=[1e300,1,1]"]


def coarsen(data, factor):
    """Spacings times `factor`: an accepted mutant fills factor^3 fewer particles (the check of
    the shell seed at 0.5 mm fills ~10^6 in seconds; the grammar is the same at 2 mm)."""
    def scale(m):
        return m.group(1) + repr(float(m.group(2)) * factor).encode()
    return re.sub(rb"(^spacing = )([0-9.eE+-]+)", scale, data, flags=re.M)


def seeds(factor=1.0):
    out = []
    for d in (CORPUS, os.path.join(CORPUS, "crashers")):
        if not os.path.isdir(d):
            continue
        for f in sorted(os.listdir(d)):
            if f.endswith(".toml"):
                with open(os.path.join(d, f), "rb") as fh:
                    data = fh.read()
                if len(data) < 20000:  # the big crashers are replayed as they are, not mutated
                    out.append(coarsen(data, factor) if factor != 1.0 else data)
    return out


def mutate(s, rng):
    for _ in range(rng.randint(1, 4)):
        lines = s.split(b"\n")
        op = rng.randrange(11)
        i = rng.randrange(len(s) + 1)
        a, b = rng.randrange(len(lines)), rng.randrange(len(lines))
        if op == 0 and s:
            s = s[:i] + bytes([rng.randrange(256)]) + s[i + 1:]
        elif op == 1:
            s = s[:i] + rng.choice(CHARS).encode() + s[i:]
        elif op == 2:
            s = s[:i] + s[i + 1 + rng.randrange(8):]
        elif op == 3:
            lines.insert(a, lines[b])
            s = b"\n".join(lines)
        elif op == 4:
            del lines[a]
            s = b"\n".join(lines)
        elif op == 5:
            lines[a], lines[b] = lines[b], lines[a]
            s = b"\n".join(lines)
        elif op == 6:
            eq = lines[a].find(b"= ")
            if eq >= 0:
                lines[a] = lines[a][:eq + 2] + rng.choice(VALUES).encode()
                s = b"\n".join(lines)
        elif op == 7:  # deep dotted key or deep nesting
            n = rng.choice([8, 31, 33, 100, 3000])
            if rng.random() < 0.5:
                lines.insert(a, b".".join([b"k"] * n) + b" = 1")
            else:
                lines.insert(a, b"x = " + b"[" * n + b"1" + b"]" * n)
            s = b"\n".join(lines)
        elif op == 8:  # a long line
            lines.insert(a, b"# " + b"y" * rng.choice([100, 65530, 65540, 200000]))
            s = b"\n".join(lines)
        elif op == 9:  # duplicate a table header
            hdr = [l for l in lines if l.startswith(b"[")]
            if hdr:
                lines.insert(a, rng.choice(hdr))
                s = b"\n".join(lines)
        else:
            s = s[:rng.randrange(len(s) + 1)]
    return s


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--csph", required=True)
    p.add_argument("--count", type=int, default=1000)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--timeout", type=float, default=600.0,
                   help="wall seconds before a check counts as a hang (a deck of 10^6 "
                   "particles takes ~10 CPU s to fill; a niced run waits for the CPU)")
    p.add_argument("--keep", default="", help="directory for failing mutants")
    p.add_argument("--coarsen", type=float, default=4.0,
                   help="seed spacings times this (1: the corpus as it is)")
    a = p.parse_args()
    a.csph = os.path.abspath(a.csph)  # the checks run in a scratch directory
    rng = random.Random(a.seed)
    pool = seeds(a.coarsen)
    if not pool:
        sys.exit(f"no seed decks under {CORPUS}")
    exits, failures = {}, 0
    work = tempfile.mkdtemp(prefix="csph_fuzz_")
    path = os.path.join(work, "mutant.toml")
    t0 = time.time()
    env = dict(os.environ, OMP_NUM_THREADS="1")
    # SIGTERM or Ctrl-C ends the run with the summary of the mutants done so far.
    signal.signal(signal.SIGTERM, stop)
    done = 0
    try:
        for k in range(a.count):
            failures += one(k, pool, rng, a, path, work, env, exits, t0)
            done = k + 1
    except KeyboardInterrupt:
        pass
    el = time.time() - t0
    slow, slowest = STATS["slow"], STATS["slowest"]
    print(f"done: {done} mutants in {el:.0f} s ({done / max(el, 1e-9):.1f}/s), "
          f"exits {exits}, failures {failures}, {slow} over 10 CPU s (slowest {slowest:.1f})")
    return 1 if failures else 0


STATS = {"slow": 0, "slowest": 0.0}


def stop(signum, frame):
    raise KeyboardInterrupt


def one(k, pool, rng, a, path, work, env, exits, t0):
    """Mutant k through csph check; 1 if it failed (exit not 0 or 1, or a hang)."""
    text = mutate(pool[k % len(pool)], rng)
    with open(path, "wb") as f:
        f.write(text)
    cmd = [a.csph, "check", path]
    if rng.random() < 0.25:
        cmd += ["--set", rng.choice(SETS)]
    # CPU seconds, not wall: a niced fuzzer on a busy machine waits for the CPU.
    t1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t1 = t1.ru_utime + t1.ru_stime
    try:
        r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                           timeout=a.timeout, cwd=work, env=env)
        rc = r.returncode
    except subprocess.TimeoutExpired:
        rc = "hang"
    t2 = resource.getrusage(resource.RUSAGE_CHILDREN)
    dt = t2.ru_utime + t2.ru_stime - t1
    STATS["slowest"] = max(STATS["slowest"], dt)
    if dt > 10:
        STATS["slow"] += 1
    exits[rc] = exits.get(rc, 0) + 1
    failed = rc not in (0, 1)
    if failed:
        print(f"FAIL mutant {k}: exit {rc} ({' '.join(cmd[3:])})", flush=True)
        if a.keep:
            os.makedirs(a.keep, exist_ok=True)
            with open(os.path.join(a.keep, f"mutant_{a.seed}_{k}.toml"), "wb") as f:
                f.write(text)
    if (k + 1) % 1000 == 0:
        el = time.time() - t0
        print(f"{k + 1} mutants, {el:.0f} s, {(k + 1) / el:.1f}/s, exits {exits}, "
              f"{STATS['slow']} over 10 CPU s (slowest {STATS['slowest']:.1f})", flush=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
