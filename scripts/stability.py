#!/usr/bin/env python3
"""How stable a run's parts are over the cycle (issue 19's figures), from its output folder.

Usage: scripts/stability.py OUTDIR [--json]

Prints: phases, median pieces per phase, tracked ids and their ratio to that median, ids present
in every phase and the share of the surface (mean over phases) their regions cover, events per
phase transition (the closing one included), non-disk pieces, pieces without a region (id -1)
and the smallest sheet and piece in scaffold.json as a share of the medial axis's area.
Standard library only (no numpy), so that it runs wherever the CLI does.
"""
import csv
import json
import os
import statistics
import sys


def figures(outdir):
    rows = list(csv.DictReader(open(os.path.join(outdir, "pieces.csv"))))
    phases = sorted({int(r["phase"]) for r in rows})
    per_phase = {p: [r for r in rows if int(r["phase"]) == p] for p in phases}
    ids = {int(r["id"]) for r in rows if int(r["id"]) >= 0}
    in_all = {i for i in ids if all(any(int(r["id"]) == i for r in per_phase[p]) for p in phases)}
    shares = []
    for p in phases:
        total = sum(float(r["surface_area_mm2"]) for r in per_phase[p])
        kept = sum(float(r["surface_area_mm2"]) for r in per_phase[p] if int(r["id"]) in in_all)
        shares.append(kept / total if total > 0 else 0)
    tracking = json.load(open(os.path.join(outdir, "tracking.json")))
    events = tracking["events"]
    transitions = len(phases)  # consecutive ones plus the closing one
    non_disk = 0
    min_sheet = min_piece = 1.0
    for p in phases:
        d = os.path.join(outdir, "phase_%03d" % p)
        rep = json.load(open(os.path.join(d, "report.json")))
        non_disk += rep["partition"]["non_disk_pieces"]
        sc = json.load(open(os.path.join(d, "scaffold.json")))
        total = sum(s["area_mm2"] for s in sc["sheets"])
        min_sheet = min([min_sheet] + [s["area_mm2"] / total for s in sc["sheets"]])
        min_piece = min([min_piece] + [q["area_mm2"] / total for q in sc["pieces"]])
    median = statistics.median(len(per_phase[p]) for p in phases)
    return {
        "phases": len(phases),
        "median_pieces": median,
        "tracked_ids": len(ids),
        "ids_per_median_piece": len(ids) / median,
        "ids_in_every_phase": len(in_all),
        "surface_share_in_every_phase": statistics.mean(shares),
        "events": len(events),
        "events_per_transition": len(events) / transitions,
        "non_disk_pieces": non_disk,
        "pieces_without_region": sum(1 for r in rows if int(r["id"]) < 0),
        "smallest_sheet_share": min_sheet,
        "smallest_piece_share": min_piece,
    }


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    f = figures(sys.argv[1])
    if "--json" in sys.argv:
        print(json.dumps(f, indent=1))
    else:
        for k, v in f.items():
            print("%-30s %s" % (k, ("%.3f" % v) if isinstance(v, float) else v))
