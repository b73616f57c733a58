"""The example heart from Python (label e2e): a real phase, from its label file and from its
mesh, equals what `rvmedial run` writes for it, to the last bit."""

from __future__ import annotations

import os

import pytest

import rvmedial
from conftest import EXAMPLE_DIR, assert_same_phase, cli


@pytest.mark.parametrize("input", ["labels_0p39x0p39x5mm/phase_000.nii.gz",
                                   "meshes_closed/phase_009.vtk"])
def test_a_heart_phase_equals_the_cli(input, tmp_path):
    path = os.path.join(EXAMPLE_DIR, input)
    computed = rvmedial.run_phase_file(path)
    r = computed.report
    # The example heart's end-diastole and end-systole (examples/biv-me-patient1/README.md).
    assert r["surface"]["volume_ml"] == pytest.approx(170 if "000" in input else 77, rel=0.03)
    assert r["medial"]["euler_characteristic"] == 1 and r["medial"]["components"] == 1
    cli("run", path, "-o", tmp_path, "--quiet", "--no-report")
    assert_same_phase(computed, rvmedial.load(tmp_path)[0], input)


def test_the_example_script_plots_the_volume_curve(tmp_path):
    import subprocess
    import sys
    script = os.path.join(os.path.dirname(EXAMPLE_DIR), "python_volume_curve.py")
    folder = os.path.join(EXAMPLE_DIR, "labels_0p39x0p39x5mm")
    inputs = [os.path.join(folder, f"phase_{k:03d}.nii.gz") for k in (0, 4, 9, 14)]
    png = tmp_path / "curve.png"
    # -X faulthandler: a crash would print every thread's Python stack.
    p = subprocess.run([sys.executable, "-X", "faulthandler", script, *inputs, "-o", str(png)],
                       capture_output=True, text=True,
                       env=dict(os.environ, MPLCONFIGDIR=str(tmp_path / "mpl")))
    assert p.returncode == 0, p.stdout + p.stderr
    assert "ejection fraction" in p.stdout and "end-systole phase 2" in p.stdout
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10000
