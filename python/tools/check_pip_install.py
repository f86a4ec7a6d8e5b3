"""`pip install .` from the repository into a fresh virtual environment, checked as a user
would (ctest python/pip_install): the package imports from the environment, not from the build,
the library beside it and the wheel's forests are the ones used, and a generated sequence tracks
from outside the repository with the default (forest) classifier.

    python3 check_pip_install.py --build-dir BUILD

BUILD is the CMake build directory the backend reuses (it only builds hotrack_python, which the
suite has built already), so the check costs seconds, not a second library build. The
environment is made with --system-site-packages so that Debian's numpy satisfies the package's
dependency without a package index; pip runs with --no-index to prove nothing is fetched.
"""

import argparse
import os
import subprocess
import sys
import tempfile
import textwrap

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

USER_SCRIPT = textwrap.dedent("""
    import os, sys
    import hotrack
    venv = sys.argv[1]
    where = os.path.dirname(hotrack.__file__)
    assert where.startswith(venv), f"hotrack imported from {where}, not from the venv {venv}"
    native = hotrack._hotrack.__file__
    assert native.startswith(venv), f"hotrack._hotrack from {native}"
    forest = os.environ.get("HOTRACK_FOREST_DIR", "")
    assert forest == os.path.join(where, "forest"), f"HOTRACK_FOREST_DIR is {forest!r}"
    assert os.path.isfile(os.path.join(forest, "hand_arm.htf")), "no forest in the wheel"
    assert any(n.startswith("libhotrack.so.") for n in os.listdir(where)), "no libhotrack beside"
    options = hotrack.BenchmarkOptions()
    options.frames = 5
    hotrack.write_benchmark_sequence(hotrack.BenchmarkSequence.RIGID, "seq", options)
    results = hotrack.track_sequence("seq", tracked_csv="tracked.csv")
    tracked = sum(1 for r in results if r.tracked)
    assert len(results) == 5 and tracked >= 4, f"{tracked} of {len(results)} frames tracked"
    with open("tracked.csv") as f:
        rows = f.read().splitlines()
    assert len(rows) == 6, f"tracked.csv has {len(rows)} lines"
    print(f"pip-installed hotrack {hotrack.__version__} from {where}: {tracked}/5 frames tracked")
""")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build-dir", required=True, help="the CMake build directory to reuse")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="hotrack-pip-") as scratch:
        venv = os.path.join(scratch, "venv")
        subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", venv], check=True)
        python = os.path.join(venv, "bin", "python")
        env = dict(os.environ, HOTRACK_CMAKE_BUILD_DIR=os.path.abspath(args.build_dir),
                   PIP_DISABLE_PIP_VERSION_CHECK="1")
        for key in ("PYTHONPATH", "HOTRACK_FOREST_DIR"):  # nothing from the build tree
            env.pop(key, None)
        subprocess.run([python, "-m", "pip", "install", "--no-index", "-q", ROOT], check=True,
                       env=env, cwd=scratch)
        work = os.path.join(scratch, "user")
        os.makedirs(work)
        subprocess.run([python, "-c", USER_SCRIPT, os.path.realpath(venv)], check=True,
                       env=env, cwd=work)
    return 0


if __name__ == "__main__":
    sys.exit(main())
