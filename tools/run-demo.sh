#!/usr/bin/env bash
# The main job: installs what is missing, builds, starts isa-service on the simulated plant,
# records it with isa-record while isactl claims the actuator, enables it and moves it (a move
# through the trajectory generator, a raw 4 mm step, a short stepped-sine sweep), prints the
# step metrics and the bandwidth, and writes plots of the recording.
# Usage: tools/run-demo.sh [output directory, default build/demo]
# Everything runs on a private DDS domain over loopback (no network needed); every process it
# starts is stopped when it ends, also on Ctrl-C.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="$root/build"
out=${1:-"$build/demo"}
bash "$root/tools/setup.sh"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$(nproc)" --target isa-service isactl isa-record

mkdir -p "$out"
rm -f "$out"/*.csv "$out"/*.png
domain=42
# Loopback only (shared/notes/cyclonedds-0.10.md: lo has no multicast here).
export CYCLONEDDS_URI="file://$root/idl/config/cyclonedds-loopback.xml"
sed -e "s|domain_id: 0|domain_id: $domain|" \
    -e "s|plant_parameters: default|plant_parameters: $root/plant/config/isa-plant.yaml|" \
    "$root/service/service_config/isa-service.yaml" >"$out/isa-service.yaml"

pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap cleanup EXIT

echo "== isa-service on the simulated plant (log: $out/service.log)"
"$build/service/daemon/isa-service" --config "$out/isa-service.yaml" >"$out/service.log" 2>&1 &
service_pid=$!
pids+=("$service_pid")
"$build/client/record/isa-record" --domain "$domain" --actuator 1 --output "$out/" \
  >"$out/record.log" 2>&1 &
record_pid=$!
pids+=("$record_pid")

isactl=("$build/client/isactl/isactl" --domain "$domain" --actuator 1 --timeout-s 20)
echo "== isactl: claim, enable, activate, move, step, sweep, hold"
"${isactl[@]}" run claim enable activate \
  "move --to-mm 30" \
  "step --to-mm 34" \
  "sweep --centre-mm 34 --amplitude-mm 0.5 --from-hz 5 --to-hz 80 --points 10" \
  hold
echo "== status"
"${isactl[@]}" status

kill -INT "$record_pid"
wait "$record_pid" || true
echo "== isa-record"
cat "$out/record.log"
kill -TERM "$service_pid"
wait "$service_pid" || true
pids=()

echo "== plots and step metrics of the recording"
/usr/bin/python3 "$root/client/record/plot_recording.py" "$out"/*.csv --out "$out" --step-metrics
echo "== done: recording, plots and logs in $out"
