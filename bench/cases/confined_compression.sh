#!/usr/bin/env bash
# Homogeneous block in confined plane-strain compression (bench/cases/confined_block.toml):
# sigma_3 = 0 / 2 / 5 MPa, damage.broken_links = "contact" and "free"; prints the peaks and
# residuals against sigma_c + K_p sigma_3 and K_p(phi_r) sigma_3 (docs/validation.md,
# "Confined compression"), and writes out/validation/confined/table.md.
# Usage: bench/cases/confined_compression.sh [BUILD_DIR] [JOBS]   (default build/release, 2
# runs at a time on one thread each; about 1 minute per run)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build/release}
jobs=${2:-2}
work=out/validation/confined
mkdir -p "$work"
export OMP_WAIT_POLICY=passive OMP_NUM_THREADS=1
run() { # SIGMA_3_MPA BROKEN_LINKS
    local name="s$1-$2"
    rm -rf "${work:?}/$name"
    /usr/bin/time -f "%e" -o "$work/$name.time" "$build/ehmsph" run \
        bench/cases/confined_block.toml --quiet --out "$work/$name" \
        --set "loading.tractions.0.pressure.value=$1 MPa" \
        --set "loading.tractions.1.pressure.value=$1 MPa" --set "damage.broken_links=$2"
    echo "$name: wall $(cat "$work/$name.time") s"
}
export -f run
export build work
printf '%s\n' "0 contact" "2 contact" "5 contact" "0 free" "2 free" "5 free" |
    xargs -P "$jobs" -L 1 bash -c 'run $0 $1'
/usr/bin/python3 - "$work" >"$work/table.md" <<'PY'
import json, math, sys
work = sys.argv[1]
phi = math.radians(30.0)
sigma_c = 2 * 10.0 * math.cos(phi) / (1 - math.sin(phi))
kp = (1 + math.sin(phi)) / (1 - math.sin(phi))
print("| sigma_3 (MPa) | broken links | peak (MPa) | sigma_c + K_p sigma_3 (MPa) | difference "
      "| residual (MPa) | K_p(phi_r) sigma_3 (MPa) | shear breaks | wall (s) |")
print("|---|---|---|---|---|---|---|---|---|")
for mode in ("contact", "free"):
    for s3 in (0, 2, 5):
        name = f"s{s3}-{mode}"
        j = json.load(open(f"{work}/{name}/summary.json"))
        peak = j["peak_stress_Pa"] / 1e6
        residual = j["residual_stress_Pa"]
        residual = "-" if residual is None else f"{residual / 1e6:.2f}"
        want = sigma_c + kp * s3
        wall = open(f"{work}/{name}.time").read().strip()
        print(f"| {s3} | {mode} | {peak:.2f} | {want:.2f} | {100 * (peak / want - 1):+.1f} % "
              f"| {residual} | {kp * s3:.2f} | {j['fracture']['shear_breaks']} | {wall} |")
PY
cat "$work/table.md"
