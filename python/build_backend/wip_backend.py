"""The build backend of the wip Python package (PEP 517; pyproject.toml's build-system): the
project's own CMake builds the extension `_wip` for the interpreter that runs this backend, and the
wheel is the package python/wip/ (its stubs `_wip.pyi` and `py.typed` included) with that extension.

Standard library only, so that `pip install --no-build-isolation .` and `python3 -m build
--no-isolation` work offline in any interpreter that has pip and NumPy (Debian's, a virtual
environment, pyenv, conda), without setuptools or wheel. The version is CMake's project version,
read from CMakeLists.txt: one number for the library, the program and the package.

Which build tree (no second compile from nothing):
  - WIP_BUILD_DIR, when set: a configured build tree (relative paths from the source root) whose
    `_wip` target is built there; it must have been configured for an interpreter of the same ABI
    (extension suffix) as this one, else the build stops with one line saying so;
  - else build/, when it is configured with the Python module for an interpreter of this ABI
    (what scripts/build.sh leaves);
  - else its own tree build-python-TAG/ (TAG the wheel's, e.g. cp311-cp311-linux_x86_64), beside
    build/, configured for this interpreter with the library only (no tests, CLI or benchmarks);
    ccache, where installed, makes its compile of the library mostly cache hits (CMakeLists.txt).
Only the targets `_wip` and `wip_python_files` are built, with CMake's default parallelism
(CMAKE_BUILD_PARALLEL_LEVEL sets it).
"""
import base64
import csv
import hashlib
import io
import os
import re
import shutil
import subprocess
import sys
import sysconfig
import tarfile
import zipfile

_ROOT = os.path.abspath(os.getcwd())  # PEP 517: hooks run in the source tree's root
_PY_FILES = ("__init__.py", "_kwargs.py", "_summaries.py", "_wip.pyi", "py.typed")


class BuildError(SystemExit):
    """One line on stderr and a failed build: what is missing and what to do."""

    def __init__(self, message):
        print(f"wip build: {message}", file=sys.stderr, flush=True)
        super().__init__(1)


def _version():
    """CMake's project version (CMakeLists.txt `project(wip VERSION X.Y.Z ...)`)."""
    with open(os.path.join(_ROOT, "CMakeLists.txt"), encoding="utf-8") as f:
        m = re.search(r"project\(\s*wip\s+VERSION\s+([0-9][0-9A-Za-z.]*)", f.read())
    if not m:
        raise BuildError("no `project(wip VERSION ...)` in CMakeLists.txt")
    return m.group(1)


def _project():
    """pyproject.toml's [project] table: name, description, requires-python, dependencies."""
    path = os.path.join(_ROOT, "pyproject.toml")
    try:
        import tomllib  # Python 3.11
    except ImportError:
        tomllib = None
    if tomllib is not None:
        with open(path, "rb") as f:
            return tomllib.load(f)["project"]
    # Before 3.11: the table's simple `key = "text"` and `key = ["a", "b"]` lines.
    table, inside = {}, False
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.strip()
            if line.startswith("["):
                inside = line == "[project]"
            elif inside and "=" in line:
                key, value = (s.strip() for s in line.split("=", 1))
                items = re.findall(r'"([^"]*)"', value)
                table[key] = items if value.startswith("[") else (items[0] if items else value)
    return table


def _tag():
    """The wheel's tag for this interpreter: cp311-cp311-linux_x86_64."""
    impl = {"cpython": "cp"}.get(sys.implementation.name, sys.implementation.name)
    version = f"{sys.version_info[0]}{sys.version_info[1]}"
    soabi = sysconfig.get_config_var("SOABI") or ""
    abi = f"{impl}{version}" + ("d" if "d" in getattr(sys, "abiflags", "") else "")
    if impl != "cp" and soabi:
        abi = soabi.replace("-", "_").replace(".", "_")
    platform = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    return f"{impl}{version}", abi, platform


def _check_interpreter():
    """NumPy with its C headers and Python's own headers, else one line naming the interpreter."""
    try:
        import numpy
    except ImportError:
        raise BuildError(f"{sys.executable} has no NumPy: install it into that interpreter "
                         "(Debian's python3: apt-get install python3-numpy), or, if it has NumPy, "
                         "run pip with --no-build-isolation (an isolated build does not see it)") from None
    header = os.path.join(numpy.get_include(), "numpy", "arrayobject.h")
    if not os.path.exists(header):
        raise BuildError(f"{sys.executable}'s NumPy has no C headers ({header})")
    python_h = os.path.join(sysconfig.get_paths()["include"], "Python.h")
    if not os.path.exists(python_h):
        raise BuildError(f"{sys.executable} has no Python.h ({python_h}): install its development "
                         "headers (Debian: python3-dev)")


