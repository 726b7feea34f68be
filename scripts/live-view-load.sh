#!/usr/bin/env bash
# Does the live view cost the control loop anything? Runs `mpcue serve --http` twice with the same
# telemetry (examples/03_udp_client, a slalom at 100 Hz) for SECONDS each: once with no viewer, once
# with CLIENTS event streams attached at the page's maximum rate (60 frames/s each, curl as the
# browser: the server's side of a stream, formatting and writing, is the same). Prints the loop
# figures of each run's whole-run summary (--status-json): tick compute time and wake-up period
# quantiles, deadline misses. docs/live-view.md has the figures measured with it.
#
#   scripts/live-view-load.sh [BUILD_DIR] [SECONDS] [CLIENTS] [ROUNDS]   (defaults: build 20 10 1)
#
# ROUNDS > 1 alternates the two runs that many times (on a shared machine, load that comes and
# goes then falls on both). MPCUE_SERVE_FLAGS adds options to serve (e.g. --realtime).
set -euo pipefail
build=${1:-build}
seconds=${2:-20}
clients=${3:-10}
rounds=${4:-1}
mpcue=$build/mpcue
client=$build/examples/03_udp_client
for f in "$mpcue" "$client"; do
  [ -x "$f" ] || { echo "live-view-load: $f not built" >&2; exit 2; }
done
command -v curl >/dev/null || { echo "live-view-load: needs curl" >&2; exit 2; }
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT

run() {  # run NAME STREAMS
  local name=$1 streams=$2 listen=$((20000 + RANDOM % 20000))
  local send=$((listen + 1))
  "$mpcue" serve --listen 127.0.0.1:$listen --send 127.0.0.1:$send --http 127.0.0.1:0 \
    --platform dim-hexapod --algorithm mpc --duration "$seconds" -q ${MPCUE_SERVE_FLAGS:-} \
    --status-json "$work/$name.json" 2>"$work/$name.err" &
  local server=$!
  local url=""
  for _ in $(seq 100); do
    url=$(grep -o 'http://[^,]*' "$work/$name.err" || true)
    [ -n "$url" ] && break
    sleep 0.05
  done
  [ -n "$url" ] || { cat "$work/$name.err" >&2; exit 1; }
  for _ in $(seq "$streams"); do
    curl -sN --max-time $((seconds + 5)) "${url}events?rate=60" >/dev/null &
  done
  "$client" --send 127.0.0.1:$listen --listen 127.0.0.1:$send --seconds "$seconds" >/dev/null
  wait "$server"
  /usr/bin/python3 - "$work/$name.json" "$name" <<'EOF'
import json, sys
summary = [json.loads(l) for l in open(sys.argv[1]) if '"summary": true' in l][-1]
print(f"{sys.argv[2]:>12}: ticks {summary['ticks']}, tick us median {summary['tick_us_median']:.1f}"
      f" p99 {summary['tick_us_p99']:.1f} max {summary['tick_us_max']:.1f}; period ms p50"
      f" {summary['period_ms_p50']:.3f} p99 {summary['period_ms_p99']:.3f} max"
      f" {summary['period_ms_max']:.3f}; deadline misses {summary['deadline_misses']}")
EOF
}

echo "mpcue serve --http ${MPCUE_SERVE_FLAGS:-}, dim-hexapod, mpc, 100 Hz, ${seconds} s each:"
for _ in $(seq "$rounds"); do
  run "no viewer" 0
  run "$clients streams" "$clients"
done
