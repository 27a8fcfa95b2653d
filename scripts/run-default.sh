#!/usr/bin/env bash
# The main job: install, build, and run the patellar-component study (after Kebbach et al. 2020: button thickness,
# position and orientation, 23 cases) on the built-in knee with 2 threads; prints where the summary and figures
# are. Idempotent: packages are installed only when missing, the build is incremental, the study is run afresh.
# Usage: run-default.sh [OUT_DIR]   (default out/kebbach). TROCHLEA_JOBS sets the build and study threads.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh"
out=${1:-$root/out/kebbach}
jobs=${TROCHLEA_JOBS:-2}
status=0
"$root/build/app/trochlea" study "$root/data/studies/kebbach_patellar_component.yaml" --jobs "$jobs" --out "$out" \
  || status=$?
# Status 3: some case failed (its reason is in cases.csv); the summary and figures of the others are written.
if [[ $status -ne 0 && $status -ne 3 ]]; then exit "$status"; fi
# PNG copies of the SVG figures (librsvg's rsvg-convert; the same SVG gives the same PNG).
if command -v rsvg-convert >/dev/null; then
  find "$out/figures" -name '*.svg' -print0 | xargs -0 -r -n1 -P "$jobs" sh -c 'rsvg-convert "$0" -o "${0%.svg}.png"'
fi
echo "cases:   $out/cases.csv (status and reason of each case), tables in $out/cases/"
echo "summary: $out/summary.csv (peak, where, % change and RMSE vs nominal per case and output)"
echo "figures: $out/figures/ (SVG and PNG: curves_<output>: every case against flexion; radar_rmse_<output>;"
echo "         bars_peak_change_<output>; factors/<factor>__<output>: the nominal and one factor's cases)"
if [[ $status -eq 3 ]]; then echo "note: some cases failed; see $out/cases.csv"; fi
