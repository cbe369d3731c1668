#!/usr/bin/env bash
# Runs the GPU measurements of docs/GPU.md from a directory of CUDA binaries (the test programs,
# dam_break, feature_cost; optionally older dam_break builds named dam_break_* for a version
# comparison) and writes logs and JSON results to OUT.
#
# Usage: bash scripts/gpu_run.sh BIN_DIR OUT
# Environment: PFSPH_PARTS (comma list of head, compare, tests, variants, validation, laplace,
# akinci3d, drops; default head,tests,variants,validation), PFSPH_TEST_TIMEOUT / PFSPH_BENCH_TIMEOUT /
# PFSPH_LAPLACE_TIMEOUT (seconds per program, default 120 / 150 / 300), PFSPH_HEAD_SIZES (default
# 1e5,1e6,4e6), PFSPH_L3D_AKINCI_STAGES (Akinci calibration rounds, default 1), PFSPH_SOURCE_DIR
# (the repository, for tests that read scenes; default this one).
set -uo pipefail
bin=$(cd "${1:?usage: gpu_run.sh BIN_DIR OUT}" && pwd)
out=$(mkdir -p "${2:?usage: gpu_run.sh BIN_DIR OUT}" && cd "$2" && pwd)
export PFSPH_SOURCE_DIR=${PFSPH_SOURCE_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}
parts=${PFSPH_PARTS:-head,tests,variants,validation}
nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.max.sm --format=csv |
    tee "$out/gpu.txt"
cd "$bin"
B=./dam_break
# run_for SECONDS PROGRAM ARGS...: appends the command and its output to bench.log
run_for() {
    local limit=$1
    shift
    echo "+ $*" | tee -a "$out/bench.log"
    timeout "$limit" "$@" >> "$out/bench.log" 2>&1
    echo "rc=$?"
}
run() { run_for "${PFSPH_BENCH_TIMEOUT:-150}" "$@"; }
run_laplace() { run_for "${PFSPH_LAPLACE_TIMEOUT:-300}" "$@"; }
size3=(--dim 3 --scalar float --steps 20 --warmup 5)
if [[ $parts == *head* ]]; then
    run $B "${size3[@]}" --model full --sizes "${PFSPH_HEAD_SIZES:-1e5,1e6,4e6}" --kernels \
        --out "$out/full.json"
fi
if [[ $parts == *compare* ]]; then
    # The same benchmark with each binary, alternating, twice (prediction against outcome).
    for k in 1 2; do
        for b in dam_break_* dam_break; do
            [ -x "$b" ] && run "./$b" "${size3[@]}" --model full --sizes 1e5,1e6 \
                --out "$out/cmp_${b}_$k.json"
        done
    done
fi
if [[ $parts == *tests* ]]; then
    for t in test_*; do
        [ -x "$t" ] || continue
        start=$(date +%s%N)
        timeout "${PFSPH_TEST_TIMEOUT:-120}" "./$t" --gtest_brief=1 > "$out/tests.log.$t" 2>&1
        rc=$?
        ms=$(( ( $(date +%s%N) - start ) / 1000000 ))
        printf '%-26s rc=%d %7d ms %s\n' "$t" $rc $ms \
            "$(grep -E '^\[  (PASSED|FAILED)' "$out/tests.log.$t" | tr '\n' ' ')"
    done | tee "$out/tests.txt"
    grep -h -B2 -A12 "FAILED\|Failure" "$out"/tests.log.* 2>/dev/null | head -60
    cat "$out"/tests.log.* > "$out/tests_all.log" 2>/dev/null
    rm -f "$out"/tests.log.*
fi
if [[ $parts == *variants* ]]; then
    run $B "${size3[@]}" --model full --evaluation once_per_step --sizes 1e6 --out "$out/full_once.json"
    run $B "${size3[@]}" --model base --sizes 1e6 --out "$out/base.json"
    run $B "${size3[@]}" --model full --grid-reach 1 --sizes 1e6 --out "$out/reach1.json"
    # the particle counts of the paper's Table 1
    run $B "${size3[@]}" --model full --sizes 9000,180000,232000,295000 --out "$out/table1.json"
    run $B --dim 3 --scalar double --steps 20 --warmup 5 --model full --sizes 1e5,1e6 \
        --out "$out/full_double.json"
