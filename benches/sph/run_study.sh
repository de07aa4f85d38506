#!/usr/bin/env bash
# The runs behind benches/sph/results/, one after another (one heavy process at a time: the
# development machine has 2 shared cores). Logs go to benches/sph/work/logs/.
# Usage: benches/sph/run_study.sh [RUN...], RUN = scene:radius, e.g. cup45:0.002;
# the scene gap_uncorrected is the gap scene with no correction (--gap 0); cup120cfl05 is
# cup120 with half the time step (--cfl 0.5, written as cup120_r<radius>_cfl05.json).
set -uo pipefail
cd "$(dirname "$0")/../.."
py=benches/sph/.venv/bin/python
runs=("$@")
if [ ${#runs[@]} -eq 0 ]; then
    runs=(gap_uncorrected:0.003 gap:0.003 cup45:0.003 cup120:0.003
          cup120:0.002 cup45:0.002 gap:0.002 bowl45:0.002
          cup120:0.0015 gap:0.0015 bowl45:0.003 cup45:0.0015
          gap_uncorrected:0.002 cup120cfl05:0.002 bowl45:0.0015)
fi
mkdir -p benches/sph/work/logs
for run in "${runs[@]}"; do
    scene=${run%%:*}; radius=${run##*:}
    args=(--scene "$scene")
    if [ "$scene" = gap_uncorrected ]; then args=(--scene gap --gap 0); fi
    if [ "$scene" = cup120cfl05 ]; then args=(--scene cup120 --cfl 0.5 --tag _cfl05); fi
    log="benches/sph/work/logs/${scene}_${radius}.log"
    echo "== $scene r=$radius $(date +%T)"
    "$py" benches/sph/pour_reference.py "${args[@]}" --radius "$radius" --progress 30 >"$log" 2>&1
    echo "   rc=$? $(grep -h 'done:' "$log")"
done
