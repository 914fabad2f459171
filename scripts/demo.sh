#!/usr/bin/env bash
# The demo (README "Quick start"): installs what is missing, builds, runs the planar impact of a
# copper flyer on an aluminium target (decks/flyer_cu_al.toml, a few seconds on 2 cores), and
# draws its pressure and velocity profiles against the impedance-match solution.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
scripts/build.sh
rm -rf runs/demo
./build/csph run decks/flyer_cu_al.toml -o runs/demo
/usr/bin/python3 tools/plot_profiles.py runs/demo
echo
echo "demo done:"
echo "  figure:   runs/demo/figures/profiles.png"
echo "  ParaView: runs/demo/snapshots.xdmf (opens as a time series; pick an Xdmf3 reader if asked, colour by pressure)"
echo "  summary:  runs/demo/summary.json, log: runs/demo/log.txt"
