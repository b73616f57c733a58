"""The Python module against the CLI on a phantom whose shape is known: the same phase from a
numpy array, from a file and from `rvmedial run`, to the last bit; bad inputs raise the
right exceptions naming the file; the GIL is released; the stubs list every parameter."""

from __future__ import annotations

import _thread
import os
import sys
import threading
import time

import numpy as np
import pytest

import rvmedial
from conftest import SOURCE_DIR, Phantom, assert_same_phase, cli, without_seconds


@pytest.fixture(scope="module")
def phantom():
    return Phantom()


@pytest.fixture(scope="module")
def computed(phantom):
    return rvmedial.run_phase(phantom.labels, **phantom.kwargs())


@pytest.fixture(scope="module")
def mha(phantom, tmp_path_factory):
    path = tmp_path_factory.mktemp("phantom") / "ellipsoid.mha"
    phantom.write_mha(path)
    return path


def test_the_file_carries_the_geometry_meant(phantom, mha):
    import json
    info = json.loads(cli("info", mha, "--json").stdout)
    assert np.allclose(info["direction"], phantom.direction, atol=1e-12)
    assert np.allclose(info["origin_mm"], phantom.origin, atol=1e-9)
    assert np.allclose(info["spacing_mm"], phantom.spacing, atol=1e-12)


def test_an_ellipsoid_from_an_array(phantom, computed):
    r = computed.report
    # The solid keeps its voxels' volume, which approaches the analytic one.
    assert r["surface"]["volume_ml"] == pytest.approx(phantom.volume_ml, rel=0.03)
    assert r["medial"]["euler_characteristic"] == 1 and r["medial"]["components"] == 1
    m = computed.medial
    assert m.points.dtype == np.float64 and m.points.shape[1] == 3
    assert m.triangles.dtype == np.int32 and m.triangles.max() < len(m.points)
    assert m.radius.shape == (len(m.points),) and (m.radius > 0).all()
    # A ball of the medial axis fits inside: its radius is at most the smallest semi-axis.
    assert m.radius.max() <= phantom.axes.min() * 1.05
    for name in ("kind", "sheet", "piece", "tracked_piece"):
        assert m.point_data[name].dtype == np.int32
    assert len(computed.scaffold["pieces"]) == r["partition"]["pieces"]
    assert computed.surface.normals.shape == computed.surface.points.shape
    assert computed.seconds > 0  # the library's time for the call


def test_array_file_and_cli_give_the_same_phase(phantom, computed, mha, tmp_path):
    from_file = rvmedial.run_phase_file(mha)
    assert_same_phase(computed, from_file, "array vs file")
    out = tmp_path / "cli"
    cli("run", mha, "-o", out, "--quiet")
    written = rvmedial.load(out)
    assert len(written) == 1
    assert_same_phase(from_file, written[0], "file vs CLI")


def test_axes_dtypes_and_layouts_give_the_same_phase(phantom, computed):
    a = phantom.labels
    variants = {
        "kji": dict(labels=np.ascontiguousarray(a.transpose(2, 1, 0)), axes="kji"),
        "float64": dict(labels=a.astype(np.float64)),
        "fortran order": dict(labels=np.asfortranarray(a)),
        "strided view": dict(labels=np.repeat(a, 2, axis=0)[::2]),
        "bool": dict(labels=a.astype(bool)),
    }
    for what, v in variants.items():
        assert not v["labels"].flags.c_contiguous or what in ("kji", "float64", "bool")
        r = rvmedial.run_phase(**v, **phantom.kwargs())
        assert_same_phase(computed, r, what)


def test_bad_arrays_raise_clear_errors(phantom):
    with pytest.raises(TypeError, match="whole numbers"):
        rvmedial.run_phase(phantom.labels * 0.5, **phantom.kwargs())
    with pytest.raises(TypeError, match="complex"):
        rvmedial.run_phase(phantom.labels.astype(np.complex64))
    with pytest.raises(ValueError, match="3D"):
        rvmedial.run_phase(phantom.labels[0])
    with pytest.raises(ValueError, match="spacing"):
        rvmedial.run_phase(phantom.labels, spacing=(1, 1))
    with pytest.raises(TypeError, match="run_phase_file"):
        rvmedial.run_phase("labels.nii.gz")
    with pytest.raises(ValueError, match="3D"):
        rvmedial.run_phase(np.zeros((4, 0, 4), np.uint8))
    with pytest.raises(rvmedial.InputError, match="spacing"):
        rvmedial.run_phase(phantom.labels, spacing=(1, 0, 1))
    with pytest.raises(rvmedial.InputError, match="orthonormal"):
        rvmedial.run_phase(phantom.labels, direction=[[1, 0.5, 0], [0, 1, 0], [0, 0, 1]])
    with pytest.raises(rvmedial.InputError, match="my-heart") as e:
        rvmedial.run_phase(np.zeros((8, 8, 8), np.uint8), name="my-heart")
    assert isinstance(e.value, ValueError) and isinstance(e.value, rvmedial.Error)


