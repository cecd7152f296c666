#!/usr/bin/env bash
# Small runs: wall time against CPU time of tests/data/small_crack.toml (a dry fracture run)
# for 20,000 steps at three spacings, 2 threads and 1, OMP_WAIT_POLICY=passive. Wall over CPU
# near 1 means the threads work instead of waiting to be woken.
# Usage: bench/cases/small_runs.sh [EHMSPH_BINARY...]   (default build/release/ehmsph)
set -euo pipefail
cd "$(dirname "$0")/../.."
binaries=("${@:-build/release/ehmsph}")
export OMP_WAIT_POLICY=passive
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "| binary | spacing | particles | threads | wall s | user s | sys s | wall / CPU |"
echo "|---|---|---|---|---|---|---|---|"
for dx in 0.5 0.35 0.25; do
    for threads in 2 1; do
        for b in "${binaries[@]}"; do
            /usr/bin/time -f "%e %U %S" -o "$work/time" "$b" run tests/data/small_crack.toml \
                --out "$work/run" --force --quiet --threads "$threads" \
                --set time.steps=20000 --set "domain.spacing=$dx mm"
            read -r wall user sys <"$work/time"
            n=$(/usr/bin/python3 -c "import json; print(json.load(open('$work/run/summary.json'))['particles'])")
            ratio=$(/usr/bin/python3 -c "print(f'{$wall / max($user + $sys, 1e-9):.2f}')")
            echo "| $b | $dx mm | $n | $threads | $wall | $user | $sys | $ratio |"
        done
    done
done
