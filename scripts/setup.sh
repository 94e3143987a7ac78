#!/usr/bin/env bash
# Installs the Debian 12 packages wip needs, only those that are missing; quiet when all are present.
# Run as root (or with sudo). Idempotent.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config ccache
  libeigen3-dev libceres-dev libnlopt-cxx-dev libboost-dev libfmt-dev
  libcli11-dev libtomlplusplus-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev libginac-dev libhwy-dev
  libopenmpi-dev openmpi-bin
  python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest python3-matplotlib
)
# The test command's set-up (WIP_SETUP_DOCS=1, scripts/test.sh): the reference documentation
# (Doxygen, Sphinx), the tutorial notebook's Jupyter, and the package tests' venv, pip and build.
if [[ "${WIP_SETUP_DOCS:-0}" == 1 ]]; then
  packages+=(doxygen python3-sphinx python3-nbconvert python3-ipykernel python3-build python3-venv
             python3-pip)
fi
# The report's PDF: pdflatex with pgfplots, latexmk, and Latin Modern (T1-encoded Type 1 fonts).
if [[ "${WIP_NO_TEX:-0}" != 1 ]]; then
  packages+=(texlive-latex-base texlive-latex-recommended texlive-pictures texlive-latex-extra latexmk
             lmodern)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  if [[ $(id -u) -ne 0 ]]; then SUDO=sudo; else SUDO=; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
