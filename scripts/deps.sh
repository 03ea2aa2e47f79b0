#!/usr/bin/env bash
# Installs the Debian packages that mobshift's build, tests and demo need.
# Idempotent: a package already installed is skipped, and apt-get runs only when
# something is missing. Set MS_DEPS_EXTRA to add packages of your own.
set -euo pipefail

packages=(
  cmake make gcc pkg-config      # build
  libfyaml-dev                   # configuration files (YAML 1.2, file:line:col)
  libsqlite3-dev                 # results store
  libcmocka-dev                  # unit tests
  gnuplot-nox                    # report plots (mobshift report runs gnuplot)
  chromium fonts-dejavu-core     # tests/cli/report.sh: the report in headless Chromium
  clang libclang-rt-14-dev       # libFuzzer and sanitizers for the fuzz targets
  openmpi-bin libopenmpi-dev sqlite3 # make mpi (mpirun); the plan tests compare stores
  python3 python3-numpy python3-pandas python3-pytest python3-pip # python/ package and its tests
  help2man bash-completion       # man pages from --help; completion installed with the tool
)
# shellcheck disable=SC2206
packages+=(${MS_DEPS_EXTRA:-})

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "deps.sh: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "deps.sh: need root (or sudo) to install: ${missing[*]}" >&2; exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
