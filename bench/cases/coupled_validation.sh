#!/usr/bin/env bash
# The wet cases of paper section 4 at full resolution: 4.1 (flaw seepage, three permeabilities
# and three flaw pressures), 4.2 (single flaw under compression at 0.5, 1.0 and 2.0 MPa) and
# 4.3 (two flaws at 0, 4 and 8 MPa, and the permeable sample of Table 5). Writes the tables
# into docs/validation.md (between its "generated: coupled-4.x" markers) and to
# out/validation/coupled/table.md (with the permeable sample's line, and the wall times quoted
# in bench/README.md), docs/figures/{single,two}_flaws_wet_curves.png, and the maps and
# histories of Figs 15-17, 19, 21, 24 and 26 (coupled_maps.py) in docs/figures/.
# Usage: bench/cases/coupled_validation.sh [BUILD_DIR]   (default build/release)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build/release}
export OMP_WAIT_POLICY=passive
work=out/validation/coupled
mkdir -p "$work" docs/figures
run() { # NAME FILE OVERRIDE
    rm -rf "${work:?}/$1"
    /usr/bin/time -f "%e" -o "$work/$1.time" \
        "$build/ehmsph" run "$2" --quiet --out "$work/$1" --set "$3"
    echo "$1: wall $(cat "$work/$1.time") s"
}
for k in 1e-9 1e-8 1e-7; do
    run "seepage-kappa-$k" examples/flaw_seepage.toml "hydraulics.permeability=$k m/s"
done
for p in 1.0 1.5; do
    run "seepage-p-$p" examples/flaw_seepage.toml "flaws.0.water_pressure=$p MPa"
done
for p in 0.5 1.0 2.0; do
    run "single-flaw-p-$p" examples/single_flaw.toml "flaws.0.water_pressure=$p MPa"
done
for p in 0.5 1.0 2.0; do # the face-load reading beside the paper's
    rm -rf "${work:?}/single-flaw-traction-p-$p"
    /usr/bin/time -f "%e" -o "$work/single-flaw-traction-p-$p.time" \
        "$build/ehmsph" run examples/single_flaw.toml --quiet --out "$work/single-flaw-traction-p-$p" \
        --set "flaws.0.water_pressure=$p MPa" --set "coupling.flaw_water=traction"
    echo "single-flaw-traction-p-$p: wall $(cat "$work/single-flaw-traction-p-$p.time") s"
done
for p in 0 4 8; do
    rm -rf "${work:?}/two-flaws-p-$p"
    /usr/bin/time -f "%e" -o "$work/two-flaws-p-$p.time" \
        "$build/ehmsph" run examples/two_flaws.toml --quiet --out "$work/two-flaws-p-$p" \
        --set "flaws.0.water_pressure=$p MPa" --set "flaws.1.water_pressure=$p MPa"
    echo "two-flaws-p-$p: wall $(cat "$work/two-flaws-p-$p.time") s"
done
run two-flaws-permeable examples/two_flaws_permeable.toml "name=two-flaws-permeable"
/usr/bin/python3 bench/cases/coupled_figures.py "$work" docs/figures/single_flaw_wet_curves.png \
    docs/validation.md >"$work/table.md"
cat "$work/table.md"
/usr/bin/python3 bench/cases/coupled_maps.py "$work" docs/figures
