"""Shared pieces of the Python module's tests: the CLI, a phantom and the comparisons.

CTest runs these with PYTHONPATH=build/python and RVMEDIAL_CLI, RVMEDIAL_EXAMPLE_DIR and
RVMEDIAL_SOURCE_DIR set (tests/CMakeLists.txt).
"""

from __future__ import annotations

import json
import os
import subprocess

import numpy as np
import pytest

CLI = os.environ.get("RVMEDIAL_CLI", "rvmedial")
EXAMPLE_DIR = os.environ.get("RVMEDIAL_EXAMPLE_DIR", "")
SOURCE_DIR = os.environ.get("RVMEDIAL_SOURCE_DIR", "")


def cli(*args: str, check: bool = True) -> subprocess.CompletedProcess:
    """Runs the rvmedial executable; fails the test with its output when check and it fails."""
    p = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True,
                       stdin=subprocess.DEVNULL)
    if check and p.returncode != 0:
        pytest.fail(f"rvmedial {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}")
    return p


def rotation_z(degrees: float) -> np.ndarray:
    t = np.radians(degrees)
    return np.array([[np.cos(t), -np.sin(t), 0], [np.sin(t), np.cos(t), 0], [0, 0, 1]])


class Phantom:
    """An ellipsoid of semi-axes `axes` (mm, along L, P, S) centred at `centre` (LPS), on a
    grid of `size` voxels of `spacing` whose axes are rotated by `degrees` about S: labels
    indexed [i, j, k], and the geometry a file would carry."""

    def __init__(self, axes=(20.0, 12.0, 8.0), centre=(5.0, -3.0, 7.0), degrees=30.0,
                 spacing=(1.0, 0.9, 1.2), size=(56, 56, 24), label=1):
        self.axes, self.centre = np.array(axes), np.array(centre)
        self.spacing = np.array(spacing)
        self.direction = rotation_z(degrees)
        size = np.array(size)
        self.origin = self.centre - self.direction @ (self.spacing * (size - 1) / 2)
        i, j, k = np.meshgrid(*[np.arange(n) for n in size], indexing="ij")
        grid = np.stack([i, j, k], axis=-1) * self.spacing  # [i, j, k, axis]
        p = grid @ self.direction.T + self.origin
        inside = (((p - self.centre) / self.axes) ** 2).sum(axis=-1) <= 1.0
        self.labels = np.where(inside, label, 0).astype(np.uint8)

    @property
    def volume_ml(self) -> float:
        return 4.0 / 3.0 * np.pi * float(np.prod(self.axes)) / 1000.0

    def kwargs(self) -> dict:
        return dict(spacing=self.spacing, origin=self.origin, direction=self.direction)

    def write_mha(self, path) -> None:
        """A MetaImage file of the labels (LPS, as ITK reads it): TransformMatrix lists the
        direction of axis i, then j, then k."""
        d = self.direction
        header = "\n".join([
            "ObjectType = Image", "NDims = 3", "BinaryData = True",
            "BinaryDataByteOrderMSB = False", "CompressedData = False",
            "TransformMatrix = " + " ".join(repr(float(x)) for x in d.T.reshape(-1)),
            "Offset = " + " ".join(repr(float(x)) for x in self.origin),
            "AnatomicalOrientation = RAI",
            "ElementSpacing = " + " ".join(repr(float(x)) for x in self.spacing),
            "DimSize = " + " ".join(str(n) for n in self.labels.shape),
            "ElementType = MET_UCHAR", "ElementDataFile = LOCAL", ""])
        with open(path, "wb") as f:
            f.write(header.encode())
            f.write(np.ascontiguousarray(self.labels.transpose(2, 1, 0)).tobytes())


def assert_same_mesh(a, b, what: str) -> None:
    """Two Meshes hold the same arrays, to the last bit (dtype, shape and values)."""
    def same(x, y, name):
        x, y = np.asarray(x), np.asarray(y)
        assert x.dtype == y.dtype and x.shape == y.shape, f"{what} {name}: {x.dtype}{x.shape} vs {y.dtype}{y.shape}"
        assert np.array_equal(x, y, equal_nan=x.dtype.kind == "f"), f"{what} {name} differs"
    same(a.points, b.points, "points")
    same(a.triangles, b.triangles, "triangles")
    same(a.verts, b.verts, "verts")
    assert len(a.lines) == len(b.lines), f"{what}: lines"
    for k, (x, y) in enumerate(zip(a.lines, b.lines)):
        same(x, y, f"line {k}")
    for data in ("point_data", "cell_data"):
        da, db = getattr(a, data), getattr(b, data)
        assert sorted(da) == sorted(db), f"{what} {data}: {sorted(da)} vs {sorted(db)}"
        for name in da:
            same(da[name], db[name], f"{data}[{name}]")


def without_seconds(v):
    """A JSON value without its timings (any key with "seconds", and timings_s)."""
    if isinstance(v, dict):
        return {k: without_seconds(x) for k, x in v.items()
                if "seconds" not in k and k != "timings_s"}
    if isinstance(v, list):
        return [without_seconds(x) for x in v]
    return v


def without_timings(report: dict) -> dict:
    """A report.json without what differs between two computations of the same phase: its
    timings and the source's name."""
    r = without_seconds(report)
    r["input"].pop("source", None)
    return r


def assert_same_phase(a, b, what: str) -> None:
    """Two PhaseResults (computed, or read from a folder) are the same phase."""
    assert_same_mesh(a.surface, b.surface, what + " surface")
    assert_same_mesh(a.medial, b.medial, what + " medial")
    assert_same_mesh(a.scaffold_mesh, b.scaffold_mesh, what + " scaffold")
    assert a.scaffold == b.scaffold, what + ": scaffold.json"
    assert without_timings(a.report) == without_timings(b.report), what + ": report.json"
