#!/usr/bin/env bash
# Builds the scenario fuzzer with clang, replays the saved findings (each must now be refused
# cleanly) and fuzzes for a bounded time.
#     bash fuzz/run.sh [SECONDS]        (default 120)
# The seeds (fuzz/corpus) are read, never written; the inputs the fuzzer adds are kept in
# build/fuzz/corpus, so repeated runs carry on from where the last one stopped. Exits non-zero
# on a finding (crash, sanitizer report, exception other than InputError, timeout, memory
# limit): the input lies in build/fuzz/artifacts/; reproduce it with
#     build/fuzz/fuzz/ehm_fuzz_scenario FILE
# and keep it, described in docs/reliability.md, under fuzz/findings/.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:-120}
build=build/fuzz
cxx=${EHM_FUZZ_CXX:-clang++-14}

if [[ ! -f $build/build.ninja ]]; then
    cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DCMAKE_CXX_COMPILER="$cxx" -DEHM_BUILD_FUZZ=ON -DEHM_BUILD_TESTS=OFF \
        -DEHM_BUILD_BENCH=OFF -DEHM_BUILD_PYTHON=OFF -DEHM_WITH_PETSC=OFF >/dev/null
fi
cmake --build "$build" --target ehm_fuzz_scenario -j 2

fuzzer=$build/fuzz/ehm_fuzz_scenario
mkdir -p "$build/corpus" "$build/artifacts"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

shopt -s nullglob
findings=(fuzz/findings/*.toml)
if ((${#findings[@]} > 0)) &&
    ! "$fuzzer" -artifact_prefix="$build/artifacts/" "${findings[@]}" >"$build/replay.log" 2>&1; then
    tail -n 40 "$build/replay.log" >&2
    echo "fuzz: a saved finding under fuzz/findings/ still fails (above)" >&2
    exit 1
fi
echo "fuzz: ${#findings[@]} saved findings replayed cleanly"

# -max_len: twice the largest example; -timeout: a scenario is read in microseconds, so 10 s
# per input is a hang; -rss_limit_mb: well under the memory of a small CI machine.
rc=0
"$fuzzer" "$build/corpus" fuzz/corpus \
    -dict=fuzz/scenario.dict -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
    -max_total_time="$seconds" -print_final_stats=1 -artifact_prefix="$build/artifacts/" || rc=$?
if ((rc != 0)); then
    echo "fuzz: a finding (exit $rc); its input is in $build/artifacts/:" >&2
    ls -t "$build/artifacts" | head -n 5 >&2
fi
exit "$rc"
