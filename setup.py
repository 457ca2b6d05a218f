"""The CMake build behind `pip install .` (pyproject.toml has the metadata).

The extension pullbounds._core and libpullbounds_runtime come from the same
CMake build as everything else: PULLBOUNDS_BUILD_DIR names an existing build
tree to take them from (make test does), otherwise build/pip-package is
configured and the extension target built there. The wheel carries the
runtime library beside the extension (its RPATH starts with $ORIGIN), the
pure-Python files, tools/read_table.py as pullbounds.read_table, the type
stubs, and the shipped tables and configs under pullbounds/data/.
"""
import glob
import os
import shutil
import subprocess

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))


class CMakeBuild(build_ext):
    def run(self):
        build = os.environ.get("PULLBOUNDS_BUILD_DIR") or os.path.join(ROOT, "build", "pip-package")
        jobs = str(os.cpu_count() or 1)
        if not os.path.isfile(os.path.join(build, "CMakeCache.txt")):
            subprocess.run(["cmake", "-S", ROOT, "-B", build, "-DCMAKE_BUILD_TYPE=Release", "-DBUILD_TESTING=OFF"],
                           check=True)
        subprocess.run(["cmake", "--build", build, "--target", "pullbounds_python", "-j", jobs], check=True)
        target = os.path.join(self.build_lib, "pullbounds")
        os.makedirs(target, exist_ok=True)
        built = os.path.join(build, "python", "pullbounds")
        cores = glob.glob(os.path.join(built, "_core*.so"))
        if len(cores) != 1:
            raise RuntimeError(f"setup.py: expected one _core extension in {built}, found {cores}")
        shutil.copy2(cores[0], target)
        # The runtime library under its soname (a real file, not a link).
        runtimes = [p for p in glob.glob(os.path.join(build, "lib", "runtime", "libpullbounds_runtime.so.*"))
                    if p.count(".so.") == 1 and p.split(".so.")[1].isdigit()]
        if len(runtimes) != 1:
            raise RuntimeError(f"setup.py: expected libpullbounds_runtime.so.MAJOR in {build}, found {runtimes}")
        shutil.copyfile(os.path.realpath(runtimes[0]), os.path.join(target, os.path.basename(runtimes[0])))
        shutil.copy2(os.path.join(ROOT, "tools", "read_table.py"), target)
        data = os.path.join(target, "data")
        os.makedirs(os.path.join(data, "tables"), exist_ok=True)
        for name in ("acrylic.h5", "mit.h5", "SCHEMA.md"):
            shutil.copy2(os.path.join(ROOT, "tables", name), os.path.join(data, "tables"))
        shutil.copytree(os.path.join(ROOT, "configs"), os.path.join(data, "configs"), dirs_exist_ok=True)


setup(
    ext_modules=[Extension("pullbounds._core", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    package_data={"pullbounds": ["py.typed", "_core.pyi"]},
)
