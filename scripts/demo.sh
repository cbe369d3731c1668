#!/usr/bin/env bash
# The README's demo command: sets the machine up (scripts/setup.sh), builds the runner and runs
# the 2D dam break, writing ParaView files (.pvd + .vtu), PNG frames and a diagnostics CSV.
#
# Usage: bash scripts/demo.sh [SCENE [OUTPUT_DIR]]
#   defaults: scenes/dam_break_2d.json, out/demo
# Environment: PFSPH_BUILD_DIR (default build), PFSPH_JOBS, and those of scripts/setup.sh.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
build=${PFSPH_BUILD_DIR:-build}
jobs=${PFSPH_JOBS:-$(nproc 2>/dev/null || echo 2)}
scene=${1:-scenes/dam_break_2d.json}
output=${2:-out/demo}

[ -f apps/pfsph_run.cpp ] || { echo "demo.sh: apps/pfsph_run.cpp does not exist yet" >&2; exit 1; }
[ -f "$scene" ] || { echo "demo.sh: no scene file $scene" >&2; exit 1; }

bash scripts/setup.sh --configure "$build"
cmake --build "$build" -j "$jobs" --target pfsph_run

export OMP_PROC_BIND=${OMP_PROC_BIND:-false}
"$build/apps/pfsph_run" "$scene" --output "$output"

echo
echo "demo output in $output/:"
shopt -s nullglob globstar
for kind in "ParaView time series (open in ParaView):*.pvd" "PNG frames:*.png" \
    "diagnostics:*.csv"; do
    files=("$output"/**/${kind#*:})
    [ ${#files[@]} -gt 0 ] || continue
    if [ ${#files[@]} -le 3 ]; then
        printf '  %-42s %s\n' "${kind%%:*}" "${files[*]}"
    else
        printf '  %-42s %s ... %s (%d files)\n' "${kind%%:*}" "${files[0]}" "${files[-1]}" \
            ${#files[@]}
    fi
done
