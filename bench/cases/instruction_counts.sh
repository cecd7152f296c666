#!/bin/bash
# Instructions executed, before and after a change, counted by callgrind: a measure of the code's
# own work that does not move with the machine's load (wall times on a shared 2-core machine
# vary by up to 45 % between rounds of the same binary; bench/README.md).
#   bench/cases/instruction_counts.sh BEFORE_BUILD_DIR AFTER_BUILD_DIR [STEPS of small_crack]
# Each build dir holds ehmsph and bench/ehm_bench (cmake --preset release). Micro-benchmarks run
# one iteration (--benchmark_min_time tiny) with collection on inside the benchmarked call only;
# end-to-end runs count the whole program (setup and output included) on one thread.
set -euo pipefail
before=$1 after=$2 steps=${3:-2000}
here=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive

# callgrind's total of the collected events (Ir) in one output file
total() { grep -E '^(summary|totals):' "$1" | head -1 | awk '{print $2}'; }

micro() { # build benchmark function-to-collect
    local out="$work/micro.$RANDOM"
    valgrind --tool=callgrind --callgrind-out-file="$out" --collect-atstart=no \
        --toggle-collect="$3" "$1/bench/ehm_bench" --benchmark_filter="^$2\$" \
        --benchmark_min_time=0.000000001 > /dev/null 2>&1
    total "$out"
}

whole() { # build scenario [--set ...]
    local build=$1 scenario=$2 out="$work/run.$RANDOM"
    shift 2
    valgrind --tool=callgrind --callgrind-out-file="$out" "$build/ehmsph" run "$scenario" \
        --out "$work/folder" --force "$@" > /dev/null 2>&1
    total "$out"
}

# The seepage stepper's name before and after the stepper refactoring.
seepage_step() { nm -C "$1/bench/ehm_bench" | grep -oE 'ehm::Seepage(Run|Stepper)<2>::step\(double\)' | head -1; }

printf '%-34s %16s %16s %8s\n' case before after change
row() { awk -v n="$1" -v a="$2" -v b="$3" 'BEGIN { printf "%-34s %16.0f %16.0f %+7.2f%%\n", n, a, b, 100 * (b - a) / a }'; }
for bench in paper_2d/200/1/real_time brookshaw_2d/200/1/real_time; do
    row "$bench" "$(micro "$before" "$bench" "$(seepage_step "$before")")" \
        "$(micro "$after" "$bench" "$(seepage_step "$after")")"
done
row solid_2d/141/1/real_time "$(micro "$before" solid_2d/141/1/real_time 'ehm::SolidModel<2>::step(double)')" \
    "$(micro "$after" solid_2d/141/1/real_time 'ehm::SolidModel<2>::step(double)')"
# The exact name: a pattern would also match the OpenMP bodies inside, and each match toggles.
scan='ehm::LinkFracture<2>::break_links(std::span<Eigen::Matrix<double, 2, 2, 0, 2, 2> const, 18446744073709551615ul>)'
row fracture_scan/141/1/40/real_time "$(micro "$before" fracture_scan/141/1/40/real_time "$scan")" \
    "$(micro "$after" fracture_scan/141/1/40/real_time "$scan")"
crack=(tests/data/small_crack.toml --set time.steps="$steps")
row "small_crack ($steps steps)" "$(whole "$before" "$here/${crack[0]}" "${crack[@]:1}")" \
    "$(whole "$after" "$here/${crack[0]}" "${crack[@]:1}")"
column=(examples/consolidation.toml --set 'time.end_time=2e-4 s')
row "consolidation (to 2e-4 s)" "$(whole "$before" "$here/${column[0]}" "${column[@]:1}")" \
    "$(whole "$after" "$here/${column[0]}" "${column[@]:1}")"
