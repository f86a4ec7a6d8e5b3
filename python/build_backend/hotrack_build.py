"""The PEP 517 build backend of the hotrack package (the repository's pyproject.toml names it).

Why a backend of our own: the package is a CMake build, Debian 12 has no scikit-build-core, and
the machines this project runs on reach no Python package index, so a backend that pip has to
fetch (setuptools, wheel) makes `pip install .` fail in a fresh virtual environment. This one is
the standard library only: it runs the project's CMake build (the library and the bindings,
nothing else), stages `cmake --install --component python`, and zips the wheel itself.

The wheel holds hotrack/ (the pure-Python files, the extension _hotrack with RPATH $ORIGIN
first), a copy of the shared library (its SONAME, libhotrack.so.0.3) beside the extension, the shipped forests in
hotrack/forest (which hotrack/__init__.py hands to the library through HOTRACK_FOREST_DIR), and
the licence. It is built for this interpreter and the Debian libraries it links (OpenCV,
Highway): a linux_<arch> wheel, not a portable manylinux one.

Settings, as `pip install . --config-settings KEY=VALUE` or the environment:
  build-dir   / HOTRACK_CMAKE_BUILD_DIR  the CMake build directory, reused when it holds a
              CMakeCache.txt (default: <repository>/build-wheel, or a temporary one when the
              repository cannot be written)
  cmake-args  / HOTRACK_CMAKE_ARGS       extra configure arguments (shell words)
  jobs        / HOTRACK_BUILD_JOBS       parallel build jobs (default: the CPU count)
"""

import base64
import csv
import hashlib
import io
import os
import re
import shlex
import shutil
import subprocess
import sys
import sysconfig
import tarfile
import tempfile
import zipfile

try:
    import tomllib
except ImportError:  # Python < 3.11
    try:
        import tomli as tomllib
    except ImportError:
        tomllib = None

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PACKAGE_SOURCE = os.path.join(ROOT, "python", "hotrack")


def _project():
    """The [project] table of pyproject.toml, with the version from include/hotrack/version.h."""
    if tomllib is None:
        raise RuntimeError("hotrack's build backend needs Python >= 3.11 (tomllib) or tomli")
    with open(os.path.join(ROOT, "pyproject.toml"), "rb") as f:
        project = dict(tomllib.load(f)["project"])
    with open(os.path.join(ROOT, "include", "hotrack", "version.h")) as f:
        match = re.search(r'#define HOTRACK_VERSION_STRING "([^"]+)"', f.read())
    if not match:
        raise RuntimeError("include/hotrack/version.h: no HOTRACK_VERSION_STRING")
    project["version"] = match.group(1)
    return project


def _metadata_text(project):
    """Core metadata 2.1 (the METADATA file) from the [project] table."""
    lines = [
        "Metadata-Version: 2.1",
        f"Name: {project['name']}",
        f"Version: {project['version']}",
        f"Summary: {project.get('description', '')}",
    ]
    licence = project.get("license", {})
    if "text" in licence:
        lines.append(f"License: {licence['text']}")
    if "requires-python" in project:
        lines.append(f"Requires-Python: {project['requires-python']}")
    for classifier in project.get("classifiers", []):
        lines.append(f"Classifier: {classifier}")
    for requirement in project.get("dependencies", []):
        lines.append(f"Requires-Dist: {requirement}")
    for extra, requirements in project.get("optional-dependencies", {}).items():
        lines.append(f"Provides-Extra: {extra}")
        for requirement in requirements:
            lines.append(f'Requires-Dist: {requirement}; extra == "{extra}"')
    readme = project.get("readme")
    body = ""
    if isinstance(readme, str):
        lines.append("Description-Content-Type: text/markdown")
        with open(os.path.join(ROOT, readme), encoding="utf-8") as f:
            body = f.read()
    return "\n".join(lines) + "\n\n" + body


def _tag():
    """The wheel tag of this interpreter: cpXY-cpXY<flags>-<platform>."""
    python = f"cp{sys.version_info[0]}{sys.version_info[1]}"
    abi = python + getattr(sys, "abiflags", "")
    platform = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    return f"{python}-{abi}-{platform}"


def _dist_info_name(project):
    return f"{project['name']}-{project['version']}.dist-info"


