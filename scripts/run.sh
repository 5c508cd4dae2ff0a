#!/usr/bin/env bash
# The main job: set up, build, and print the baseline table (zero-velocity, constant-velocity,
# 6-gram) for every Human3.6M action the data set allows, writing results/ files.
# writes: results/baselines.{md,csv,json}
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
cd "$root"
exec "$root/build/erd" eval --model zero-velocity,constant-velocity,6-gram --actions all \
  --horizons 80,160,320,400,560,1000 --format md --results results --name baselines "$@"
