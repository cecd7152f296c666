#!/usr/bin/env bash
# How much of the 4.2 sample's pressure effect one run resolves: examples/single_flaw.toml at
# 0.5, 1.0 and 2.0 MPa with three Weibull seeds (the strengths' draw, Eq 28; seed 1 is the
# shipped one), everything else as shipped. Prints each seed's peaks and strength drops and
# their mean and spread beside the paper's drops (Table 3: -5.52 % at 1.0 MPa, -9.36 % at
# 2.0 MPa); docs/validation.md quotes the table. Writes out/validation/seed_scatter/.
# Usage: bench/cases/seed_scatter_4_2.sh [BUILD_DIR] [JOBS]   (default build/release, 2 runs
# at a time on one thread each; about 8 minutes on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build/release}
jobs=${2:-2}
work=out/validation/seed_scatter
mkdir -p "$work"
export OMP_WAIT_POLICY=passive OMP_NUM_THREADS=1
run() { # SEED PRESSURE_MPA
    local name="seed$1-p$2"
    rm -rf "${work:?}/$name"
    /usr/bin/time -f "%e" -o "$work/$name.time" "$build/ehmsph" run examples/single_flaw.toml \
        --quiet --out "$work/$name" --set "material.weibull.seed=$1" \
        --set "flaws.0.water_pressure=$2 MPa"
    echo "$name: wall $(cat "$work/$name.time") s"
}
export -f run
export build work
printf '%s\n' "1 0.5" "1 1.0" "1 2.0" "2 0.5" "2 1.0" "2 2.0" "3 0.5" "3 1.0" "3 2.0" |
    xargs -P "$jobs" -L 1 bash -c 'run $0 $1'
/usr/bin/python3 - "$work" <<'EOF' | tee "$work/table.md"
import json, statistics, sys
work = sys.argv[1]
paper = {"1.0": -5.52, "2.0": -9.36}
peak = {}
for seed in ("1", "2", "3"):
    for p in ("0.5", "1.0", "2.0"):
        with open(f"{work}/seed{seed}-p{p}/summary.json") as f:
            peak[seed, p] = json.load(f)["peak_stress_Pa"] / 1e6
print("| Weibull seed | peak at 0.5 / 1.0 / 2.0 MPa (MPa) | drop at 1.0 MPa | drop at 2.0 MPa |")
print("|---|---|---|---|")
drops = {"1.0": [], "2.0": []}
for seed in ("1", "2", "3"):
    row = [100 * (peak[seed, p] / peak[seed, "0.5"] - 1) for p in ("1.0", "2.0")]
    drops["1.0"].append(row[0])
    drops["2.0"].append(row[1])
    print(f"| {seed} | {peak[seed, '0.5']:.2f} / {peak[seed, '1.0']:.2f} / "
          f"{peak[seed, '2.0']:.2f} | {row[0]:+.2f} % | {row[1]:+.2f} % |")
peaks05 = [peak[s, "0.5"] for s in ("1", "2", "3")]
print(f"| mean (sample standard deviation) | 0.5 MPa: {statistics.mean(peaks05):.2f} "
      f"({statistics.stdev(peaks05):.2f}) | "
      + " | ".join(f"{statistics.mean(drops[p]):+.2f} % ({statistics.stdev(drops[p]):.2f}), "
                   f"paper {paper[p]:+.2f} %" for p in ("1.0", "2.0")) + " |")
EOF
