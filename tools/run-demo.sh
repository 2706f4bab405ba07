#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the simulated ISA open loop through
# a few manoeuvres, printing what it did. (Becomes the service with a client in a later issue.)
# Usage: tools/run-demo.sh [isa-plant-demo options]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="$root/build"
bash "$root/tools/setup.sh"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$(nproc)" --target isa-plant-demo
"$build/tools/demo/isa-plant-demo" "$@"
