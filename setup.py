"""The extension rvmedial._core for `pip install --no-build-isolation .`: built by CMake, in
the CMake build folder RVMEDIAL_BUILD_DIR (default build/, as `make` uses), then copied in
place. Everything else is in pyproject.toml."""

import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = os.path.dirname(os.path.abspath(__file__))


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = os.path.abspath(os.environ.get("RVMEDIAL_BUILD_DIR", os.path.join(HERE, "build")))
        # A configured folder keeps its settings (`make`'s build/ is for Debian's python3, whose
        # modules a venv with --system-site-packages shares); a new one is for this Python.
        if not os.path.exists(os.path.join(build, "CMakeCache.txt")):
            subprocess.check_call(["cmake", "-S", HERE, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                                   f"-DPython_EXECUTABLE={sys.executable}"],
                                  stdout=subprocess.DEVNULL)
        subprocess.check_call(["cmake", "--build", build, "--target", "rvmedial_python",
                               "-j", str(os.cpu_count() or 2)])
        built = os.path.join(build, "python", "rvmedial")
        name = next(f for f in os.listdir(built) if f.startswith("_core.") and f.endswith(".so"))
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copyfile(os.path.join(built, name), target)


setup(ext_modules=[Extension("rvmedial._core", sources=[])], cmdclass={"build_ext": CMakeBuild})
