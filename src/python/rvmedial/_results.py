"""What the calls return: meshes as numpy arrays, reports as dicts, tables as DataFrames.

A ``PhaseResult`` holds one phase (computed in memory, or read from a phase folder on first
use); a ``Run`` holds a run's output folder (README, "Outputs"), read as it is asked for.
"""

from __future__ import annotations

import csv
import json
import os

import numpy as np

from . import _core

InputError = _core.InputError


class Mesh:
    """A .vtp's content: points (n, 3) float64 mm LPS, triangles (m, 3) int32, verts (vertex
    cells, int32), lines (polylines, int32 arrays), point_data and cell_data (name -> array,
    dtypes as the file stores them; cell data run over verts, lines, then triangles).
    An array is also an attribute: ``medial.radius`` is ``medial.point_data["radius"]``
    (point data first, then cell data)."""

    def __init__(self, d: dict):
        self.points = d["points"]
        self.triangles = d["triangles"]
        self.verts = d["verts"]
        self.lines = d["lines"]
        self.point_data = d["point_data"]
        self.cell_data = d["cell_data"]

    @property
    def vertices(self):
        return self.points

    @property
    def faces(self):
        return self.triangles

    @property
    def normals(self):
        return self.point_data.get("Normals")

    def __getattr__(self, name):
        for data in ("point_data", "cell_data"):
            arrays = self.__dict__.get(data, {})
            if name in arrays:
                return arrays[name]
        raise AttributeError(f"the mesh has no attribute or array {name!r}")

    def __repr__(self):
        return (f"Mesh({len(self.points)} points, {len(self.triangles)} triangles, "
                f"{len(self.lines)} lines, {len(self.verts)} vertex cells; point data "
                f"{sorted(self.point_data)}, cell data {sorted(self.cell_data)})")


def read_mesh(path) -> Mesh:
    """A .vtp file as a Mesh (InputError naming the file when it cannot be read)."""
    return Mesh(_core.read_vtp(os.fspath(path)))


def _read_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except FileNotFoundError:
        raise FileNotFoundError(f"{path}: no such file (is this an rvmedial output folder?)")
    except json.JSONDecodeError as e:
        raise InputError(f"{path}: not valid JSON ({e})") from None


class PhaseResult:
    """One phase: report (report.json, a dict), scaffold (scaffold.json: the graph of points,
    curves, sheets, cuts and pieces, a dict), surface, medial and scaffold_mesh (Meshes of
    surface.vtp, medial.vtp and scaffold.vtp), notes (what the surface stage did)."""

    def __init__(self, computed: dict | None = None, folder: str | None = None):
        self._computed = computed
        self.folder = folder
        self._cache: dict = {}

    def _get(self, key, file, reader):
        if key not in self._cache:
            if self._computed is not None:
                value = self._computed[key]
                self._cache[key] = Mesh(value) if reader is read_mesh else value
            else:
                self._cache[key] = reader(os.path.join(self.folder, file))
        return self._cache[key]

    @property
    def report(self) -> dict:
        return self._get("report", "report.json", _read_json)

    @property
    def scaffold(self) -> dict:
        return self._get("scaffold_graph", "scaffold.json", _read_json)

    @property
    def surface(self) -> Mesh:
        return self._get("surface", "surface.vtp", read_mesh)

    @property
    def medial(self) -> Mesh:
        return self._get("medial", "medial.vtp", read_mesh)

    @property
    def scaffold_mesh(self) -> Mesh:
        return self._get("scaffold", "scaffold.vtp", read_mesh)

    @property
    def seconds(self) -> float | None:
        """The library's time for the call that computed the phase (reading or cropping its
        input, every stage, building the outputs), s; None for a phase read from a folder."""
        return None if self._computed is None else self._computed["seconds"]

    @property
    def notes(self) -> list:
        if self._computed is not None:
            return list(self._computed["notes"])
        return list(self.report.get("surface", {}).get("notes", []))

    def __repr__(self):
        r = self.report
        return (f"PhaseResult({r['input']['source']}: {r['surface']['volume_ml']:.2f} ml, "
                f"{r['scaffold']['counts']['sheets']} sheets, {r['partition']['pieces']} pieces)")


def _column(values: list[str]):
    for kind in (int, float):
        try:
            return np.array([kind(v) if v != "" else np.nan for v in values],
                            dtype=np.int64 if kind is int else np.float64)
        except ValueError:
            continue
    return np.array(values, dtype=object)


def read_table(path):
    """A CSV of a run: a pandas DataFrame when pandas is installed, else a dict of numpy
    arrays (one per column: int64, float64 with NaN for empty cells, or object for text)."""
    try:
        import pandas
    except ImportError:
        pandas = None
    if not os.path.exists(path):
        raise FileNotFoundError(f"{path}: no such file (is this an rvmedial output folder?)")
    if pandas is not None:
        return pandas.read_csv(path, keep_default_na=False, na_values=[""])
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise InputError(f"{path}: empty table")
    header, body = rows[0], rows[1:]
    return {name: _column([r[i] if i < len(r) else "" for r in body])
            for i, name in enumerate(header)}


class Run:
    """A run's output folder: summary (summary.json), tracking (tracking.json), the tables
    phases, pieces and regions (phases.csv, pieces.csv, regions.csv), and each phase
    (``run[i]`` or ``run.phase(i)``: a PhaseResult read from its folder on first use).
    A Run from rvmedial.run() also has ``outcome`` (failed, errors, seconds, threads...)."""

    def __init__(self, output_dir, outcome: dict | None = None, temporary=None):
        self.output_dir = os.fspath(output_dir)
        self.outcome = outcome
        self._temporary = temporary  # removed with the Run
        self._cache: dict = {}
        self.summary = _read_json(os.path.join(self.output_dir, "summary.json"))

    def _table(self, name):
        if name not in self._cache:
            self._cache[name] = read_table(os.path.join(self.output_dir, name))
        return self._cache[name]

    @property
    def tracking(self) -> dict:
        if "tracking" not in self._cache:
            self._cache["tracking"] = _read_json(os.path.join(self.output_dir, "tracking.json"))
        return self._cache["tracking"]

    @property
    def phases(self):
        return self._table("phases.csv")

    @property
    def pieces(self):
        return self._table("pieces.csv")

    @property
    def regions(self):
        return self._table("regions.csv")

    @property
    def errors(self) -> list:
        """Per phase: None, or why it failed."""
        return [p.get("error") or None for p in self.summary["phases"]]

    def __len__(self):
        return len(self.summary["phases"])

    def phase(self, index: int) -> PhaseResult:
        p = self.summary["phases"][index]
        if p.get("error"):
            raise InputError(f"phase {index} failed: {p['error']}")
        return PhaseResult(folder=os.path.join(self.output_dir, p["dir"]))

    __getitem__ = phase

    def __iter__(self):
        return (self.phase(i) for i in range(len(self)))

    def __repr__(self):
        return f"Run({self.output_dir!r}, {len(self)} phases)"


def load(output_dir) -> Run:
    """An existing run's outputs (``rvmedial run ... -o OUTPUT_DIR``)."""
    output_dir = os.fspath(output_dir)
    if not os.path.isdir(output_dir):
        raise FileNotFoundError(f"{output_dir}: no such folder")
    return Run(output_dir)