def _write_dist_info(directory, project):
    dist_info = os.path.join(directory, _dist_info_name(project))
    os.makedirs(dist_info, exist_ok=True)
    with open(os.path.join(dist_info, "METADATA"), "w", encoding="utf-8") as f:
        f.write(_metadata_text(project))
    with open(os.path.join(dist_info, "WHEEL"), "w") as f:
        f.write("Wheel-Version: 1.0\nGenerator: hotrack_build\nRoot-Is-Purelib: false\n"
                f"Tag: {_tag()}\n")
    with open(os.path.join(dist_info, "top_level.txt"), "w") as f:
        f.write("hotrack\n")
    shutil.copy2(os.path.join(ROOT, "LICENSE"), os.path.join(dist_info, "LICENSE"))
    return os.path.basename(dist_info)


def _setting(config_settings, key, env):
    value = (config_settings or {}).get(key)
    return value if value else os.environ.get(env, "")


def _build_dir(config_settings):
    chosen = _setting(config_settings, "build-dir", "HOTRACK_CMAKE_BUILD_DIR")
    if chosen:
        return os.path.abspath(chosen)
    default = os.path.join(ROOT, "build-wheel")
    try:
        os.makedirs(default, exist_ok=True)
        probe = tempfile.NamedTemporaryFile(dir=default)
        probe.close()
        return default
    except OSError:
        return tempfile.mkdtemp(prefix="hotrack-build-")


def _build_env():
    """The environment for CMake and the compiler: without pip's build isolation, whose
    PYTHONPATH (and sitecustomize) hides the system's site-packages, where Debian's numpy and
    pybind11 are, from any Python that CMake starts."""
    env = dict(os.environ)
    for key in ("PYTHONPATH", "PYTHONNOUSERSITE", "PYTHONHOME", "PYTHONSAFEPATH"):
        env.pop(key, None)
    return env


def _python_for_cmake(env):
    """This interpreter when it (outside the isolation) imports numpy, which FindPython3's NumPy
    component needs; else the interpreter the virtual environment was made from (the same
    version and ABI, so the module built is the same)."""
    candidates = [sys.executable, getattr(sys, "_base_executable", sys.executable)]
    for python in candidates:
        probe = subprocess.run([python, "-c", "import numpy"], env=env, capture_output=True)
        if probe.returncode == 0:
            return python
    raise RuntimeError("hotrack_build: numpy is needed to build the bindings and neither "
                       f"{' nor '.join(dict.fromkeys(candidates))} imports it (Debian: apt-get "
                       "install python3-numpy, and make the venv with --system-site-packages)")


def _run(command, env):
    print("hotrack_build:", " ".join(shlex.quote(c) for c in command), file=sys.stderr, flush=True)
    subprocess.run(command, check=True, env=env)


def _cmake_build(config_settings, stage):
    """Builds the module with CMake and stages the python component; returns the build dir."""
    if shutil.which("cmake") is None:
        raise RuntimeError("hotrack_build: cmake not found (Debian: apt-get install cmake; "
                           "scripts/setup.sh installs everything the build needs)")
    build_dir = _build_dir(config_settings)
    jobs = _setting(config_settings, "jobs", "HOTRACK_BUILD_JOBS") or str(os.cpu_count() or 1)
    env = _build_env()
    if not os.path.exists(os.path.join(build_dir, "CMakeCache.txt")):
        _run(["cmake", "-S", ROOT, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release",
              "-DHOTRACK_BUILD_TESTS=OFF", "-DHOTRACK_BUILD_BENCHMARKS=OFF",
              "-DHOTRACK_BUILD_TOOLS=OFF", "-DHOTRACK_BUILD_EXAMPLES=OFF",
              "-DHOTRACK_PYTHON=ON", f"-DPython3_EXECUTABLE={_python_for_cmake(env)}"]
             + shlex.split(_setting(config_settings, "cmake-args", "HOTRACK_CMAKE_ARGS")), env)
    _run(["cmake", "--build", build_dir, "--target", "hotrack_python", "-j", jobs], env)
    _run(["cmake", "--install", build_dir, "--component", "python", "--prefix", stage], env)
    return build_dir


def _wheel_files(build_dir, stage):
    """(path in the wheel, file on disk) for everything but the dist-info."""
    modules = []
    for directory, _, names in os.walk(stage):
        if os.path.basename(directory) == "hotrack":
            modules += [os.path.join(directory, n) for n in names if n.startswith("_hotrack")]
    if len(modules) != 1:
        raise RuntimeError(f"hotrack_build: expected one installed hotrack/_hotrack*.so under "
                           f"{stage}, found {modules}")
    package = os.path.dirname(modules[0])
    files = [(f"hotrack/{n}", os.path.join(package, n)) for n in sorted(os.listdir(package))]
    # The shared library, found through the module's $ORIGIN RPATH.
    lib_dir = os.path.join(build_dir, "lib")
    libs = [n for n in os.listdir(lib_dir) if _is_soname(lib_dir, n)] \
        if os.path.isdir(lib_dir) else []
    if len(libs) != 1:
        raise RuntimeError(f"hotrack_build: expected one libhotrack SONAME link in {lib_dir}, "
                           f"found {libs}")
    files.append((f"hotrack/{libs[0]}", os.path.realpath(os.path.join(lib_dir, libs[0]))))
    # The trained forests, the tracker's default part classifier.
    forest = os.path.join(ROOT, "models", "forest")
    if os.path.isdir(forest):
        for name in sorted(os.listdir(forest)):
            if name.endswith((".htf", ".md")):
                files.append((f"hotrack/forest/{name}", os.path.join(forest, name)))
    return files


