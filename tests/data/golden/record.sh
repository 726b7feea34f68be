#!/usr/bin/env bash
# Records the reference outputs that Golden.* (tests/app/test_golden_outputs.cpp) compares
# `mpcue run` against: every STEP-th row of trajectory.csv and the whole metrics.json of three
# runs. Recorded once, before a change that must not alter behaviour (the restructuring of
# issue 10); re-record only for a change that is meant to alter the outputs, and say so in its
# commit. Usage: tests/data/golden/record.sh BUILD_DIR
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../../.." && pwd)"
mpcue="${1:?usage: record.sh BUILD_DIR}/mpcue"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

record() {  # NAME STEP ARGS...
  local name=$1 step=$2
  shift 2
  "$mpcue" run --no-plots "$@" --quiet --out "$tmp/$name"
  mkdir -p "$here/$name"
  awk -v step="$step" 'NR == 1 || (NR - 2) % step == 0' "$tmp/$name/trajectory.csv" \
    >"$here/$name/trajectory.csv"
  cp "$tmp/$name/metrics.json" "$here/$name/metrics.json"
}

cd "$repo"
record double-s-mpc 5 --scenario double-s --algorithm mpc --preprocess side-slip
record double-s-washout 5 --scenario double-s --algorithm washout --preprocess side-slip
record double-s-mpc-dim-hexapod 5 --scenario double-s --algorithm mpc --preprocess side-slip \
  --platform dim-hexapod
record torcs-lap-mpc 50 --input data/torcs_forza_berniw_100hz.csv --algorithm mpc \
  --preprocess side-slip --config "$here/torcs-lap-mpc/decay.toml"
