"""setuptools glue for the hotrack package: the extension hotrack._hotrack is built by the
project's CMake build (pyproject.toml says how to call this). Steps:

1. configure the repository (this file's parent directory) with the library and the bindings
   only (no tests, benchmarks, tools or examples), for the interpreter running this build;
2. build the target hotrack_python;
3. `cmake --install --component python` into a staging prefix (the module with its install
   RPATH, $ORIGIN first), and copy it into the wheel with the shared library
   libhotrack.so.<major> beside it and the shipped forests (models/forest) in hotrack/forest,
   which the package points HOTRACK_FOREST_DIR at when it is not set.

HOTRACK_CMAKE_BUILD_DIR: the CMake build directory to use (reused when it exists; default: a
folder under setuptools' build_temp). HOTRACK_CMAKE_ARGS: extra configure arguments.
HOTRACK_BUILD_JOBS: parallel jobs (default: the CPU count).
"""

import glob
import os
import re
import shlex
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def version():
    text = open(os.path.join(ROOT, "include", "hotrack", "version.h")).read()
    return re.search(r'#define HOTRACK_VERSION_STRING "([^"]+)"', text).group(1)


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build_dir = os.environ.get("HOTRACK_CMAKE_BUILD_DIR") or os.path.join(
            os.path.abspath(self.build_temp), "cmake")
        os.makedirs(build_dir, exist_ok=True)
        jobs = os.environ.get("HOTRACK_BUILD_JOBS") or str(os.cpu_count() or 1)
        if not os.path.exists(os.path.join(build_dir, "CMakeCache.txt")):
            configure = [
                "cmake", "-S", ROOT, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release",
                "-DHOTRACK_BUILD_TESTS=OFF", "-DHOTRACK_BUILD_BENCHMARKS=OFF",
                "-DHOTRACK_BUILD_TOOLS=OFF", "-DHOTRACK_BUILD_EXAMPLES=OFF",
                "-DHOTRACK_PYTHON=ON", f"-DPython3_EXECUTABLE={sys.executable}",
            ] + shlex.split(os.environ.get("HOTRACK_CMAKE_ARGS", ""))
            subprocess.run(configure, check=True)
        subprocess.run(["cmake", "--build", build_dir, "--target", "hotrack_python", "-j", jobs],
                       check=True)
        stage = os.path.join(os.path.abspath(self.build_temp), "stage")
        shutil.rmtree(stage, ignore_errors=True)
        subprocess.run(["cmake", "--install", build_dir, "--component", "python", "--prefix",
                        stage], check=True)
        modules = glob.glob(os.path.join(stage, "**", "hotrack", "_hotrack*.so"), recursive=True)
        if len(modules) != 1:
            raise RuntimeError(f"expected one installed hotrack/_hotrack*.so in {stage}, "
                               f"found {modules}")
        target = self.get_ext_fullpath(ext.name)
        package_dir = os.path.dirname(target)
        os.makedirs(package_dir, exist_ok=True)
        shutil.copy2(modules[0], target)
        # The shared library, found through the module's $ORIGIN RPATH.
        libs = [p for p in glob.glob(os.path.join(build_dir, "lib", "libhotrack.so.*"))
                if re.search(r"libhotrack\.so\.\d+$", p)]
        if not libs:
            raise RuntimeError(f"libhotrack.so.<major> not found in {build_dir}/lib")
        shutil.copy2(os.path.realpath(libs[0]), os.path.join(package_dir, os.path.basename(libs[0])))
        # The trained forests, the tracker's default part classifier.
        forest_src = os.path.join(ROOT, "models", "forest")
        if os.path.isdir(forest_src):
            forest_dst = os.path.join(package_dir, "forest")
            os.makedirs(forest_dst, exist_ok=True)
            for f in glob.glob(os.path.join(forest_src, "*.htf")) + glob.glob(
                    os.path.join(forest_src, "*.md")):
                shutil.copy2(f, forest_dst)


setup(
    version=version(),
    ext_modules=[CMakeExtension("hotrack._hotrack")],
    cmdclass={"build_ext": CMakeBuild},
    zip_safe=False,
)
