#!/usr/bin/env bash
# Record the corpus of TORCS drives listed in data/corpus/corpus.csv (docs/corpus.md), one at a
# time with tools/torcs/record.sh, and check each log (scripts/check-torcs-log.py: samples,
# duration, laps, finite values). A drive whose log is already there and passes the check is
# skipped, so an interrupted run picks up where it stopped.
#   usage: scripts/record-corpus.sh [--out DIR] [--manifest FILE] [--only NAME] [--list]
#     --out DIR        where the logs go (default data/corpus), one DIR/NAME.csv per drive
#     --manifest FILE  the list of drives (default data/corpus/corpus.csv)
#     --only NAME      record just this drive
#     --list           check the manifest and print the plan; record nothing
# The tracks reserved for an independent check (dirt-3, alpine-1, e-track-3) are refused: a
# manifest naming one records nothing.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=$root/data/corpus manifest=$root/data/corpus/corpus.csv only="" list=0
while [ $# -gt 0 ]; do
  case $1 in
    --out) out=$2; shift 2 ;;
    --manifest) manifest=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    --list) list=1; shift ;;
    *) sed -n 2,12p "$0" >&2; exit 2 ;;
  esac
done
reserved="dirt-3 alpine-1 e-track-3"
header="name,track,robot,index,car,laps,decimation,split"
torcs_data=/usr/share/games/torcs
python=/usr/bin/python3
[ -f "$manifest" ] || { echo "no manifest at $manifest" >&2; exit 2; }
[ "$(head -n 1 "$manifest")" = "$header" ] ||
  { echo "$manifest: the first line must be $header" >&2; exit 2; }

# Check the whole manifest before recording anything.
names=() lines=()
while IFS=, read -r name track robot index car laps decim split extra; do
  [ -n "$name" ] || continue
  where="$manifest: $name"
  [ -z "${extra:-}" ] || { echo "$where: more than 8 fields" >&2; exit 2; }
  for r in $reserved; do
    [ "${track##*/}" != "$r" ] ||
      { echo "$where: track $r is reserved for the independent check, never recorded" >&2; exit 2; }
  done
  case ${track%%/*} in road | dirt) ;; *) echo "$where: category must be road or dirt" >&2; exit 2 ;; esac
  case $split in train | validation) ;; *) echo "$where: split must be train or validation" >&2; exit 2 ;; esac
  [[ $index =~ ^([0-9]|10)$ && $laps =~ ^[0-9]+$ && $decim =~ ^[1-9][0-9]*$ ]] ||
    { echo "$where: index must be 0-10, laps and decimation whole numbers" >&2; exit 2; }
  [ "$laps" -ge 2 ] || { echo "$where: a corpus drive has 2 laps or more" >&2; exit 2; }
  for n in "${names[@]}"; do [ "$n" != "$name" ] || { echo "$where: name twice" >&2; exit 2; }; done
  if [ -d "$torcs_data" ]; then
    [ -d "$torcs_data/tracks/$track" ] || { echo "$where: TORCS has no track $track" >&2; exit 2; }
    # The driver INDEX of ROBOT drives the car its XML names; that car must be installed.
    xml=$torcs_data/drivers/$robot/$robot.xml
    [ -f "$xml" ] || { echo "$where: TORCS has no robot $robot" >&2; exit 2; }
    listed=$(awk -v idx="$index" '
      /<section name="[0-9]+"/ { match($0, /name="[0-9]+"/); s = substr($0, RSTART + 6, RLENGTH - 7) }
      /name="car name"/ && s == idx { match($0, /val="[^"]*"/); print substr($0, RSTART + 5, RLENGTH - 6); exit }
    ' "$xml")
    [ "$listed" = "$car" ] || { echo "$where: $robot driver $index drives ${listed:-no car}, not $car" >&2; exit 2; }
    [ -d "$torcs_data/cars/$car" ] || { echo "$where: car $car is not installed" >&2; exit 2; }
  fi
  names+=("$name") lines+=("$name,$track,$robot,$index,$car,$laps,$decim,$split")
done < <(tail -n +2 "$manifest" | tr -d '\r')
[ -z "$only" ] || printf '%s\n' "${names[@]}" | grep -qx -- "$only" ||
  { echo "$manifest has no drive $only" >&2; exit 2; }

if [ $list = 1 ]; then
  for line in "${lines[@]}"; do
    IFS=, read -r name track robot index car laps decim split <<<"$line"
    printf '%-22s %-17s %-9s %2s %-12s %s laps  1/%s  %s\n' \
      "$name" "$track" "$robot" "$index" "$car" "$laps" "$decim" "$split"
  done
  exit 0
fi
mkdir -p "$out"
total=${#lines[@]} n=0 failed=0
for line in "${lines[@]}"; do
  IFS=, read -r name track robot index car laps decim split <<<"$line"
  n=$((n + 1))
  [ -z "$only" ] || [ "$name" = "$only" ] || continue
  log=$out/$name.csv
  tag="[$n/$total] $name ($track, $robot driver $index in $car, $laps laps)"
  if [ -f "$log" ] && summary=$($python "$root/scripts/check-torcs-log.py" "$log" "$laps" "$decim" 2>/dev/null); then
    read -r samples duration driven speed <<<"$summary"
    echo "$tag: already recorded, $samples samples, $duration s, $driven laps"
    continue
  fi
  echo "$tag: recording..."
  rm -f "$log.part"
  if ! "$root/tools/torcs/record.sh" "$track" "$robot" "$laps" "$log.part" "$decim" "$index" >/dev/null ||
    ! summary=$($python "$root/scripts/check-torcs-log.py" "$log.part" "$laps" "$decim"); then
    echo "$tag: FAILED, log kept as $log.part" >&2
    failed=$((failed + 1))
    continue
  fi
  mv "$log.part" "$log"
  read -r samples duration driven speed <<<"$summary"
  echo "$tag: $samples samples, $duration s, $driven laps, top speed $speed m/s"
done
[ $failed = 0 ] || { echo "$failed drive(s) failed" >&2; exit 1; }
