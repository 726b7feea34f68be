#!/usr/bin/env bash
# Measure cue quality against the achievable bound on every corpus drive and on double-s, and
# write docs/cue-quality.md (docs/cue-quality.md says what is in it).
#   usage: scripts/cue-quality-report.sh [--only NAME,...] [--record] [--jobs N] [--out DIR]
#                                        [--doc FILE] [--corpus DIR] [--manifest FILE] [--mpcue BIN]
#     --only NAME,...  just these drives (double-s or names of data/corpus/corpus.csv)
#     --record         record missing logs with scripts/record-corpus.sh (needs TORCS) instead of
#                      skipping them
#     --jobs N         mpcue runs at a time (default 2)
#     --out DIR        the runs' outputs (default out/cue-quality); one run of this script at a
#                      time per DIR (locked), each run in its own DIR/DRIVE/KIND folder
#     --doc FILE       the report (default docs/cue-quality.md)
#     --corpus DIR     where the logs are (default data/corpus), DIR/NAME.csv per drive
#     --manifest FILE  the list of drives and their split (default data/corpus/corpus.csv)
#     --mpcue BIN      the mpcue binary (default build/mpcue)
# Every drive on generic-mid at 10 ms with the default configuration, each run with --bound:
# the washout and the MPC (default prediction) in side-slip and in vehicle pre-processing, and
# the MPC in side-slip with each other prediction (decay, linear, hold, vehicle, oracle); and
# per drive the bound's tilt trade-off.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
only="" record=0 jobs=2 out=$root/out/cue-quality doc=$root/docs/cue-quality.md
corpus=$root/data/corpus manifest=$root/data/corpus/corpus.csv mpcue=$root/build/mpcue
command_line="scripts/cue-quality-report.sh $*"
while [ $# -gt 0 ]; do
  case $1 in
    --only) only=$2; shift 2 ;;
    --record) record=1; shift ;;
    --jobs) jobs=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --doc) doc=$2; shift 2 ;;
    --corpus) corpus=$2; shift 2 ;;
    --manifest) manifest=$2; shift 2 ;;
    --mpcue) mpcue=$2; shift 2 ;;
    *) sed -n 2,20p "$0" >&2; exit 2 ;;
  esac
done
[[ $jobs =~ ^[1-9][0-9]*$ ]] || { echo "--jobs takes a whole number >= 1" >&2; exit 2; }
[ -x "$mpcue" ] || { echo "no mpcue binary at $mpcue (cmake --build build --target mpcue)" >&2; exit 2; }
[ -f "$manifest" ] || { echo "no manifest at $manifest" >&2; exit 2; }
python=/usr/bin/python3
reserved="dirt-3 alpine-1 e-track-3"
start=$(date +%s.%N)

# The drives: double-s first, then the manifest's, in its order.
drives=(double-s)
while IFS=, read -r name track _; do
  [ -n "$name" ] || continue
  for r in $reserved; do
    [ "${track##*/}" != "$r" ] ||
      { echo "$manifest: $name: track $r is reserved for the independent check" >&2; exit 2; }
  done
  drives+=("$name")
done < <(tail -n +2 "$manifest" | tr -d '\r')
if [ -n "$only" ]; then
  IFS=, read -r -a wanted <<<"$only"
  for w in "${wanted[@]}"; do
    printf '%s\n' "${drives[@]}" | grep -qx -- "$w" || { echo "unknown drive $w" >&2; exit 2; }
  done
  drives=("${wanted[@]}")
fi

mkdir -p "$out"
exec 9>"$out/.lock"
flock -n 9 || { echo "another cue-quality report is writing into $out" >&2; exit 2; }

