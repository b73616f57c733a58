"""rvmedial: the medial axis of a right ventricle, its parts tracked over the heartbeat.

The library itself, from Python (README, "Python"):

- ``run_phase(labels, spacing=..., origin=..., direction=..., **params)``: one phase from a
  numpy label array, nothing written; ``run_phase_file(path, **params)``: one phase of a file.
- ``run(inputs, output_dir=None, threads=0, **params)``: a whole cycle, the same outputs as
  ``rvmedial run`` (in a temporary folder when output_dir is None), returned as a ``Run``.
- ``load(output_dir)``: an existing run's outputs.

Keyword parameters are the options of ``rvmedial run`` with dashes as underscores
(``--min-sheet-share 0.01`` is ``min_sheet_share=0.01``; a flag ``--no-report`` is
``no_report=True`` or ``report=False``), with the same defaults and units (mm, degrees);
``rvmedial.parameters()`` lists them. Coordinates are LPS millimetres, as ITK reads images.
Errors raise ``rvmedial.InputError`` or ``ParameterError`` (both ValueError),
``OutputError`` (OSError) or ``InternalError`` (RuntimeError), with the library's message.
"""

from __future__ import annotations

import os
import tempfile

import numpy as np

from . import _core
from ._params import arguments, parameters, parameter_table
from ._results import Mesh, PhaseResult, Run, load

__version__ = _core.version
Error = _core.Error
InputError = _core.InputError
ParameterError = _core.ParameterError
OutputError = _core.OutputError
InternalError = _core.InternalError

__all__ = [
    "run_phase", "run_phase_file", "run", "load", "parameters", "Mesh", "PhaseResult", "Run",
    "Error", "InputError", "ParameterError", "OutputError", "InternalError",
]


def _label_voxels(labels, axes):
    """The label array as int32 voxels indexed [k, j, i] (i fastest), C-contiguous."""
    if isinstance(labels, (str, bytes, os.PathLike)):
        raise TypeError("labels must be a numpy array; for a file use rvmedial.run_phase_file")
    a = np.asarray(labels)
    if a.ndim != 3 or a.size == 0:
        raise ValueError(f"labels must be a 3D array with voxels, not of shape {a.shape}")
    if axes not in ("ijk", "kji"):
        raise ValueError(f"axes must be 'ijk' (nibabel) or 'kji' (SimpleITK), not {axes!r}")
    if a.dtype == np.bool_:
        a = a.astype(np.int32)
    elif np.issubdtype(a.dtype, np.integer):
        if a.size and (a.min() < np.iinfo(np.int32).min or a.max() > np.iinfo(np.int32).max):
            raise ValueError("labels beyond the 32-bit integer range")
    elif np.issubdtype(a.dtype, np.floating):
        if a.size and not (np.isfinite(a).all() and (a == np.round(a)).all()):
            raise TypeError(
                f"labels of dtype {a.dtype} hold values that are not whole numbers: a label "
                "array holds integer labels (a probability map must be thresholded first)")
        if a.size and (a.min() < np.iinfo(np.int32).min or a.max() > np.iinfo(np.int32).max):
            raise ValueError("labels beyond the 32-bit integer range")
    else:
        raise TypeError(f"labels must be an integer, boolean or float array, not {a.dtype}")
    if axes == "ijk":
        a = a.transpose(2, 1, 0)
    return np.ascontiguousarray(a, dtype=np.int32)


def _vector(value, name, n):
    v = np.asarray(value, dtype=np.float64)
    if v.shape != (n,) and not (n == 9 and v.shape == (3, 3)):
        raise ValueError(f"{name} must have {n if n != 9 else '3 x 3'} values, not shape {v.shape}")
    if not np.isfinite(v).all():
        raise ValueError(f"{name} must be finite")
    return [float(x) for x in v.reshape(-1)]


