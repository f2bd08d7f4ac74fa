#!/usr/bin/env bash
# Records a short office run with the record_office example (MCAP, Rerun, and the colony alone)
# and checks every file with validate.sh (independent readers). For .ci/run:
#   bash crates/record/validate/check_example.sh
# Exit 0 when every recording passes.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
out="${CARGO_TARGET_DIR:-$root/target}/record-check"
rm -rf "$out"
mkdir -p "$out"
(cd "$root" && cargo run -q -p antnav-scenario --example record_office -- "$out" \
  --iterations 20 --ants 10 --drive-s 10)
drive_topics=/map,/map/inflated,/tf,/plan/path,/plan/smoothed,/executed/path,/scene,/colony/best_path,/colony/pheromone,/colony/stats,/cmd_vel,/odom,/wheels/left,/wheels/right,/power,/contacts,/metrics
"$here/validate.sh" --expect-topics "$drive_topics" "$out/office.mcap" "$out/office.rrd"
"$here/validate.sh" --expect-topics /map,/map/inflated,/scene,/colony/best_path,/colony/pheromone,/colony/stats \
  "$out/office_plan.mcap"
