#!/usr/bin/env bash
# Builds mpcue and runs its default job: the paper's double S curve, cued by every shipped
# algorithm with and without the side-slip feature, into ./out/ (see README). Also builds
# build/examples/03_udp_client, the example client of `build/mpcue serve`.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
# 03_udp_client (examples/) too: the native-protocol client docs/protocol.md runs against `serve`.
cmake --build build -j2 --target mpcue 03_udp_client
./build/mpcue run "$@"
