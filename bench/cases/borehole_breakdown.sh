#!/usr/bin/env bash
# Borehole breakdown (examples/borehole_breakdown.toml) against Hubbert-Willis and
# Haimson-Fairhurst: the face-loaded hole in impermeable rock at sigma_H / sigma_h = 6 / 3, 9 / 3
# and 6 / 6 MPa, the water seeping into permeable rock (coupling.flaw_water = "pore_pressure")
# at 6 / 3 MPa, all at two spacings (1 and 0.625 mm: 5 and 8 spacings per hole radius), and
# the 6 / 3 MPa case with the pressure ramp twice as slow (the quasi-static check). Writes
# the table into docs/validation.md (between its "generated: borehole" markers) and to
# out/validation/borehole/table.md, and docs/figures/borehole_breakdown.png.
# Usage: bench/cases/borehole_breakdown.sh [BUILD_DIR [PATTERN]]   (default build/release)
# With a PATTERN (a bash glob) only the runs whose names match it are made, and the table is
# drawn from every run folder there: two instances with complementary patterns share the runs.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build/release}
only=${2:-*}
export OMP_WAIT_POLICY=passive
work=out/validation/borehole
mkdir -p "$work" docs/figures
example=examples/borehole_breakdown.toml
# Permeable rock, drained outer edges: the steady flow from the hole is set up within
# L^2 S / kappa = 37 us of a pressure change (L = 40 mm, kappa = 1e-4 m/s, S = 2.3e-6 1/m), so
# the rock's pore pressure follows the ramp (the wall-east probe reads 96 % of the hole's
# pressure before breakdown). The damaged wall keeps the default aperture, kappa_d = 5.1e-4
# m/s (Eq 5): above kappa_s, so the water reaches the wall rows without a drop across them
# (kappa_s = 1e-3 m/s, above kappa_d, left the first row at 82 % of the hole's pressure).
permeable=(--set coupling.flaw_water=pore_pressure --set "hydraulics.permeability=1e-4 m/s"
           --set "hydraulics.aperture=2.5e-5 m" --set seepage.integration=implicit
           --set "coupling.seepage_dt=2e-6 s"
           --set "hydraulics.boundaries=[$(printf '{where={edge="%s"},pressure="0 Pa"},' \
                                            left right bottom top | sed 's/,$//')]")
run() { # NAME SPACING_MM SIGMA_H SIGMA_h [OVERRIDES...]
    local name=$1 dx=$2 big=$3 small=$4
    shift 4
    # shellcheck disable=SC2053
    [[ $name == $only ]] || return 0
    rm -rf "${work:?}/$name"
    /usr/bin/time -f "%e" -o "$work/$name.time" \
        "$build/ehmsph" run "$example" --quiet --out "$work/$name" \
        --set "domain.spacing=$dx mm" \
        --set "loading.tractions.0.pressure.value=$big MPa" \
        --set "loading.tractions.1.pressure.value=$big MPa" \
        --set "loading.tractions.2.pressure.value=$small MPa" \
        --set "loading.tractions.3.pressure.value=$small MPa" "$@"
    echo "$name: wall $(cat "$work/$name.time") s"
}
for dx in 1 0.625; do
    run "traction-6-3-dx$dx" "$dx" 6 3
    run "pore-6-3-dx$dx" "$dx" 6 3 "${permeable[@]}"
    run "traction-9-3-dx$dx" "$dx" 9 3
    run "traction-6-6-dx$dx" "$dx" 6 6
done
run "traction-6-3-dx1-slow" 1 6 3 --set "flaws.0.water_pressure.ramp=4e-3 s" \
    --set "time.end_time=2.8e-3 s"
/usr/bin/python3 bench/cases/borehole_figures.py "$work" docs/figures/borehole_breakdown.png \
    docs/validation.md >"$work/table.md"
cat "$work/table.md"
