#!/usr/bin/env bash
# The edge traction's boundary layer: the dry column of traction_column.toml at 20, 40 and 80
# rows; prints the settlement against q H / M (docs/model.md, Edge tractions).
# Usage: bench/cases/traction_convergence.sh [BUILD_DIR]   (default build/release)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build/release}
export OMP_WAIT_POLICY=passive
work=out/validation/traction
mkdir -p "$work"
for dx in 1 0.5 0.25; do
    "$build/ehmsph" run bench/cases/traction_column.toml --quiet --force --out "$work/dx-$dx" \
        --set "domain.spacing=$dx mm"
    tail -n 1 "$work/dx-$dx/history.csv" | awk -F, -v dx="$dx" \
        '{ printf "dx = %s mm: settlement %.6g m, %+.2f %% against q H / M\n", dx, $NF, ($NF / 1.6666667e-6 - 1) * 100 }'
done