fi
# Laplace drops too large for the CPU (docs/PAIRWISE_FORCE.md 6g, 6i), measured every 7th step
# (the host-side measurement costs more than a GPU step).
every=(--measure-every "${PFSPH_MEASURE_EVERY:-7}")
if [[ $parts == *akinci3d* && -x ./laplace_3d ]]; then
    # The 3D Akinci entry over four drops, c from its ratio (or PFSPH_L3D_AKINCI_RATIO); with
    # PFSPH_L3D_AKINCI_STAGES > 1 the measured ratio (the slope's lambda) designs the next round
    # (a fixed-point calibration: sigma_L is not linear in c).
    ratio=()
    [ -n "${PFSPH_L3D_AKINCI_RATIO:-}" ] && ratio=(--ratio "$PFSPH_L3D_AKINCI_RATIO")
    for stage in $(seq "${PFSPH_L3D_AKINCI_STAGES:-1}"); do
        run_laplace ./laplace_3d --force akinci "${ratio[@]}" \
            --radii "${PFSPH_L3D_AKINCI_RADII:-3.5,5,7,9.8}" --levels 1 "${every[@]}"
        r=$(grep -o 'measured / mean field = [0-9.]*' "$out/bench.log" | tail -1 | awk '{print $NF}')
        [ -n "$r" ] || break
        echo "stage $stage: measured ratio $r" | tee -a "$out/bench.log"
        ratio=(--ratio "$r")
    done
fi
if [[ $parts == *laplace* ]]; then
    # 3D at the default setting (cosine) with c from the shipped table, on drops beyond those it
    # was checked on; 2D at the softest setting with the slope ratio.
    [ -x ./laplace_3d ] && run_laplace ./laplace_3d --radii "${PFSPH_L3D_RADII:-9.8,13.9}" \
        --levels 1 "${every[@]}"
    [ -x ./laplace_2d ] && run_laplace ./laplace_2d --ratio 1.0866 --force akinci --kernel wendland \
        --support 3 --k 2 --radii "${PFSPH_L2D_RADII:-14.1,20}" --levels 1 --tc 8 "${every[@]}"
fi
if [[ $parts == *drops* && -x ./oscillating_drop ]]; then
    # Oscillating drops too large for the CPU at the softest setting (docs/PAIRWISE_FORCE.md 6l):
    # hexagonal starts at R/H 10, 14.1 (one run: their energy-route line) and 3, 20, jittered ones
    # at R/H 10 and 14.1, side by side on the one GPU.
    drop=(./oscillating_drop --force akinci --kernel wendland --support 3 --k 2 --periods 2
        --eps 0.05 --start velocity --energy-every 20)
    limit=${PFSPH_DROP_TIMEOUT:-420}
    pids=()
    timeout "$limit" "${drop[@]}" --radii 10,14.1 --hexagonal > "$out/drops_hex_10_14.log" 2>&1 &
    pids+=($!)
    timeout "$limit" "${drop[@]}" --radii 3,20 --hexagonal > "$out/drops_hex_3_20.log" 2>&1 &
    pids+=($!)
    for r in 10 14.1; do
        timeout "$limit" "${drop[@]}" --radii "$r" --jitter 0.05 --seed 1 \
            > "$out/drops_jitter_$r.log" 2>&1 &
        pids+=($!)
    done
    for p in "${pids[@]}"; do wait "$p"; echo "drop pid $p rc=$?"; done
    tail -n 12 "$out"/drops_*.log
fi
if [[ $parts == *validation* ]]; then
    # Speed against error: the dam-break front (2D) and the Laplace drop, float and double.
    for s in float double; do
        run $B --dim 2 --scalar $s --model base --accuracy --t-end 3 --sizes 5e3,2e4 \
            --out "$out/accuracy_$s.json"
        [ -x ./feature_cost ] && run ./feature_cost --dim 2,3 --scalar $s --laplace2 7.07 \
            --out "$out/feature_cost_$s.json"
    done
fi
exit 0