def test_bad_files_raise_errors_naming_the_file(tmp_path):
    missing = tmp_path / "none.nii.gz"
    with pytest.raises(FileNotFoundError, match="none.nii.gz"):
        rvmedial.run_phase_file(missing)
    junk = tmp_path / "junk.nii.gz"
    junk.write_bytes(b"not an image at all")
    with pytest.raises(rvmedial.InputError, match="junk.nii.gz"):
        rvmedial.run_phase_file(junk)
    mesh = tmp_path / "broken.vtp"
    mesh.write_text("<VTKFile type='PolyData'><broken")
    with pytest.raises(rvmedial.InputError, match="broken.vtp"):
        rvmedial.run_phase_file(mesh)
    from rvmedial._results import read_mesh
    (tmp_path / "junk.vtp").write_text("hello")
    with pytest.raises(rvmedial.InputError, match="junk.vtp"):
        read_mesh(tmp_path / "junk.vtp")
    with pytest.raises(FileNotFoundError, match="no such folder"):
        rvmedial.load(tmp_path / "nowhere")


def test_parameters_are_the_cli_options(phantom, mha):
    with pytest.raises(rvmedial.ParameterError, match="--theta") as e:
        rvmedial.run_phase(phantom.labels, theta=200)
    assert isinstance(e.value, ValueError)
    with pytest.raises(TypeError, match="thetaa"):
        rvmedial.run_phase(phantom.labels, thetaa=20)
    with pytest.raises(TypeError, match="option of run"):
        rvmedial.run_phase(phantom.labels, frame_time=30)
    with pytest.raises(TypeError, match="True or False"):
        rvmedial.run_phase(phantom.labels, no_preserve_volume=1)
    helptext = cli("run", "--help").stdout
    names = [p["option"] for p in rvmedial.parameters()]
    for option in names:
        assert option in helptext, option
    assert {"--theta", "--min-sheet-share", "--partition", "--frame-time"} <= set(names)
    theta = next(p for p in rvmedial.parameters() if p["name"] == "theta")
    assert float(theta["default"]) > 0 and "degrees" in theta["description"]
    # A parameter reaches the library as the option does.
    r = rvmedial.run_phase_file(mha, min_sheet_share=0.0, prune_angle=0)
    assert r.report["parameters"]["scaffold"]["min_sheet_share"] == 0.0
    assert r.report["parameters"]["scaffold"]["prune_angle_deg"] == 0.0


def test_help_and_stubs_show_every_parameter():
    for p in rvmedial.parameters():
        assert f"{p['name']} (" in rvmedial.run.__doc__
    from rvmedial import _stubs
    stub = os.path.join(SOURCE_DIR, "src", "python", "rvmedial", "__init__.pyi")
    with open(stub, encoding="utf-8") as f:
        assert f.read() == _stubs.render(), (
            "src/python/rvmedial/__init__.pyi is stale: regenerate it with "
            "`PYTHONPATH=build/python python3 -m rvmedial._stubs > src/python/rvmedial/__init__.pyi`")


def test_the_gil_is_released_while_a_phase_runs(phantom, computed):
    results = {}

    def work(key):
        results[key] = rvmedial.run_phase(phantom.labels, **phantom.kwargs())

    # While a phase computes, this thread keeps running Python: spinning, it takes tens of
    # thousands of steps; with the GIL held for the call it could take only a few, around the
    # call's ends. (Counting 1 ms sleeps instead depended on the machine's speed and load.)
    worker = threading.Thread(target=work, args=("alone",))
    steps = 0
    worker.start()
    while worker.is_alive():
        steps += 1
    worker.join()
    assert steps > 2000, f"only {steps} steps of Python ran beside the phase"
    # Two phases at once, in two threads: each as the one computed alone.
    threads = [threading.Thread(target=work, args=(k,)) for k in ("a", "b")]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k in ("alone", "a", "b"):
        assert_same_phase(computed, results[k], k)


def test_progress_is_reported_and_its_errors_raised(phantom):
    events, callers = [], set()

    def record(event):
        events.append(event)
        callers.add(threading.get_ident())

    rvmedial.run_phase(phantom.labels, progress=record, **phantom.kwargs())
    stages = [e["stage"] for e in events]
    assert stages[0] == "surface" and "partition" in stages and "regions" in stages
    # On the calling thread only, never on one of the library's threads.
    assert callers == {threading.get_ident()}

    def fail(event):
        raise KeyError("stop")

    with pytest.raises(KeyError, match="stop"):
        rvmedial.run_phase(phantom.labels, progress=fail, **phantom.kwargs())


