#!/usr/bin/env bash
# End-to-end seepage throughput (particle-steps per second of the time loop, from
# summary.json) and peak memory (max RSS) at 40k and 1M particles, 1 and 2 threads.
# Usage: bench/cases/run_throughput.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=${1:-build/release}/ehmsph
out=out/bench
mkdir -p "$out"
export OMP_WAIT_POLICY=passive
printf "%-10s %-10s %-8s %-22s %-14s %s\n" particles scheme threads particle_steps_per_s max_rss_MiB bytes_per_particle
for spacing in 2 0.4; do
    for scheme in paper brookshaw; do
        for threads in 1 2; do
            dir="$out/s${spacing}_${scheme}_${threads}"
            rm -rf "$dir"
            rss=$( { /usr/bin/time -f "%M" "$bin" run bench/cases/seepage_1m.toml --quiet --out "$dir" --threads "$threads" \
                     --set domain.spacing=$spacing --set seepage.scheme=$scheme >/dev/null; } 2>&1 | tail -1 )
            n=$(python3 -c "import json;print(json.load(open('$dir/summary.json'))['particles'])")
            rate=$(python3 -c "import json;print('%.3g' % json.load(open('$dir/summary.json'))['particle_steps_per_second'])")
            printf "%-10s %-10s %-8s %-22s %-14s %s\n" "$n" "$scheme" "$threads" "$rate" "$((rss / 1024))" "$((rss * 1024 / n))"
        done
    done
done
