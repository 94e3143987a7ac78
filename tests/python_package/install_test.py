"""The package installed as a user installs it (CTest python.package_venv, python.package_wheel):
into a fresh virtual environment (--system-site-packages, for NumPy), `pip install
--no-build-isolation --no-index` of the source tree (venv) or of the wheel (wheel: built by
`python -m build --no-isolation --wheel` and by `pip wheel`, which must give the same bytes),
reusing the build tree through WIP_BUILD_DIR so that nothing is compiled a second time; then
`import wip` from a directory outside the source and build trees, with no PYTHONPATH, must find
the installed package (not build/python, not a system-wide copy) with its stubs and py.typed,
and a few calls must give the closed forms of docs/ERRATA.md.

    python3 install_test.py venv|wheel SOURCE_DIR BUILD_DIR WORK_DIR VERSION
"""
import os
import shutil
import subprocess
import sys
import tempfile
import time
import zipfile

mode, version = sys.argv[1], sys.argv[5]
source, build, work = (os.path.abspath(p) for p in sys.argv[2:5])
# Nothing from the caller's environment may make the import succeed for another reason.
env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME",
                                                         "PIP_REQUIRE_VIRTUALENV")}
env.update(WIP_BUILD_DIR=build, PIP_DISABLE_PIP_VERSION_CHECK="1",
           PIP_NO_INPUT="1")
PIP = ["-m", "pip", "--no-cache-dir"]
INSTALL = ["install", "--no-build-isolation", "--no-index"]

# What the installed module must compute (run from a directory outside both trees): ERRATA.md 2.5,
# the PID threshold k3_max = k2 (k1 S - zeta/2 - 1) with S = 1/rho + rho (1 + 2/zeta) = 5.24 at the
# paper's PID case (1.5, 0.2), and a trajectory that starts where asked and has the asked samples.
CHECK = f"""
import math, os, sys
import wip
here = os.path.dirname(wip.__file__)
assert here.startswith(sys.prefix + os.sep), (here, sys.prefix)  # the environment's, no other
for name in ("_wip.pyi", "py.typed", "__init__.py"):
    assert os.path.isfile(os.path.join(here, name)), name
assert wip.__version__ == {version!r}, wip.__version__
r = wip.rh()
S = 1 / 0.2 + 0.2 * (1 + 2 / 10)
assert math.isclose(r.k3_max, 0.2 * (1.5 * S - 10 / 2 - 1), rel_tol=1e-12), r.k3_max
assert r.hurwitz is True
s = wip.simulate(alpha0=0.3, tau=5.0, dt_out=0.5)
assert s.states.shape == (11, 5) and s.tau[0] == 0.0 and s.tau[-1] == 5.0, s.states.shape
assert s.states[0, 0] == 0.3
print("installed wip", wip.__version__, "at", here)
"""


def run(*command, cwd=None):
    subprocess.run(command, check=True, env=env, cwd=cwd)


def fresh_venv(name):
    path = os.path.join(work, name)
    shutil.rmtree(path, ignore_errors=True)
    # Debian's pip, from the system site-packages the environment sees, installs into it as its
    # own would (sys.prefix); --without-pip saves ensurepip's 5 s of copying pip in.
    run(sys.executable, "-m", "venv", "--system-site-packages", "--without-pip", path)
    return os.path.join(path, "bin", "python")


def check(python):
    with tempfile.TemporaryDirectory() as outside:  # not the source tree, not the build tree
        run(python, "-c", CHECK, cwd=outside)


os.makedirs(work, exist_ok=True)
start = time.monotonic()
python = fresh_venv(f"venv-{mode}")
if mode == "venv":
    run(python, *PIP, *INSTALL, source)
    print(f"pip install . took {time.monotonic() - start:.1f} s (venv included)")
elif mode == "wheel":
    # The wheel by `python -m build` and by `pip wheel`: the same bytes (the backend writes the
    # members in one order with one date), so either frontend hands on the same file.
    dist, dist_pip = os.path.join(work, "dist"), os.path.join(work, "dist-pip")
    for d in (dist, dist_pip):
        shutil.rmtree(d, ignore_errors=True)
    run(python, "-m", "build", "--no-isolation", "--wheel", "--outdir", dist, source)
    run(python, *PIP, "wheel", "--no-build-isolation", "--no-index", "--no-deps", "-w", dist_pip,
        source)
    wheels = os.listdir(dist)
    assert len(wheels) == 1 and wheels[0].startswith(f"wip-{version}-"), wheels
    assert os.listdir(dist_pip) == wheels, (os.listdir(dist_pip), wheels)
    wheel = os.path.join(dist, wheels[0])
    with open(wheel, "rb") as a, open(os.path.join(dist_pip, wheels[0]), "rb") as b:
        assert a.read() == b.read(), "python -m build and pip wheel gave different wheels"
    with zipfile.ZipFile(wheel) as z:
        names = set(z.namelist())
    for name in ("wip/__init__.py", "wip/_wip.pyi", "wip/py.typed",
                 f"wip-{version}.dist-info/RECORD"):
        assert name in names, (name, sorted(names))
    assert any(n.startswith("wip/_wip.") and n.endswith(".so") for n in names), sorted(names)
    print(f"wheel {wheels[0]}: {os.path.getsize(wheel) / 1e6:.1f} MB, built in "
          f"{time.monotonic() - start:.1f} s (venv included)")
    run(python, *PIP, *INSTALL, wheel)
else:
    sys.exit(f"mode {mode!r}: venv or wheel")
check(python)
print(f"{mode}: {time.monotonic() - start:.1f} s")
