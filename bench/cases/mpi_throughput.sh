#!/usr/bin/env bash
# Distributed throughput on 1 rank x 1 thread, 2 ranks x 1 thread and 1 rank x 2 threads:
#   - seepage: bench/cases/seepage_1m.toml (10^6 particles, explicit, 200 steps), both schemes;
#   - solid: bench/cases/solid_245k.toml (245,000 particles, the 4.2 dry geometry, 200 steps).
# Particle-steps per second of the time loop (summary.json: all particle-steps over the
# slowest rank's loop time), the whole run's wall time (with the outputs, which in a
# distributed run gather the state), the largest process's max RSS, and whether history.csv
# is the one-rank run's byte for byte. Best of REPEATS runs (default 3).
# Usage: bench/cases/mpi_throughput.sh [BUILD_DIR] [REPEATS]
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=$(realpath "${1:-build/release}/ehmsph")
repeats=${2:-3}
out=out/bench-mpi
mkdir -p "$out"
export OMP_WAIT_POLICY=passive OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
printf "%-10s %-6s %-8s %-22s %-10s %-12s %s\n" case ranks threads particle_steps_per_s wall_s \
    max_rss_MiB history
for name in paper brookshaw solid; do
    case=bench/cases/seepage_1m.toml
    extra=(--set seepage.scheme="$name")
    if [[ $name == solid ]]; then
        case=bench/cases/solid_245k.toml
        extra=()
    fi
    for layout in "1 1" "2 1" "1 2"; do
        read -r ranks threads <<<"$layout"
        best=0 wall=1e9 rss=0
        dir="$out/${name}_${ranks}x${threads}"
        for _ in $(seq 1 "$repeats"); do
            rm -rf "$dir"
            launch=("$bin")
            [[ $ranks -gt 1 ]] && launch=(mpiexec -n "$ranks" --bind-to core "$bin")
            r=$( { /usr/bin/time -f "%M" "${launch[@]}" run "$case" --quiet --out "$dir" \
                   --threads "$threads" "${extra[@]}" --set time.steps=200 >/dev/null; } 2>&1 |
                 tail -1 )
            read -r rate w < <(python3 -c "import json;j=json.load(open('$dir/summary.json'));print(j['particle_steps_per_second'], j['wall_seconds'])")
            best=$(python3 -c "print(max($best, $rate))")
            wall=$(python3 -c "print(min($wall, $w))")
            rss=$r
        done
        same=reference
        [[ "$layout" != "1 1" ]] && { cmp -s "$dir/history.csv" "$out/${name}_1x1/history.csv" && same=identical || same=DIFFERS; }
        printf "%-10s %-6s %-8s %-22.3g %-10.3g %-12s %s\n" "$name" "$ranks" "$threads" "$best" \
            "$wall" "$((rss / 1024))" "$same"
    done
done
