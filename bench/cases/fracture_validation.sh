#!/usr/bin/env bash
# The dry fracture examples at full resolution (paper 4.2 single flaw, 4.3 two flaws): each is
# run once, then rerun with output at its crack initiation, peak and failure steps (the run is
# deterministic, so the rerun is the same run), and the figures of docs/validation.md are
# drawn from both. Prints the numbers quoted there and in bench/README.md.
# Usage: bench/cases/fracture_validation.sh [BUILD_DIR]   (default build/release)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build/release}
export OMP_WAIT_POLICY=passive
work=out/validation/fracture
mkdir -p "$work" docs/figures
for case in single_flaw_dry two_flaws_dry; do
    rm -rf "$work/$case" "$work/${case}_frames"
    /usr/bin/time -f "%e" -o "$work/$case.time" \
        "$build/ehmsph" run "examples/$case.toml" --quiet --out "$work/$case"
    times=$(/usr/bin/python3 bench/cases/fracture_figures.py times "$work/$case")
    "$build/ehmsph" run "examples/$case.toml" --quiet --out "$work/${case}_frames" \
        --set "output.times=$times" --set output.every=1000000 \
        --set "output.fields=[\"damage\"]"
    echo "$case: wall $(cat "$work/$case.time") s"
    /usr/bin/python3 bench/cases/fracture_figures.py figure "$work/$case" "$work/${case}_frames" \
        "docs/figures/${case}_damage.png"
done
