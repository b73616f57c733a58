"""The example heart from Python: run the cycle, print its cycle figures, plot its volume curve.

    PYTHONPATH=build/python /usr/bin/python3 examples/python_volume_curve.py [INPUT...] [-o PNG]

INPUT defaults to the bundled heart's label volumes (25 phases, about a minute on 2 cores);
the figure goes to volume_curve.png. Each step is one call of the rvmedial module.
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt

import rvmedial

HERE = os.path.dirname(os.path.abspath(__file__))

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("inputs", nargs="*",
                    default=[os.path.join(HERE, "biv-me-patient1", "labels_0p39x0p39x5mm")])
parser.add_argument("-o", "--output", default="volume_curve.png")
args = parser.parse_args()

# 1. The whole cycle: every phase through every stage, tracked (outputs in a temporary
#    folder; give output_dir= to keep them). Frames 32 ms apart.
run = rvmedial.run(args.inputs, frame_time=32, report=False,
                   progress=lambda e: e["event"] == "done" and print(
                       f"phase {e['phase']}: {e['seconds']:.1f} s", flush=True))
failed = [e for e in run.errors if e]
if failed:
    raise SystemExit(f"{len(failed)} phase(s) failed: {failed[0]}")

# 2. The cycle's figures (summary.json "cycle") and the per-phase table (phases.csv).
cycle = run.summary["cycle"]
print(f"end-diastole phase {cycle['ed_phase']} ({cycle['edv_ml']:.1f} ml), end-systole phase "
      f"{cycle['es_phase']} ({cycle['esv_ml']:.1f} ml): ejection fraction {100 * cycle['ef']:.1f} %")
phases = run.phases  # a pandas DataFrame (a dict of numpy arrays without pandas)

# 3. The volume curve, ED and ES marked.
fig, ax = plt.subplots(figsize=(6, 3.5), dpi=150)
ax.plot(phases["time_ms"], phases["volume_ml"], "o-", color="#1f77b4", label="RV cavity")
for key, name in (("ed_phase", "ED"), ("es_phase", "ES")):
    row = phases[phases["phase"] == cycle[key]].iloc[0]
    ax.annotate(name, (row["time_ms"], row["volume_ml"]), textcoords="offset points", xytext=(0, 8),
                ha="center")
ax.set_xlabel("time (ms)")
ax.set_ylabel("volume (ml)")
ax.set_title(f"EF {100 * cycle['ef']:.0f} %")
fig.tight_layout()
fig.savefig(args.output)
print(f"volume curve: {args.output}")

# 4. A phase's medial axis as arrays: its balls' radii, by tracked piece.
ed = run[cycle["ed_phase"]]
radius, piece = ed.medial.radius, ed.medial.tracked_piece
for p in sorted(set(piece[piece >= 0].tolist())):
    print(f"ED piece {p}: mean medial radius {radius[piece == p].mean():.1f} mm")