def run_phase(labels, spacing=(1.0, 1.0, 1.0), origin=(0.0, 0.0, 0.0), direction=None, *,
              axes="ijk", name="<array>", threads=0, progress=None, **params) -> PhaseResult:
    """One phase from a label array: every stage, nothing read or written.

    labels: a 3D array of labels (any integer or boolean dtype, or floats holding whole
      numbers), indexed [i, j, k] as nibabel's ``get_fdata()``/``dataobj`` return it, or
      [k, j, i] with ``axes="kji"`` (SimpleITK's ``GetArrayFromImage``).
    spacing: mm between voxel centres along i, j, k. origin: the centre of voxel (0, 0, 0),
      mm, LPS. direction: 3 x 3, its columns the directions of axes i, j, k in LPS (default
      identity); as ITK (and ``rvmedial run``) reads a .nii: a nibabel affine A (RAS) gives
      spacing = column norms of A[:3, :3], direction = diag(-1, -1, 1) A[:3, :3] / spacing,
      origin = diag(-1, -1, 1) A[:3, 3].
    name: the source named in the report and in error messages.
    threads: 0 for all cores; the result does not depend on it.
    progress: optional callable, called on the calling thread with {"event": "stage",
      "phase": 0, "stage": name} as each stage starts. An exception it raises, or Ctrl-C,
      stops the computation at the next stage and is raised by the call.
    **params: the options of ``rvmedial run`` (see ``rvmedial.parameters()``).

    Returns a PhaseResult equal to what ``rvmedial run`` writes for this phase alone.
    """
    voxels = _label_voxels(labels, axes)
    d = np.eye(3) if direction is None else direction
    result = _core.run_phase_labels(
        voxels, _vector(spacing, "spacing", 3), _vector(origin, "origin", 3),
        _vector(d, "direction", 9), str(name), arguments(params, cycle=False), int(threads),
        progress)
    return PhaseResult(result)


def run_phase_file(path, *, phase=0, threads=0, progress=None, **params) -> PhaseResult:
    """One phase of a label image or mesh file (a 4D image: its time point ``phase``).

    The same computation as ``run_phase``; the result equals what ``rvmedial run PATH``
    writes into phase_000 (or, for a 4D image, the phase's folder when run per phase).
    """
    path = os.fspath(path)
    if not os.path.exists(path):
        raise FileNotFoundError(f"{path}: no such file")
    return PhaseResult(_core.run_phase_file(path, int(phase), arguments(params, cycle=False),
                                            int(threads), progress))


def run(inputs, output_dir=None, threads=0, *, progress=None, **params) -> Run:
    """Every phase of a cycle, as ``rvmedial run INPUTS -o OUTPUT_DIR``: the same files.

    inputs: a file, folder or glob pattern, or a list of them (one phase per 3D image or mesh,
      one per time point of a 4D image). output_dir: where the outputs go; None: a temporary
      folder, removed when the returned Run is garbage-collected.
    threads: 0 for all cores. progress: optional callable, called on the calling thread, in
      order, while the library computes on its own threads, with {"event": "start", "phases":
      n}, {"event": "stage", "phase": i, "stage": name}, {"event": "done", "phase": i,
      "seconds": s, "error": None or text} and {"event": "warning", "message": text}. An
      exception it raises, or Ctrl-C, stops the run at the next stage a phase starts (the
      files written so far stay, without summary.json) and is raised by the call.
    A phase that fails is one failed phase (Run.errors); bad parameters raise ParameterError.
    """
    if isinstance(inputs, (str, bytes, os.PathLike)):
        inputs = [inputs]
    inputs = [os.fspath(i) for i in inputs]
    temporary = None
    if output_dir is None:
        temporary = tempfile.TemporaryDirectory(prefix="rvmedial-")
        output_dir = temporary.name
    params = dict(params, threads=threads)
    outcome = _core.run(inputs, os.fspath(output_dir), arguments(params, cycle=True), progress)
    return Run(output_dir, outcome=outcome, temporary=temporary)


def _document():
    """Appends the parameter table to the docstrings (help() shows every option)."""
    for f, cycle in ((run_phase, False), (run_phase_file, False), (run, True)):
        f.__doc__ += "\n    Parameters (**params):\n" + parameter_table(cycle, indent="      ")


_document()
