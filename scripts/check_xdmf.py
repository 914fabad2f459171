#!/usr/bin/python3
"""Check a run directory's snapshots.xdmf against the HDF5 snapshots it names.

Usage: /usr/bin/python3 scripts/check_xdmf.py RUN_DIR [--xdmf NAME]

For every Uniform grid of the Temporal collection: the Time value equals the snapshot's root
attribute "time", the Polyvertex topology has n_particles elements, and every HDF DataItem names
an existing dataset (path relative to the .xdmf) whose shape, number type and precision match
its Dimensions, NumberType and Precision. Times must increase. Exit status 0 when all is well,
1 with one line per problem otherwise.
"""
import argparse
import os
import sys
import xml.etree.ElementTree as ET

import h5py


def check(run_dir, xdmf_name):
    problems = []
    xdmf_path = os.path.join(run_dir, xdmf_name)
    root = ET.parse(xdmf_path).getroot()
    if root.tag != "Xdmf" or root.get("Version") != "3.0":
        problems.append("root is not <Xdmf Version=\"3.0\">")
    coll = root.find("Domain/Grid")
    if coll is None or coll.get("GridType") != "Collection" or \
            coll.get("CollectionType") != "Temporal":
        return problems + ["no Temporal collection under Domain"]
    base = os.path.dirname(os.path.abspath(xdmf_path))
    last_time = None
    grids = coll.findall("Grid")
    for g in grids:
        where = g.get("Name", "?")
        if g.get("GridType") != "Uniform":
            problems.append(f"{where}: GridType is not Uniform")
        time_el, topo = g.find("Time"), g.find("Topology")
        if time_el is None or topo is None or g.find("Geometry/DataItem") is None:
            problems.append(f"{where}: needs Time, Topology and Geometry/DataItem")
            continue
        t = float(time_el.get("Value"))
        if last_time is not None and t <= last_time:
            problems.append(f"{where}: time {t} does not increase")
        last_time = t
        n = int(topo.get("NumberOfElements"))
        if topo.get("TopologyType") != "Polyvertex":
            problems.append(f"{where}: topology is not Polyvertex")
        if g.find("Geometry").get("GeometryType") != "XYZ":
            problems.append(f"{where}: geometry is not XYZ")
        items = [("geometry", g.find("Geometry/DataItem"))]
        items += [(a.get("Name"), a.find("DataItem")) for a in g.findall("Attribute")]
        for a in g.findall("Attribute"):
            if a.get("Center") != "Node":
                problems.append(f"{where}/{a.get('Name')}: not Node-centred")
        h5_seen = None
        for label, item in items:
            problems += check_item(base, where, label, item, n)
            h5_seen = (item.text or "").strip().split(":", 1)[0]
        if h5_seen:
            try:
                with h5py.File(os.path.join(base, h5_seen), "r") as f:
                    if f.attrs["time"] != t:
                        problems.append(f"{where}: Time {t} != file time {f.attrs['time']}")
                    if int(f.attrs["n_particles"]) != n:
                        problems.append(f"{where}: {n} elements, file has "
                                        f"{int(f.attrs['n_particles'])}")
            except (OSError, KeyError) as e:
                problems.append(f"{where}: {h5_seen}: {e}")
    if not grids:
        problems.append("the collection holds no grids")
    return problems


def check_item(base, where, label, item, n):
    if item is None:
        return [f"{where}/{label}: no DataItem"]
    if item.get("Format") != "HDF":
        return [f"{where}/{label}: Format is not HDF"]
    ref = (item.text or "").strip()
    if ":" not in ref:
        return [f"{where}/{label}: '{ref}' is not FILE:/DATASET"]
    h5_rel, dset = ref.split(":", 1)
    if os.path.isabs(h5_rel):
        return [f"{where}/{label}: absolute path {h5_rel}"]
    dims = tuple(int(d) for d in item.get("Dimensions", "").split())
    if not dims or dims[0] != n:
        return [f"{where}/{label}: Dimensions {dims} do not start with {n}"]
    try:
        with h5py.File(os.path.join(base, h5_rel), "r") as f:
            if dset not in f:
                return [f"{where}/{label}: {h5_rel} has no {dset}"]
            d = f[dset]
            out = []
            if d.shape != dims:
                out.append(f"{where}/{label}: shape {d.shape} != Dimensions {dims}")
            kind = {"Float": "f", "Int": "i"}.get(item.get("NumberType"))
            if d.dtype.kind != kind or d.dtype.itemsize != int(item.get("Precision", 0)):
                out.append(f"{where}/{label}: dtype {d.dtype} != {item.get('NumberType')}"
                           f"{item.get('Precision')}")
            return out
    except OSError as e:
        return [f"{where}/{label}: cannot open {h5_rel}: {e}"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("--xdmf", default="snapshots.xdmf")
    args = ap.parse_args()
    problems = check(args.run_dir, args.xdmf)
    for p in problems:
        print(p)
    if not problems:
        print(f"{os.path.join(args.run_dir, args.xdmf)}: OK")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
