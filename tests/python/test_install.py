"""`pip install --no-build-isolation .` from the checkout, with no network, into a venv that
shares Debian's packages (label e2e): the installed module imports outside the source tree
and computes a phase."""

from __future__ import annotations

import os
import subprocess
import sys

from conftest import SOURCE_DIR


def test_pip_install_from_the_checkout(tmp_path):
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)], check=True)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["RVMEDIAL_BUILD_DIR"] = os.environ["RVMEDIAL_BUILD_DIR"]  # the build of `make`
    p = subprocess.run([str(venv / "bin" / "pip"), "install", "--no-build-isolation", "--no-deps",
                        "--no-index", "--quiet", SOURCE_DIR], env=env, capture_output=True,
                       text=True, stdin=subprocess.DEVNULL)
    assert p.returncode == 0, p.stdout + p.stderr
    code = ("import numpy as np, rvmedial; print(rvmedial.__file__); "
            "b = np.zeros((24, 24, 24), np.uint8); b[4:20, 6:18, 8:16] = 1; "
            "r = rvmedial.run_phase(b); print(r.report['surface']['volume_ml'])")
    p = subprocess.run([str(venv / "bin" / "python"), "-c", code], env=env, cwd=tmp_path,
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    where, volume = p.stdout.split()
    assert where.startswith(str(venv)), where  # the installed copy, not build/python
    assert abs(float(volume) - 16 * 12 * 8 / 1000) < 0.05 * 16 * 12 * 8 / 1000
