"""What the package's build and set-up say when they cannot install (CTest python.package_refusals):
one line naming the interpreter or the build tree and what is missing, and a failed status, never
a traceback or a half-installed package.
  - the build backend, run by an interpreter without NumPy (a virtual environment without the
    system site-packages): `wip build: PYTHON has no NumPy: ...`;
  - the backend given WIP_BUILD_DIR that is not a configured build tree: `wip build: WIP_BUILD_DIR:
    DIR is not a configured CMake build tree (no CMakeCache.txt)`;
  - scripts/install_python.sh with WIP_PYTHON naming that interpreter: `wip: PYTHON has no NumPy:
    ...`, status 1, nothing installed.

    python3 refusals_test.py SOURCE_DIR WORK_DIR
"""
import os
import shutil
import subprocess
import sys

source, work = (os.path.abspath(p) for p in sys.argv[1:3])
env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "WIP_BUILD_DIR",
                                                         "WIP_PYTHON")}
bare = os.path.join(work, "venv-bare")
shutil.rmtree(bare, ignore_errors=True)
subprocess.run([sys.executable, "-m", "venv", "--without-pip", bare], check=True)
bare_python = os.path.join(bare, "bin", "python")
assert subprocess.run([bare_python, "-c", "import numpy"], capture_output=True).returncode != 0

BUILD = ("import sys; sys.path.insert(0, 'python/build_backend'); import wip_backend; "
         "wip_backend.build_wheel(sys.argv[1])")


def refused(command, extra_env, expected):
    r = subprocess.run(command, cwd=source, env={**env, **extra_env}, capture_output=True,
                       text=True)
    lines = [line for line in r.stderr.splitlines() if line.strip()]
    assert r.returncode == 1, (command, r.returncode, r.stderr)
    assert len(lines) == 1 and expected in lines[0], (command, r.stderr)
    assert "Traceback" not in r.stderr and not os.listdir(out), (r.stderr, os.listdir(out))
    print("refused:", lines[0])


out = os.path.join(work, "refused-wheels")
shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)
refused([bare_python, "-c", BUILD, out], {}, f"wip build: {bare_python} has no NumPy: install it")
refused([sys.executable, "-c", BUILD, out], {"WIP_BUILD_DIR": work},
        f"wip build: WIP_BUILD_DIR: {work} is not a configured CMake build tree (no CMakeCache.txt)")
refused(["bash", "scripts/install_python.sh"], {"WIP_PYTHON": bare_python},
        f"wip: {bare_python} has no NumPy: install it there and rerun")
assert not os.path.exists(os.path.join(bare, "lib", f"python{sys.version_info[0]}."
                                       f"{sys.version_info[1]}", "site-packages", "wip"))
