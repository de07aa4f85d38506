#!/usr/bin/env bash
# The runs behind benches/sph/results/, one after another (one heavy process at a time).
# Usage: benches/sph/run_study.sh [RUN...], RUN = scene:radius, e.g. cup45:0.002
set -uo pipefail
cd "$(dirname "$0")/../.."
py=benches/sph/.venv/bin/python
runs=("$@")
if [ ${#runs[@]} -eq 0 ]; then
    runs=(gap:0.003 cup45:0.003 cup120:0.002 cup45:0.002 gap:0.002 bowl45:0.002
          cup120:0.0015 cup45:0.0015 gap:0.0015 bowl45:0.003)
fi
mkdir -p benches/sph/work/logs
for run in "${runs[@]}"; do
    scene=${run%%:*}; radius=${run##*:}
    echo "== $scene r=$radius $(date +%T)"
    "$py" benches/sph/pour_reference.py --scene "$scene" --radius "$radius" --progress 30 \
        >"benches/sph/work/logs/${scene}_${radius}.log" 2>&1
    echo "   rc=$? $(grep -h 'done:' "benches/sph/work/logs/${scene}_${radius}.log")"
done
