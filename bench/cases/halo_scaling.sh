#!/usr/bin/env bash
# Halo volume per rank, measured from the decomposition (`ehmsph check --ranks N`: exact counts
# of the partners other ranks own) and modelled out to 1,024 ranks, for bench/README.md
# ("Halo volume and the scaling model"). Nothing is distributed: the counts are those a run on
# N ranks will exchange, and the time per step is a model with the network figures below.
#
# Usage: bench/cases/halo_scaling.sh [BUILD_DIR]   (default build/release; about 3 minutes)
# Environment: EHM_SEEPAGE_RATE, EHM_SOLID_RATE: the one-core rates of the model (particle-
# steps/s; defaults: the paper-scheme seepage and the solid step of bench/README.md's
# micro-benchmarks at 10^6 particles on one thread).
#
# Model, per step and per rank (the slowest rank: the largest part, the largest halo):
#   compute  = particles / R, R the one-core rate measured on this machine (argument below);
#   exchange = messages x neighbours x alpha + halo x bytes / beta, the halo's fields for each
#              exchange of the step;
#   efficiency = t(1) / (N t(N)) for strong scaling (a fixed sample), t(1) / t(N) for weak
#   scaling (a fixed size per rank), compute and exchange added (no overlap: the bound that
#   computing the interior while the halo is in flight improves on).
# Network assumed: alpha = 2 us per message, beta = 1 GB/s per rank (an HDR InfiniBand link of
# 25 GB/s shared by the 24 ranks of a node). Fields exchanged:
#   seepage (paper scheme, explicit): H before the Darcy pass and v before the divergence:
#     2 messages, 8 + 8 Dim bytes per halo particle;
#   solid: x and v before F (16 Dim bytes), then F, P and the cofactor before the link forces
#     (24 Dim^2 bytes): 2 messages.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build/release}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The decomposition table of `check` as "ranks max_particles max_halo max_neighbours
# sum_halo imbalance" (one rank: no table, the owned particles and no halo).
measure() { # FILE RANKS [--set ...]
    local file=$1 ranks=$2
    shift 2
    "$build/ehmsph" check "$file" --ranks "$ranks" "$@" | awk -v n="$ranks" '
        /decomposition/ { match($0, /weight [0-9.]+/); imb = substr($0, RSTART + 7, RLENGTH - 7) }
        $1 ~ /^[0-9]+$/ && NF == 6 {
            if ($2 > p) p = $2; if ($3 > h) h = $3; if ($6 > m) m = $6; s += $3 }
        /^ *particles +[0-9]+/ { owned = $2 + ($3 == "rock," ? $4 : 0) }
        END { if (p == "") { p = owned; h = 0; m = 0; s = 0; imb = "1.000" }
              print n, p, h, m, s, imb }'
}

model() { # NAME RATE DIM KIND SCALING < measurements  (SCALING: strong or weak)
    /usr/bin/python3 -c '
import sys
name, rate, dim, kind, scaling = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), sys.argv[4], sys.argv[5]
alpha, beta = 2e-6, 1e9
if kind == "seepage":
    messages, per_halo = 2, 8 + 8 * dim
else:
    messages, per_halo = 2, 16 * dim + 24 * dim * dim
rows = [list(map(float, l.split())) for l in sys.stdin if l.strip()]
t1 = rows[0][1] / rate
print(f"{name} (one-core rate {rate:.3g} particle-steps/s, {per_halo} bytes per halo particle per step)")
print()
print("| ranks | particles per rank (max) | halo (max) | halo / particles | neighbours (max) | weight imbalance | compute per step | exchange per step | efficiency |")
print("|---|---|---|---|---|---|---|---|---|")
for n, p, h, m, s, imb in rows:
    compute = p / rate
    exchange = messages * m * alpha + h * per_halo / beta if n > 1 else 0.0
    t = compute + exchange
    eff = t1 / (n * t) if scaling == "strong" else t1 / t
    print(f"| {int(n)} | {int(p):,} | {int(h):,} | {h / p:.3f} | {int(m)} | {imb:.3f} | {compute * 1e3:.3g} ms | {exchange * 1e3:.3g} ms | {100 * eff:.0f} % |")
print()
' "$@"
}

ranks="1 2 4 8 16 32 64 128 256 512 1024"

# Strong scaling: the 10^6-particle seepage and a 2 x 10^5-particle solid, fixed sizes.
for n in $ranks; do measure bench/cases/seepage_1m.toml "$n"; done > "$work/seepage"
model "Strong scaling, 2D seepage, 10^6 particles (bench/cases/seepage_1m.toml)" \
    "${EHM_SEEPAGE_RATE:-3.0e7}" 2 seepage strong < "$work/seepage"
for n in $ranks; do
    measure examples/elastic_block.toml "$n" --set 'domain.spacing="0.2 mm"'
done > "$work/solid"
model "Strong scaling, 2D solid, 2.4 x 10^5 particles (examples/elastic_block.toml at 0.2 mm)" \
    "${EHM_SOLID_RATE:-2.1e6}" 2 solid strong < "$work/solid"

# Weak scaling: 250,000 seepage particles per rank (500 x 500 each), 1, 4 and 16 ranks (the
# second well moved inside the smallest box).
for n in 1 4 16; do
    side=$(/usr/bin/python3 -c "import math; print(int(200 * math.sqrt($n)))")
    measure bench/cases/seepage_1m.toml "$n" \
        --set "domain.box=[[\"0 m\", \"0 m\"], [\"$side m\", \"$side m\"]]" \
        --set 'hydraulics.boundaries.1.where.box=[["94 m", "94 m"], ["106 m", "106 m"]]'
done > "$work/weak"
model "Weak scaling, 2D seepage, 250,000 particles per rank" \
    "${EHM_SEEPAGE_RATE:-3.0e7}" 2 seepage weak < "$work/weak"
