#!/usr/bin/env bash
# Full-resolution five-spot (paper 2.2, 200 x 200 particles at 2 m) to 100 d with both
# schemes, against an independent 1 m finite-difference steady solve; writes the figure and
# the numbers used in docs/validation.md and bench/README.md.
# Usage: bench/cases/five_spot_validation.sh [BUILD_DIR]   (default build/release)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build/release}
work=out/validation/five_spot
mkdir -p "$work" docs/figures
"$build/tests/five_spot_fd" 400 "$work/fd_1m.csv"
for scheme in paper brookshaw; do
    rm -rf "$work/$scheme"
    /usr/bin/time -f "%e" -o "$work/$scheme.time" \
        "$build/ehmsph" run examples/five_spot.toml --quiet --out "$work/$scheme" --set seepage.scheme=$scheme
done
# Explicit to 3 d at the automatic stable step, the reference for the implicit transient.
rm -rf "$work/explicit"
sed -e 's/^integration = "implicit".*/integration = "explicit"/' -e '/^dt = /d' -e '/^dt_growth/d' \
    -e '/^dt_max/d' -e 's/^end_time = "100 d"/end_time = "3 d"/' -e 's/, "100 d"\]/]/' \
    examples/five_spot.toml > "$work/explicit.toml"
"$build/ehmsph" run "$work/explicit.toml" --quiet --out "$work/explicit" --set output.images=false
echo "implicit (examples/five_spot.toml) against explicit, paper scheme, diagonal:"
/usr/bin/python3 bench/cases/compare_lines.py "$work/explicit/lines/diagonal.csv" "$work/paper/lines/diagonal.csv"
/usr/bin/python3 bench/cases/five_spot_plot.py "$work" docs/figures/five_spot_diagonal.png
