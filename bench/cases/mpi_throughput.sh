#!/usr/bin/env bash
# Distributed seepage throughput: bench/cases/seepage_1m.toml (10^6 particles, explicit, 200
# steps) on 1 rank x 1 thread, 2 ranks x 1 thread and 1 rank x 2 threads, both schemes;
# particle-steps per second of the time loop (summary.json: all particle-steps over the
# slowest rank's loop time), the largest process's max RSS, and whether history.csv is the
# one-rank run's byte for byte. Best of REPEATS runs (default 3).
# Usage: bench/cases/mpi_throughput.sh [BUILD_DIR] [REPEATS]
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=$(realpath "${1:-build/release}/ehmsph")
repeats=${2:-3}
out=out/bench-mpi
mkdir -p "$out"
export OMP_WAIT_POLICY=passive OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
printf "%-10s %-6s %-8s %-22s %-12s %s\n" scheme ranks threads particle_steps_per_s max_rss_MiB history
for scheme in paper brookshaw; do
    for layout in "1 1" "2 1" "1 2"; do
        read -r ranks threads <<<"$layout"
        best=0 rss=0
        dir="$out/${scheme}_${ranks}x${threads}"
        for _ in $(seq 1 "$repeats"); do
            rm -rf "$dir"
            launch=("$bin")
            [[ $ranks -gt 1 ]] && launch=(mpiexec -n "$ranks" --bind-to core "$bin")
            r=$( { /usr/bin/time -f "%M" "${launch[@]}" run bench/cases/seepage_1m.toml --quiet \
                   --out "$dir" --threads "$threads" --set seepage.scheme="$scheme" \
                   --set time.steps=200 >/dev/null; } 2>&1 | tail -1 )
            rate=$(python3 -c "import json;print(json.load(open('$dir/summary.json'))['particle_steps_per_second'])")
            best=$(python3 -c "print(max($best, $rate))")
            rss=$r
        done
        same=reference
        [[ "$layout" != "1 1" ]] && { cmp -s "$dir/history.csv" "$out/${scheme}_1x1/history.csv" && same=identical || same=DIFFERS; }
        printf "%-10s %-6s %-8s %-22.3g %-12s %s\n" "$scheme" "$ranks" "$threads" "$best" "$((rss / 1024))" "$same"
    done
done