# Missing logs: recorded on request, otherwise skipped with a message (and listed in the doc).
present=() skipped=()
for d in "${drives[@]}"; do
  if [ "$d" != double-s ] && [ ! -f "$corpus/$d.csv" ] && [ $record = 1 ]; then
    echo "recording $d (scripts/record-corpus.sh)"
    "$root/scripts/record-corpus.sh" --manifest "$manifest" --out "$corpus" --only "$d" ||
      echo "recording $d failed" >&2
  fi
  if [ "$d" = double-s ] || [ -f "$corpus/$d.csv" ]; then
    present+=("$d")
  else
    echo "skipping $d: no log at $corpus/$d.csv (scripts/record-corpus.sh records it, or pass --record)" >&2
    skipped+=("$d")
  fi
done

# One configuration per MPC prediction other than the default; everything else default.
mkdir -p "$out/config"
for p in decay linear hold vehicle oracle; do printf '[mpc]\nprediction = "%s"\n' "$p" >"$out/config/$p.toml"; done

# One job = one mpcue run into its own folder; "base" is four runs with two bounds, "tilt" the
# bound's tilt trade-off (`mpcue bound --tilt-trade-off`).
kinds="base decay linear hold vehicle oracle tilt"
job_list=$out/.jobs
: >"$job_list"
for d in "${present[@]}"; do for k in $kinds; do echo "$d $k" >>"$job_list"; done; done
total=$(wc -l <"$job_list")
: >"$out/.done"
run_job() {
  local drive=$1 kind=$2 dir=$out/$1/$2 source t0 status=0
  if [ "$drive" = double-s ]; then source=(--scenario double-s); else source=(--input "$corpus/$drive.csv"); fi
  local what=(--algorithm mpc --preprocess side-slip --config "$out/config/$kind.toml")
  # shellcheck disable=SC2054 # the commas are mpcue's list syntax
  [ "$kind" != base ] || what=(--algorithm washout,mpc --preprocess side-slip,vehicle)
  rm -rf "$dir"
  mkdir -p "$dir"
  t0=$(date +%s.%N)
  if [ "$kind" = tilt ]; then
    MPCUE_PROGRESS=0 "$mpcue" bound "${source[@]}" --preprocess side-slip --platform generic-mid \
      --tilt-trade-off --out "$dir" >"$dir/mpcue.log" 2>&1 || status=$?
  else
    MPCUE_PROGRESS=0 "$mpcue" run --no-plots "${source[@]}" "${what[@]}" --platform generic-mid --bound \
      --out "$dir" >"$dir/mpcue.log" 2>&1 || status=$?
  fi
  echo "$drive $kind" >>"$out/.done"
  local n
  n=$(wc -l <"$out/.done")
  if [ $status = 0 ]; then
    touch "$dir/ok"
    printf '[%d/%d] %-22s %-8s %5.1f s\n' "$n" "$total" "$drive" "$kind" "$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')"
  else
    printf '[%d/%d] %-22s %-8s FAILED (exit %d): %s\n' "$n" "$total" "$drive" "$kind" "$status" "$dir/mpcue.log" >&2
  fi
}
export -f run_job
export out corpus mpcue total
echo "cue-quality report: ${#present[@]} drives, $total mpcue runs, $jobs at a time, outputs in $out"
# shellcheck disable=SC2016 # expanded by the job's own bash
xargs -P "$jobs" -L 1 bash -c 'run_job "$0" "$1"' <"$job_list" || true

seconds=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
cpu=$(lscpu | sed -n 's/^Model name: *//p' | head -n 1)
commit=$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)
git -C "$root" diff --quiet HEAD -- src include config 2>/dev/null || commit="$commit (modified)"
mkdir -p "$(dirname "$doc")"
"$python" "$root/scripts/cue-quality-tables.py" --out "$out" --manifest "$manifest" \
  --doc "$doc" --drives "${present[*]}" --skipped "${skipped[*]}" --command "$command_line" \
  --seconds "$seconds" --cpu "$cpu" --commit "$commit" --jobs "$jobs"
failed=0
for d in "${present[@]}"; do for k in $kinds; do
  [ -f "$out/$d/$k/ok" ] || failed=$((failed + 1))
done; done
if [ $failed = 0 ]; then echo "wrote $doc in $seconds s"; else echo "wrote $doc in $seconds s; $failed runs failed" >&2; fi
[ $failed = 0 ]
