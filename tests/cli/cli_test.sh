#!/usr/bin/env bash
# End-to-end checks of the trochlea command line: help texts, exit statuses and one-line reasons, outputs.
# Usage: cli_test.sh PATH_TO_TROCHLEA DATA_DIR SCRATCH_DIR
set -u
exe=$1 data=$2 scratch=$3
rm -rf "$scratch" && mkdir -p "$scratch"
pass=0 fail=0
check() {  # name, expected status, expected text in output, command...
    local name=$1 want=$2 text=$3
    shift 3
    local out status
    out=$("$@" 2>&1)
    status=$?
    if [[ $status -eq $want && "$out" == *"$text"* ]]; then
        pass=$((pass + 1))
    else
        fail=$((fail + 1))
        echo "FAIL $name: status $status (want $want), output:"
        echo "$out" | head -5
    fi
}
check "top-level help" 0 "commands:" "$exe" --help
for c in run check geometry; do check "$c --help" 0 "usage: trochlea $c" "$exe" "$c" --help; done
check "unknown command" 1 "unknown command" "$exe" frobnicate
check "run needs --out" 1 "--out DIR is required" "$exe" run
sed 's/thickness_mm: 0/thickness_mm: thick/' "$data/models/default.yaml" > "$scratch/bad.yaml"
check "invalid model names file, line and key" 2 "bad.yaml:" "$exe" run "$scratch/bad.yaml" --out "$scratch/o"
check "invalid model key named" 2 "key 'patellar_button.thickness_mm'" "$exe" check "$scratch/bad.yaml"
check "missing model file" 2 "does not exist" "$exe" check "$scratch/nope.yaml"
check "bad flexion range" 2 "--flexion" "$exe" run --flexion 0:abc:1 --out "$scratch/o"
check "check the default model" 0 "model is valid" "$exe" check "$data/models/default.yaml"
check "geometry writes STL" 0 "femoral_component.stl" "$exe" geometry --out "$scratch/geo"
check "run a short sweep" 0 "rows written" "$exe" run --flexion 0:30:15 --out "$scratch/run"
rows=$(grep -vc '^#' "$scratch/run/results.csv")
[[ $rows -eq 4 ]] && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL results.csv has $rows lines, want header + 3"; }
grep -q '^# units: lengths mm' "$scratch/run/results.csv" && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL no units header"; }
check "plot --help" 0 "usage: trochlea plot" "$exe" plot --help
check "plot a result column" 0 "plot: 1 column" "$exe" plot "$scratch/run/results.csv" --y pf_contact_total_N --out "$scratch/run/pf.svg"
grep -q '<svg' "$scratch/run/pf.svg" && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL plot wrote no SVG"; }
check "plot an unknown column" 2 "no such column" "$exe" plot "$scratch/run/results.csv" --y nope --out "$scratch/run/x.svg"
check "study time limit must be positive" 1 "--case-time-limit must be > 0" "$exe" study x.yaml --out "$scratch/s" --case-time-limit 0
check "mpfl map and graft sweeps" 0 "graft_schoettle" "$exe" mpfl --flexion 0:40:2 --grid 5 --out "$scratch/mpfl"
[[ $(grep -vc '^#' "$scratch/mpfl/isometry.csv") -eq 76 && -s "$scratch/mpfl/isometry_central.svg" && -s "$scratch/mpfl/graft_sweeps.csv" ]] && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL mpfl outputs (isometry.csv: header + 5 x 5 x 3 rows, heat maps, sweeps)"; }
check "mpfl bad --knee" 2 "--knee" "$exe" mpfl --knee nope --out "$scratch/mpfl2"
# The cartilage separator knee, and a model with an mpfl_graft section (run: MPFL replaced by the graft; mpfl: its
# graft as a third case).
check "mpfl on the separator knee" 0 "graft_schoettle" "$exe" mpfl "$data/models/default_separator.yaml" --flexion 0:90:3 --grid 3 --out "$scratch/mpfl_sep"
{ cat "$data/models/default.yaml"; printf 'mpfl_graft:\n  femoral_point_mm: [-3, 8, -39]\n  attachment: central\n  pretension_N: 15\n'; } > "$scratch/graft.yaml"
check "run with an mpfl_graft section" 0 "rows written" "$exe" run "$scratch/graft.yaml" --flexion 0:30:5 --out "$scratch/run_graft"
head -200 "$scratch/run_graft/results.csv" | grep -v '^#' | head -1 | grep -q 'MPFL_graft_force_N' && ! head -200 "$scratch/run_graft/results.csv" | grep -v '^#' | head -1 | grep -q 'MPFL_central_force_N' && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL run with mpfl_graft: expected the graft's columns and no MPFL bundles"; }
check "mpfl with the model's graft" 0 "graft_model" "$exe" mpfl "$scratch/graft.yaml" --flexion 0:40:4 --grid 3 --out "$scratch/mpfl_graft"
printf 'mpfl_graft:\n  femoral_point_mm: [-3, 8, -39]\n  attachment: middle\n' | cat "$data/models/default.yaml" - > "$scratch/badgraft.yaml"
if [[ -d "$data/../../shared/geometry/grand-challenge-dm" ]]; then
    check "mpfl on the DM knee" 0 "graft_schoettle" "$exe" mpfl "$data/models/dm_mpfl.yaml" --flexion 0:60:10 --grid 3 --out "$scratch/mpfl_dm"
else
    echo "skipped: mpfl on the DM knee (../shared/geometry/grand-challenge-dm is absent)"
fi
check "bad mpfl_graft attachment" 2 "mpfl_graft.attachment" "$exe" run "$scratch/badgraft.yaml" --out "$scratch/run_bad"
# A run that faults (the quadriceps pulled 52 deg lateral: the patella dislocates in passive flexion) exits 3 with
# the reason, and results.csv keeps the rows so far with the reason in its header.
sed 's/toward_femur_point_mm: \[20, 250, 0\]/toward_femur_point_mm: [20, 250, 300]/' "$data/models/default.yaml" > "$scratch/lateral_quad.yaml"
check "a faulting run exits 3 with the reason" 3 "the patella dislocates laterally" "$exe" run "$scratch/lateral_quad.yaml" --activity passive-flexion --flexion 20:90 --speed 40 --out "$scratch/run_fault"
rows=$(grep -vc '^#' "$scratch/run_fault/results.csv")
[[ $rows -gt 5 && $rows -lt 120 ]] && grep -q '^# status: failed: the patella dislocates laterally (BOI .*) at t = ' "$scratch/run_fault/results.csv" && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL faulting run: results.csv has $rows lines (want header + the rows up to the fault, fewer than the full run's 176) or no 'status: failed' line"; }
check "accuracy out of range" 2 "--accuracy 0.5: expected a relative accuracy in [1e-8, 0.1]" "$exe" run --activity passive-flexion --accuracy 0.5 --out "$scratch/o"
check "unknown integrator" 2 "--integrator 'euler'" "$exe" run --activity passive-flexion --integrator euler --out "$scratch/o"
check "integrator and accuracy from the command line" 0 "rows written" "$exe" run --activity passive-flexion --flexion 0:10 --integrator rk-merson --accuracy 1e-2 --out "$scratch/run_acc"
grep -q '^# passive flexion .*integrator rk-merson, accuracy 1e-02' "$scratch/run_acc/results.csv" && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL --integrator/--accuracy: results.csv's header does not name rk-merson at accuracy 1e-02"; }
echo "$pass passed, $fail failed"
[[ $fail -eq 0 ]]
