"""The paper's shell end to end (issue 9): decks/shell.toml run, analysed by `csph analyze` and
measured by tools/validate_shell.py (docs/validation.md).

    /usr/bin/python3 tests/verification/verify.py --csph build/csph --case shell --out build/verification/shell
    /usr/bin/python3 tests/verification/verify.py --csph build/csph --case shell_1mm --out build/verification/shell_1mm

shell      quarter model at 2 mm (the demo's resolution) to 16 us, past the detonation's arrival at
           the rear pole. Criteria: the detonation (programmed burn with Eq. 5, mid-radius of the
           explosive, from the particles' reaction times) reaches the equator and the rear pole
           within 2 % of the shortest path through the explosive over D_CJ (docs/explosive.md:
           the lighting sweep is within 0.7 % at 1 mm, the arrival criterion adds the burn ramp);
           the failure front in B4C runs ahead of the detonation front through the early stage
           (shell-paper Sec. IV A, Fig. 4(b)) at every snapshot from 3 to 10 us; the relaxed packing's
           interface layers within 0.1 spacing of dx/2 (E84); conservation with removal booked.
shell_1mm  label long: the same at 1 mm to 40 us, with the observations of tools/validate_shell.py
           reported (INFO) for docs/validation.md.

Both cases also compare their observations with the record that docs/validation.md was written
from (docs/records/shell_{2mm,1mm}.json, written by `validate_shell.py RUN --json`): the 2 mm
case compares what a 16 us run has (arrivals, failure fronts to 12 us, the rear-pole loading),
the 1 mm case every number. A deviation beyond RECORD_TOL means that docs/validation.md no
longer describes main: re-measure it with its commands and rewrite the record.
"""
import json
import math
import os
import subprocess
import sys

from verify import DECKS, ROOT, run_csph

ARRIVAL_TOL = 0.02
RECORDS = os.path.join(ROOT, "docs", "records")
# Agreement with the record, by the unit in the key's name: the snapshots are 1 us apart, the
# angular bins 0.5 deg, and a record re-measured on another thread count agrees to the printed digits.
RECORD_TOL = {"_us": ("abs", 0.05), "_deg": ("abs", 1.0), "_mm": ("abs", 0.1),
              "_GPa": ("rel", 0.03), "p10_p50_p90": ("abs", 0.02)}
# What a run to 16 us (the CI case) measures; the rest needs the run to 40 us.
EARLY_KEYS = ("arrival_equator_us", "geodesic_equator_us", "arrival_rear_pole_us",
              "geodesic_rear_pole_us", "failure_vs_detonation_front", "b4c_rear_pole_loaded_us",
              "arrival_rear_minus_170_us")


def analyse(rep, csph, rdir):
    subprocess.run([csph, "analyze", rdir, "--no-plot"], check=True, stdout=subprocess.DEVNULL)
    sys.path.insert(0, os.path.join(ROOT, "tools"))
    import validate_shell
    return validate_shell.observations(validate_shell.Run(rdir))


def shell_case(rep, csph, out, threads, spacing, t_end, name):
    deck = os.path.join(DECKS, "shell.toml")
    sets = [f"model.spacing={spacing}", f"run.t_end={t_end}",
            "packing.cache_dir=\"" + os.path.join(out, "packings") + "\""]
    rdir, summ = run_csph(rep, csph, deck, out, name, sets=sets, threads=threads)
    # Mass and energy with the removed particles booked (E91, E92). The mass is the sum of ~10^4
    # removed and remaining particles in different orders: round-off of order n eps, not the
    # 1e-14 of the cases without removal.
    c = summ["conservation"]
    n = summ["particles_initial"]
    rep.check(f"{name}: mass relative error", c["mass_relative_error"], 0.0,
              f"<= n eps = {n * 1.1e-16:.2g}", abs(c["mass_relative_error"]) <= n * 1.1e-16)
    rep.check(f"{name}: energy relative error", c["energy_relative_error"], 0.0, "<= 1e-3",
              abs(c["energy_relative_error"]) <= 1e-3)
    for b in summ.get("packing", []):
        if b.get("interface_layer_particles", 0) > 0:
            v = b["interface_layer_rms_spacings"]
            rep.check(f"{b['material']}: interface layer rms offset from dx/2 (spacings, E84)", v,
                      0.0, "<= 0.1", v <= 0.1)
    # Run health (E105): reported, not judged. The lead's particles crowd in the convergence
    # (docs/validation.md; the known failure pb_implosion has the cause in a case with an answer).
    h = summ.get("health", {})
    rep.info(f"{name}: closest pair / local spacing (summary.json health)",
             h.get("closest_pair_over_spacing", float("nan")), 0.5, "the taylor_bar criterion; not one here")
    for mat, e in sorted(h.get("min_specific_energy", {}).items()):
        rep.info(f"{name}: lowest specific energy of {mat} (MJ/kg)", e)
    o = analyse(rep, csph, rdir)
    for where in ("equator", "rear_pole"):
        rep.rel(f"detonation arrival at the {where.replace('_', ' ')} (us) vs geodesic / D_CJ",
                o[f"arrival_{where}_us"], o[f"geodesic_{where}_us"], ARRIVAL_TOL)
    ahead = [(t, f, d) for t, f, d in o["failure_vs_detonation_front"] if 3.0 <= t <= 10.0]
    ok = bool(ahead) and all(f > d for t, f, d in ahead)
    worst = min((f - d for t, f, d in ahead), default=float("nan"))
    rep.check("B4C failure front ahead of the detonation front, 3-10 us: least lead (deg)", worst,
              0.0, "> 0 at every snapshot", ok)
    return o


