#!/usr/bin/env bash
# One live lap: TORCS (apt-get install torcs) races TRACK with the berniw robot in real time and
# streams its telemetry into `mpcue serve --format torcs` on the generic-hexapod; at the finish
# the server is told to quit (it parks) and prints its whole-run summary: rate, loop period
# p50/p99/max, deadline misses, tick compute time, packets.
#   usage: scripts/live-torcs.sh [TRACK [SERVE OPTIONS...]]
#   e.g.   scripts/live-torcs.sh road/forza --realtime     (SCHED_FIFO: needs root/CAP_SYS_NICE)
# Writes OUT (default /tmp/mpcue-live-torcs, or $MPCUE_LIVE_OUT): status.jsonl (one JSON status
# line a second, the summary last) and telemetry.csv (what TORCS streamed, for `mpcue run`).
set -euo pipefail
cd "$(dirname "$0")/.."
track=${1:-road/forza}
shift || true
out=${MPCUE_LIVE_OUT:-/tmp/mpcue-live-torcs}
recorder=tools/torcs/record.sh
[ -x /usr/games/torcs ] || { echo "TORCS is not installed: apt-get install torcs" >&2; exit 2; }
[ -f "$recorder" ] || { echo "the TORCS recorder $recorder is missing" >&2; exit 2; }
./scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"${MPCUE_JOBS:-2}" --target mpcue >/dev/null
mkdir -p "$out"
telemetry=5701 output=5702 control=5703
build/mpcue serve --format torcs --listen 127.0.0.1:$telemetry --send 127.0.0.1:$output \
  --control 127.0.0.1:$control --platform generic-hexapod --status-json "$out/status.jsonl" "$@" &
server=$!
trap 'kill $server 2>/dev/null || true' EXIT
sleep 0.5
kill -0 $server 2>/dev/null || { wait $server; exit 1; }
echo "== TORCS: $track, berniw, one lap in real time (about 100 s on road/forza)" >&2
TLM_UDP=$telemetry TLM_REALTIME=1 bash "$recorder" "$track" berniw 1 "$out/telemetry.csv" 5 >&2
sleep 0.5
printf quit >/dev/udp/127.0.0.1/$control
wait $server
trap - EXIT
echo "== summary ($out/status.jsonl, last line)"
tail -n 1 "$out/status.jsonl"