def _cache(build_dir):
    """The CMakeCache.txt entries of a build tree ({} where it is not configured)."""
    entries = {}
    try:
        with open(os.path.join(build_dir, "CMakeCache.txt"), encoding="utf-8") as f:
            for line in f:
                m = re.match(r"([A-Za-z_0-9]+):[A-Z]+=(.*)", line.rstrip("\n"))
                if m:
                    entries[m.group(1)] = m.group(2)
    except OSError:
        pass
    return entries


def _suffix_of(python):
    """The extension suffix of another interpreter (None where it does not run)."""
    try:
        return subprocess.run([python, "-c", "import sysconfig; "
                               "print(sysconfig.get_config_var('EXT_SUFFIX'))"],
                              capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return None


def _reusable(build_dir):
    """Why a build tree cannot build this interpreter's extension ('' where it can)."""
    cache = _cache(build_dir)
    if not cache:
        return f"{build_dir} is not a configured CMake build tree (no CMakeCache.txt)"
    if cache.get("WIP_SANITIZE", "OFF").upper() in ("ON", "TRUE", "1") or \
            cache.get("WIP_PYTHON", "ON").upper() in ("OFF", "FALSE", "0"):
        return f"{build_dir} does not build the Python module (WIP_PYTHON off or WIP_SANITIZE on)"
    if not os.path.isdir(os.path.join(build_dir, "python", "CMakeFiles", "_wip.dir")):
        return f"{build_dir} has no _wip target (Python, NumPy or pybind11 not found there)"
    # FindPython's interpreter (python/CMakeLists.txt sets Python_EXECUTABLE as a plain variable).
    python = cache.get("Python_EXECUTABLE") or cache.get("_Python_EXECUTABLE", "")
    theirs, ours = _suffix_of(python), sysconfig.get_config_var("EXT_SUFFIX")
    if theirs != ours:
        return (f"{build_dir} builds the module for {python} ({theirs}), not for "
                f"{sys.executable} ({ours})")
    return ""


def _run(command):
    print("wip build:", " ".join(command), file=sys.stderr, flush=True)
    try:
        subprocess.run(command, check=True, stdout=sys.stderr)
    except FileNotFoundError:
        raise BuildError(f"{command[0]} not found (Debian: apt-get install cmake ninja-build)") \
            from None
    except subprocess.CalledProcessError as e:
        raise BuildError(f"`{' '.join(command)}` failed with status {e.returncode}") from None


def _build_tree():
    """The build tree to build `_wip` in (module docstring), configured."""
    given = os.environ.get("WIP_BUILD_DIR")
    if given:
        build_dir = os.path.join(_ROOT, given)
        why = _reusable(build_dir)
        if why:
            raise BuildError(f"WIP_BUILD_DIR: {why}")
        return build_dir
    default = os.path.join(_ROOT, "build")
    if not _reusable(default):
        return default
    # Beside build/, not inside it: at the same depth the compile commands' relative paths are
    # build/'s, so ccache (CCACHE_BASEDIR, CMakeLists.txt) finds the library build/ compiled.
    build_dir = os.path.join(_ROOT, "build-python-" + "-".join(_tag()))
    if not _cache(build_dir):
        generator = ["-G", "Ninja"] if shutil.which("ninja") else []
        _run(["cmake", "-S", _ROOT, "-B", build_dir, *generator, "-DCMAKE_BUILD_TYPE=Release",
              f"-DPython_EXECUTABLE={sys.executable}", "-DWIP_PYTHON=ON", "-DWIP_BUILD_TESTS=OFF",
              "-DWIP_BUILD_CLI=OFF", "-DWIP_BUILD_BENCH=OFF"])
    why = _reusable(build_dir)
    if why:
        raise BuildError(why)
    return build_dir


def _extension():
    """Builds `_wip` for this interpreter; returns the path of the extension module."""
    _check_interpreter()
    build_dir = _build_tree()
    _run(["cmake", "--build", build_dir, "--target", "_wip", "wip_python_files"])
    path = os.path.join(build_dir, "python", "wip", "_wip" + sysconfig.get_config_var("EXT_SUFFIX"))
    if not os.path.isfile(path):
        raise BuildError(f"the build left no {path}")
    return path


def _metadata():
    p = _project()
    lines = ["Metadata-Version: 2.1", f"Name: {p['name']}", f"Version: {_version()}"]
    if p.get("description"):
        lines.append(f"Summary: {p['description']}")
    if p.get("requires-python"):
        lines.append(f"Requires-Python: {p['requires-python']}")
    lines += [f"Requires-Dist: {d}" for d in p.get("dependencies", [])]
    return "\n".join(lines) + "\n"


def _dist_info():
    return f"{_project()['name']}-{_version()}.dist-info"


def _wheel_file():
    return ("Wheel-Version: 1.0\nGenerator: wip_backend\nRoot-Is-Purelib: false\n"
            f"Tag: {'-'.join(_tag())}\n")


def _record_hash(data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"sha256={digest}"


# ---- PEP 517 hooks --------------------------------------------------------------------------
def get_requires_for_build_wheel(config_settings=None):
    return []


def get_requires_for_build_sdist(config_settings=None):
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    info = os.path.join(metadata_directory, _dist_info())
    os.makedirs(info, exist_ok=True)
    with open(os.path.join(info, "METADATA"), "w", encoding="utf-8") as f:
        f.write(_metadata())
    with open(os.path.join(info, "WHEEL"), "w", encoding="utf-8") as f:
        f.write(_wheel_file())
    return _dist_info()


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    """The wheel: wip/ (the Python files, stubs, py.typed, the extension) and its dist-info."""
    extension = _extension()
    files = [(f"wip/{name}", os.path.join(_ROOT, "python", "wip", name)) for name in _PY_FILES]
    files.append(("wip/" + os.path.basename(extension), extension))
    info = _dist_info()
    name = f"{_project()['name']}-{_version()}-{'-'.join(_tag())}.whl"
    os.makedirs(wheel_directory, exist_ok=True)
    records = []
    with zipfile.ZipFile(os.path.join(wheel_directory, name), "w", zipfile.ZIP_DEFLATED) as whl:
        def add(arcname, data):
            whl.writestr(zipfile.ZipInfo(arcname, date_time=(1980, 1, 1, 0, 0, 0)), data,
                         zipfile.ZIP_DEFLATED)
            records.append((arcname, _record_hash(data), str(len(data))))
        for arcname, source in files:
            with open(source, "rb") as f:
                add(arcname, f.read())
        add(f"{info}/METADATA", _metadata().encode())
        add(f"{info}/WHEEL", _wheel_file().encode())
        add(f"{info}/top_level.txt", b"wip\n")
        out = io.StringIO()
        writer = csv.writer(out, lineterminator="\n")
        writer.writerows(records + [(f"{info}/RECORD", "", "")])
        whl.writestr(zipfile.ZipInfo(f"{info}/RECORD", date_time=(1980, 1, 1, 0, 0, 0)),
                     out.getvalue(), zipfile.ZIP_DEFLATED)
    return name


def _source_files():
    """The tracked files (git ls-files), else every file but build trees, out/ and .git."""
    try:
        listed = subprocess.run(["git", "ls-files", "-z"], cwd=_ROOT, capture_output=True,
                                check=True).stdout.decode().split("\0")
        return sorted(f for f in listed if f and os.path.isfile(os.path.join(_ROOT, f)))
    except (OSError, subprocess.CalledProcessError):
        found = []
        for top, dirs, names in os.walk(_ROOT):
            rel = os.path.relpath(top, _ROOT)
            dirs[:] = [d for d in dirs if not (rel == "." and (d.startswith("build") or d in
                                                               ("out", ".git")))
                       and d != "__pycache__"]
            found += [os.path.normpath(os.path.join(rel, n)) for n in names]
        return sorted(found)


def build_sdist(sdist_directory, config_settings=None):
    base = f"{_project()['name']}-{_version()}"
    name = f"{base}.tar.gz"
    os.makedirs(sdist_directory, exist_ok=True)
    path = os.path.join(sdist_directory, name)
    with tarfile.open(path, "w:gz", format=tarfile.PAX_FORMAT) as tar:
        for rel in _source_files():
            tar.add(os.path.join(_ROOT, rel), arcname=f"{base}/{rel}", recursive=False)
        info = tarfile.TarInfo(f"{base}/PKG-INFO")
        data = _metadata().encode()
        info.size = len(data)
        tar.addfile(info, io.BytesIO(data))
    return name