def twelve_phases(tmp_path):
    inputs = []
    for k in range(12):
        path = tmp_path / f"in/phase_{k:02d}.mha"
        path.parent.mkdir(exist_ok=True)
        Phantom(axes=(20.0 - 0.4 * k, 12.0, 8.0)).write_mha(path)
        inputs.append(path)
    return inputs


def finished_phases(folder):
    return sum((d / "report.json").exists() for d in folder.glob("phase_*"))


def test_ctrl_c_stops_a_run_and_the_module_goes_on(tmp_path):
    # Ctrl-C, simulated as soon as the first of 12 phases is written (each phase on its own,
    # so that phase 0 is finished first): the call raises KeyboardInterrupt at the next stage
    # a phase starts, the phases not begun are never computed, and no summary is written.
    inputs = twelve_phases(tmp_path)
    out = tmp_path / "stopped"

    def interrupt_after_the_first_phase():
        while finished_phases(out) == 0:
            time.sleep(0.002)
        _thread.interrupt_main()

    watcher = threading.Thread(target=interrupt_after_the_first_phase, daemon=True)
    watcher.start()
    with pytest.raises(KeyboardInterrupt):
        rvmedial.run(inputs, out, threads=2, partition="per-phase", report=False)
    watcher.join()
    assert not (out / "summary.json").exists()
    assert 1 <= finished_phases(out) < 6, finished_phases(out)
    # The module goes on: the next call runs to its end.
    run = rvmedial.run(inputs[:2], tmp_path / "after", threads=2, report=False)
    assert run.outcome["failed"] == 0 and (tmp_path / "after" / "summary.json").exists()


def test_a_callback_that_raises_stops_the_run(tmp_path):
    inputs = twelve_phases(tmp_path)
    out = tmp_path / "stopped"

    def stop(event):
        if event["event"] == "done":
            raise ValueError("enough")

    with pytest.raises(ValueError, match="enough"):
        rvmedial.run(inputs, out, threads=2, partition="per-phase", report=False, progress=stop)
    assert not (out / "summary.json").exists()
    assert finished_phases(out) < 6, finished_phases(out)


def test_a_cycle_as_the_cli_writes_it(tmp_path):
    # Two phases of different sizes: the run's files from Python equal the CLI's.
    inputs = []
    for k, axes in enumerate([(20, 12, 8), (18, 11, 7.5)]):
        path = tmp_path / f"phase_{k}.mha"
        Phantom(axes=axes).write_mha(path)
        inputs.append(path)
    events, callers = [], set()

    def record(event):
        events.append(event)
        callers.add(threading.get_ident())

    run = rvmedial.run(inputs, tmp_path / "py", threads=2, progress=record, frame_time=40,
                       report=False)
    assert callers == {threading.get_ident()}  # the calling thread, not the library's
    assert run.outcome["failed"] == 0 and run.errors == [None, None]
    assert not (tmp_path / "py" / "report.html").exists()
    assert events[0] == {"event": "start", "phases": 2}
    assert sorted(e["phase"] for e in events if e["event"] == "done") == [0, 1]
    cli("run", *inputs, "-o", tmp_path / "cli", "--quiet", "--frame-time", "40", "--no-report")
    written = rvmedial.load(tmp_path / "cli")
    for k in range(2):
        assert_same_phase(run[k], written[k], f"phase {k}")
    assert without_seconds(run.tracking) == without_seconds(written.tracking)
    timing = [c for c in run.phases.columns if c.startswith("t_")]
    assert run.phases.drop(columns=timing + ["source"]).equals(
        written.phases.drop(columns=timing + ["source"]))
    assert run.pieces.equals(written.pieces) and run.regions.equals(written.regions)
    assert run.regions["volume_ml"].sum() > 0
    s = run.summary["cycle"]
    assert s["edv_ml"] > s["esv_ml"] > 0 and s["ed_phase"] == 0


def test_tables_without_pandas(tmp_path, monkeypatch):
    path = tmp_path / "t.csv"
    path.write_text("id,phase,name,volume_ml\n0,0,inflow,1.5\n1,0,,\n")
    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas raises ImportError
    from rvmedial._results import read_table
    t = read_table(path)
    assert t["id"].dtype == np.int64 and list(t["id"]) == [0, 1]
    assert t["volume_ml"].dtype == np.float64 and np.isnan(t["volume_ml"][1])
    assert list(t["name"]) == ["inflow", ""]


def test_a_temporary_run_and_an_unwritable_output(tmp_path, mha):
    run = rvmedial.run(mha, report=False)
    folder = run.output_dir
    assert os.path.isdir(folder) and len(run) == 1
    del run
    import gc
    gc.collect()
    assert not os.path.exists(folder)
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    with pytest.raises(rvmedial.OutputError, match="a-file") as e:
        rvmedial.run(mha, blocker / "out", report=False)
    assert isinstance(e.value, OSError)