def _is_soname(lib_dir, name):
    """libhotrack.so.<ABI>: the symlink named as the SONAME (libhotrack.so.0.3 before 1.0,
    libhotrack.so.<major> after) of the library libhotrack.so points at now, not the fully
    versioned file, the development link, or a link an older build left."""
    path = os.path.join(lib_dir, name)
    current = os.path.realpath(os.path.join(lib_dir, "libhotrack.so"))
    return (re.fullmatch(r"libhotrack\.so\.\d+(\.\d+)?", name) is not None
            and os.path.islink(path) and os.path.realpath(path) == current)


def _record_line(arcname, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return [arcname, f"sha256={digest}", str(len(data))]


def _zip_wheel(path, files, dist_info_dir, dist_info_name):
    record = []
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as wheel:
        entries = list(files) + [
            (f"{dist_info_name}/{n}", os.path.join(dist_info_dir, n))
            for n in sorted(os.listdir(dist_info_dir)) if n != "RECORD"]
        for arcname, source in entries:
            with open(source, "rb") as f:
                data = f.read()
            info = zipfile.ZipInfo(arcname, date_time=(2020, 1, 1, 0, 0, 0))
            info.external_attr = (os.stat(source).st_mode & 0o777 | 0o100000) << 16
            info.compress_type = zipfile.ZIP_DEFLATED
            wheel.writestr(info, data)
            record.append(_record_line(arcname, data))
        text = io.StringIO()
        writer = csv.writer(text, lineterminator="\n")
        writer.writerows(record + [[f"{dist_info_name}/RECORD", "", ""]])
        wheel.writestr(f"{dist_info_name}/RECORD", text.getvalue())


# --- PEP 517 hooks ---------------------------------------------------------------------------

def get_requires_for_build_wheel(config_settings=None):
    return []


def get_requires_for_build_sdist(config_settings=None):
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    return _write_dist_info(metadata_directory, _project())


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    project = _project()
    with tempfile.TemporaryDirectory(prefix="hotrack-wheel-") as scratch:
        stage = os.path.join(scratch, "stage")
        build_dir = _cmake_build(config_settings, stage)
        files = _wheel_files(build_dir, stage)
        dist_info_name = _write_dist_info(scratch, project)
        name = f"{project['name']}-{project['version']}-{_tag()}.whl"
        _zip_wheel(os.path.join(wheel_directory, name), files,
                   os.path.join(scratch, dist_info_name), dist_info_name)
    return name


def _source_files():
    """The repository's tracked files (git), or every file but build output without git."""
    try:
        listed = subprocess.run(["git", "-C", ROOT, "ls-files", "-z"], check=True,
                                capture_output=True).stdout.decode().split("\0")
        return [p for p in listed if p and os.path.isfile(os.path.join(ROOT, p))]
    except (OSError, subprocess.CalledProcessError):
        files = []
        for directory, dirs, names in os.walk(ROOT):
            rel = os.path.relpath(directory, ROOT)
            dirs[:] = [d for d in dirs if not (rel == "." and (d.startswith("build") or d == ".git"))]
            files += [os.path.normpath(os.path.join(rel, n)) for n in names]
        return files


def build_sdist(sdist_directory, config_settings=None):
    project = _project()
    base = f"{project['name']}-{project['version']}"
    name = f"{base}.tar.gz"
    with tarfile.open(os.path.join(sdist_directory, name), "w:gz", format=tarfile.PAX_FORMAT) as tar:
        for rel in sorted(_source_files()):
            tar.add(os.path.join(ROOT, rel), arcname=f"{base}/{rel}", recursive=False)
        metadata = _metadata_text(project).encode("utf-8")
        info = tarfile.TarInfo(f"{base}/PKG-INFO")
        info.size = len(metadata)
        tar.addfile(info, io.BytesIO(metadata))
    return name
