#!/usr/bin/env python3
"""Distributed-run figures of docs/performance.md (section "Distributed runs"): the shell deck at
one spacing and end time, run at each rank count and decomposition policy; prints a Markdown
table of wall time, communication share, load and count imbalance, halo size per owned
particle, and particle-steps per core-second.

    /usr/bin/python3 tools/mpi_scaling.py --csph build/csph --ranks 1,2,4,8 --spacing 2 --t-end 5

Runs with OMP_NUM_THREADS=1; more ranks than cores are oversubscribed (the figures then measure
waiting for descheduled ranks, not the code: say so where they are quoted)."""
import argparse
import json
import os
import statistics
import subprocess
import sys


def run(args, n, policy, out):
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMP_NUM_THREADS="1")
    sets = ["--set", f"model.spacing={args.spacing}", "--set", f"run.t_end={args.t_end}",
            "--set", "output.snapshot_times=[]", "--set", "output.checkpoint_every=0",
            "--set", "output.checkpoint_every_minutes=0"]
    base = [args.csph, "run", args.deck, "-o", out] + sets
    if n == 1:
        cmd = base + ["--threads", "1"]
    else:
        cmd = (["mpirun", "--oversubscribe", "-n", str(n)] + base +
               ["--set", f'parallel.decomposition="{policy}"'])
    subprocess.run(cmd, check=True, env=env, capture_output=True, text=True)
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--csph", default="build/csph")
    p.add_argument("--deck", default="decks/shell.toml")
    p.add_argument("--ranks", default="1,2,4")
    p.add_argument("--policies", default="vd3,static")
    p.add_argument("--spacing", type=float, default=2.0)
    p.add_argument("--t-end", type=float, default=5.0)
    p.add_argument("--out", default="runs/mpi_scaling")
    a = p.parse_args()
    print("| ranks | policy | particles | steps | wall s | communication % | load imbalance "
          "mean / max | count imbalance end | MPI halo / owned | particle-steps per core-s |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for n in [int(r) for r in a.ranks.split(",")]:
        for policy in (a.policies.split(",") if n > 1 else ["-"]):
            out = os.path.join(a.out, f"np{n}_{policy}")
            s = run(a, n, policy, out)
            wall = s["wall_seconds"]
            ph = s.get("phase_seconds", {})
            comm = ph.get("communication", 0.0)
            par = s.get("parallel", {})
            imb = par.get("imbalance_history", [])[1:] or [1.0]
            cimb = par.get("count_imbalance_history", [1.0])
            halo = par.get("rank_halo", [0])
            owned = par.get("rank_particles", [s["particles_final"]])
            hf = sum(halo) / max(1, sum(owned))
            rate = s["particle_steps_per_second"] / n
            print(f"| {n} | {policy} | {s['particles_initial']} | {s['steps']} | {wall:.1f} | "
                  f"{100 * comm / wall if wall else 0:.0f} | {statistics.mean(imb):.2f} / "
                  f"{max(imb):.2f} | {cimb[-1]:.2f} | {hf:.2f} | {rate:.3g} |", flush=True)


if __name__ == "__main__":
    sys.exit(main())
