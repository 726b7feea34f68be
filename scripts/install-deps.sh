#!/usr/bin/env bash
# Installs the Debian packages mpcue needs to build, test and plot. Idempotent: does nothing
# (and needs no network) when everything is already installed.
#   --with-torcs  also TORCS (`torcs`, about 330 MB), the real simulator of the live end-to-end
#                 test; best effort: where it cannot be installed that test skips, saying so.
set -euo pipefail
with_torcs=0
for arg in "$@"; do
  case $arg in
    --with-torcs) with_torcs=1 ;;
    *) echo "usage: $0 [--with-torcs]" >&2; exit 2 ;;
  esac
done
packages=(
  build-essential cmake pkg-config
  libeigen3-dev libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libfmt-dev
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  clang-format clang-tidy valgrind
  python3-numpy python3-scipy
)
# The figures and HTML reports of `mpcue run` (python/mpcue/report/, docs/outputs.md).
packages+=(python3-matplotlib)
# Octave (its exact active-set qp) is the independent oracle of the solver tests.
packages+=(octave)
# The live view (serve --http, docs/live-view.md): its HTTP library, three.js for its 3D view, and
# the browser its test drives (tests/browser/, playwright-core from npm).
packages+=(libcpp-httplib-dev libjs-three chromium)
# The Python package (docs/python.md): its extension (pybind11) and its tests (pytest).
packages+=(python3-dev)
packages+=(pybind11-dev)
packages+=(python3-pytest)
# Sweeps and tuning over many drives (python/mpcue/sweep.py, tune.py): Dask distributed, Optuna.
packages+=(python3-distributed)
packages+=(python3-optuna)
# The Slurm array recipe's test runs on a private one-node Slurm (scripts/slurm-one-node.sh).
packages+=(slurmctld slurmd slurm-client munge)
missing_of() {
  local p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || echo "$p"
  done
}
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
updated=0
apt_install() {
  if [ $updated -eq 0 ]; then "${sudo_cmd[@]}" apt-get update -qq && updated=1; fi
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "$@" >/dev/null
}
mapfile -t missing < <(missing_of "${packages[@]}")
if [ ${#missing[@]} -gt 0 ]; then
  echo "mpcue: installing ${missing[*]}" >&2
  apt_install "${missing[@]}"
fi
# node and npm for the browser test: Debian's, unless some node (>= 20, what playwright-core
# needs) is already there.
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  echo "mpcue: installing nodejs npm (for the browser test)" >&2
  apt_install nodejs npm
fi
if [ $with_torcs -eq 1 ] && [ -n "$(missing_of torcs)" ]; then
  echo "mpcue: installing torcs (for the live end-to-end test)" >&2
  apt_install torcs || echo "mpcue: warning: TORCS could not be installed; the live TORCS test" \
    "(LiveTorcs.*) will skip" >&2
fi
exit 0
