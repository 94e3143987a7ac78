#!/usr/bin/env bash
# Installs the wip Python package into the interpreter $WIP_PYTHON (default: the python3 on the
# PATH: a virtual environment's, pyenv's, conda's or Debian's) with pip, `pip install
# --no-build-isolation .` (pyproject.toml), reusing the build tree $WIP_BUILD_DIR (default build/)
# where it was configured for an interpreter of the same ABI, else building the module for it.
# Where that interpreter lacks NumPy, its headers or pip, one line says so: an interpreter named
# in WIP_PYTHON stops the set-up there; the default python3 falls back, as Debian's own python3
# does (externally managed: pip refuses it), to `cmake --install build --component python` into
# the dist-packages of the interpreter the build was configured for (as root, or with sudo).
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${WIP_BUILD_DIR:-build}
py=${WIP_PYTHON:-python3}
fallback() {  # $1: strict, where an interpreter named in WIP_PYTHON cannot take the package
  if [[ "${1:-}" == strict && -n "${WIP_PYTHON:-}" ]]; then exit 1; fi
  if ! compgen -G "$dir/python/wip/_wip*.so" >/dev/null; then
    echo "wip: the Python module was not built (pybind11 or NumPy missing?)" >&2
    exit 1
  fi
  if [[ $(id -u) -ne 0 ]]; then SUDO=sudo; else SUDO=; fi
  $SUDO cmake --install "$dir" --component python >/dev/null
  echo "wip: installed the module into Debian's python3 with cmake --install (the fallback)"
}
if ! exe=$(command -v "$py"); then
  echo "wip: no interpreter '$py' (WIP_PYTHON)" >&2
  fallback strict
  exit 0
fi
# What the interpreter lacks, in one line ('' when nothing): NumPy, its C headers, Python.h, pip;
# 'externally-managed' for a distribution's interpreter that pip refuses (PEP 668).
problem=$("$exe" - <<'PY' 2>/dev/null || echo "cannot run"
import os, sys, sysconfig
try:
    import numpy
except ImportError:
    print("has no NumPy"); raise SystemExit
if not os.path.exists(os.path.join(numpy.get_include(), "numpy", "arrayobject.h")):
    print("has NumPy without its C headers"); raise SystemExit
if not os.path.exists(os.path.join(sysconfig.get_paths()["include"], "Python.h")):
    print("has no Python.h (its development headers)"); raise SystemExit
if sys.prefix == sys.base_prefix and os.path.exists(  # a virtual environment is never managed
        os.path.join(sysconfig.get_paths()["stdlib"], "EXTERNALLY-MANAGED")):
    print("externally-managed"); raise SystemExit  # pip would refuse it, with or without pip
try:
    import pip  # noqa: F401
except ImportError:
    print("has no pip"); raise SystemExit
PY
)
if [[ "$problem" == externally-managed ]]; then
  echo "wip: $exe is the distribution's python3 (externally managed, pip refuses it)" >&2
  fallback
elif [[ -n "$problem" ]]; then
  if [[ "$py" != "$exe" ]]; then py="$py ($exe)"; fi
  echo "wip: $py $problem: install it there and rerun," \
       "or name another interpreter with WIP_PYTHON=/path/to/python3" >&2
  fallback strict
else
  WIP_BUILD_DIR=$dir PIP_DISABLE_PIP_VERSION_CHECK=1 "$exe" -m pip install --quiet \
    --no-build-isolation --no-index --no-deps .
  echo "wip: installed the module into $exe with pip"
fi