def record_tolerance(path):
    """(kind, tolerance) for one number of a record, from its path ("radii.32.4.b4c_mean")."""
    if path.startswith("failure_vs_detonation_front"):   # rows (t us, failure deg, detonation deg)
        return RECORD_TOL["_us"] if path.endswith("[0]") else RECORD_TOL["_deg"]
    leaf = path.rsplit(".", 1)[-1].split("[")[0]
    if path.startswith("radii.") and leaf != "time_us":   # the boundary radii, mm
        return RECORD_TOL["_mm"]
    for unit, tol in RECORD_TOL.items():
        if leaf.endswith(unit) or unit + "_" in leaf:   # "..._deg" or "..._deg_at_..."
            return tol
    raise KeyError(f"no record tolerance for {path}")


def record_deviations(o, rec, path=""):
    """(path, measured, recorded, deviation in tolerances) for every number of the record rec.

    A nan in the record (nothing observed) must be nan in the run too; a number the run lacks
    counts as an infinite deviation."""
    if isinstance(rec, dict):
        o = o if isinstance(o, dict) else {}
        return [row for k, r in rec.items()
                for row in record_deviations(o.get(k), r, f"{path}.{k}" if path else k)]
    if isinstance(rec, (list, tuple)):
        o = o if isinstance(o, (list, tuple)) else []
        return [row for i, r in enumerate(rec)
                for row in record_deviations(o[i] if i < len(o) else None, r, f"{path}[{i}]")]
    kind, tol = record_tolerance(path)
    if not isinstance(o, (int, float)):
        dev = math.inf
    elif math.isnan(rec) or math.isnan(o):
        dev = 0.0 if math.isnan(rec) and math.isnan(o) else math.inf
    else:
        dev = abs(o - rec) / (tol if kind == "abs" else tol * abs(rec))
    return [(path, o, rec, dev)]


def check_record(rep, o, name, keys=None):
    """Compare the observations o with docs/records/NAME.json (the keys given, or all).

    The records describe the run defaults: with other settings (CSPH_VERIFY_SETS, the scheme
    table) there is nothing to compare."""
    if os.environ.get("CSPH_VERIFY_SETS"):
        rep.info(f"{name}: not compared with docs/records/{name}.json (CSPH_VERIFY_SETS given)", 0.0)
        return
    with open(os.path.join(RECORDS, f"{name}.json")) as f:
        rec = next(iter(json.load(f).values()))
    rows = record_deviations({k: o.get(k) for k in keys or rec}, {k: rec[k] for k in keys or rec})
    for path, m, r, dev in rows:
        if dev > 1.0:
            rep.info(f"{name} record: {path} moved", m if isinstance(m, (int, float)) else math.nan,
                     r, f"{dev:.3g} tolerances")
    path, _, _, worst = max(rows, key=lambda row: row[3])
    rep.check(f"{name}: observations as in docs/records/{name}.json (largest deviation in "
              f"tolerances, at {path})", worst, 0.0, "<= 1 (else re-measure docs/validation.md)",
              worst <= 1.0)


def case_shell(rep, csph, out, threads):
    # The record's front rows end at 12 us; record_deviations compares the record's rows only.
    check_record(rep, shell_case(rep, csph, out, threads, 2.0, 16.0, "shell_2mm"), "shell_2mm",
                 EARLY_KEYS)


def case_shell_1mm(rep, csph, out, threads):
    o = shell_case(rep, csph, out, threads, 1.0, 40.0, "shell_1mm")
    for k, v in o.items():
        if isinstance(v, float):
            rep.info(k, v)
    with open(os.path.join(out, "observations.json"), "w") as f:
        json.dump(o, f, indent=1)
    check_record(rep, o, "shell_1mm")


CASES = {"shell": case_shell, "shell_1mm": case_shell_1mm}
