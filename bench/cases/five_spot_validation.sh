#!/usr/bin/env bash
# Five-spot (paper 2.2) as shipped in examples/five_spot.toml (implicit to 100 d) at 8, 4, 2
# (the example) and 1 m spacing with the default scheme, and at 2 m with the paper's, against
# an independent continuum solution (finite volumes at 0.25 m whose grid lines pass through
# the well faces; steady, and by BDF2 at 1 d); writes the figure and the table of
# docs/validation.md. Usage: bench/cases/five_spot_validation.sh [BUILD_DIR]  (default build/release)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build/release}
work=out/validation/five_spot
mkdir -p "$work" docs/figures
# kappa / S of the example: 0.0342 m/d over rho_w g (alpha + n beta) = 9810 x 2.338e-10 1/m.
diffusivity=$(/usr/bin/python3 -c "print(0.0342 / 86400 / (9810 * (2.1e-10 + 0.05 * 4.76e-10)))")
"$build/tests/five_spot_fd" 0.25 "$work/fd_steady.csv"
"$build/tests/five_spot_fd" 0.25 "$work/fd_1d.csv" 86400 "$diffusivity" 432
run() { # name, then --set arguments
    local name=$1
    shift
    rm -rf "$work/$name"
    /usr/bin/time -f "%e" -o "$work/$name.time" \
        "$build/ehmsph" run examples/five_spot.toml --quiet --out "$work/$name" --set output.images=false "$@"
}
for spacing in 8 4 2 1; do
    run "brookshaw_${spacing}m" "domain.spacing=$spacing m"
done
run paper_2m seepage.scheme=paper
/usr/bin/python3 bench/cases/five_spot_plot.py "$work" docs/figures/five_spot_diagonal.png
