#!/usr/bin/env bash
# Calibration of the two strengths Table 3 omits (tensile strength, friction angle) against the
# paper's own numbers for its 4.2 sample at 0.5 MPa (docs/validation.md, "Calibration"): peak
# sigma_c = 40.26 MPa (Table 3), first wing crack near step 2800. A grid of
# examples/single_flaw.toml runs with those two overridden; writes the table to
# out/validation/calibration/table.md and the figure docs/figures/calibration_4_2.png.
# Usage: bench/cases/calibrate_4_2.sh [BUILD_DIR] [JOBS]   (default build/release, 2 runs at a
# time on one thread each)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build/release}
jobs=${2:-2}
work=out/validation/calibration
mkdir -p "$work" docs/figures
export OMP_WAIT_POLICY=passive OMP_NUM_THREADS=1
run() { # SIGMA_T_MPA PHI_DEG
    local name="t$1-phi$2"
    rm -rf "${work:?}/$name"
    /usr/bin/time -f "%e" -o "$work/$name.time" "$build/ehmsph" run examples/single_flaw.toml \
        --quiet --out "$work/$name" --set "flaws.0.water_pressure=0.5 MPa" \
        --set "material.tensile_strength=$1 MPa" --set "material.friction_angle=$2 deg"
    echo "$name: wall $(cat "$work/$name.time") s"
}
export -f run
export build work
grid=("22 30" "26 30" "26 35" "22 45" "26 45" "30 45" "34 45")
printf '%s\n' "${grid[@]}" | xargs -P "$jobs" -L 1 bash -c 'run $0 $1'
/usr/bin/python3 bench/cases/calibration_figure.py "$work" docs/figures/calibration_4_2.png \
    >"$work/table.md"
cat "$work/table.md"
