#!/usr/bin/env bash
# Before/after comparison of the examples: every example, run before and after a change,
# writes byte-identical history.csv, cracks.csv, lines, probes and summary.json values,
# timings aside. Run the examples with the binary built before the change into one root and
# with the binary built after it into another, then compare the two roots.
#
# Usage:
#   bench/cases/compare_runs.sh run BINARY OUTROOT
#       Runs every examples/*.toml with BINARY into OUTROOT/<example-stem>/ (--quiet --force,
#       --threads 1, OMP_WAIT_POLICY=passive), two examples at a time, and prints each
#       example's wall time. The console output of a run is kept in OUTROOT/<stem>.log.
#       A failed run is reported and the others go on; the exit status is non-zero if any
#       failed.
#   bench/cases/compare_runs.sh compare REFROOT NEWROOT
#       Compares, per example, history.csv, cracks.csv, lines/*.csv and probes/*.csv byte for
#       byte (cmp), summary.json after dropping the timing and machine keys (wall_seconds,
#       time_loop_seconds, particle_steps_per_second, threads, fracture.bookkeeping_seconds,
#       coupling.seconds, any key named "seconds" or ending in "_seconds", at any depth), and
#       the names of fields/*.vtu and images/*.png. An example whose run failed on both
#       sides (no summary.json) counts as the same when the files it wrote until then and
#       the "error" lines of ROOT/<stem>.log agree. Prints "same" or what differs per
#       example and a final "N same, M differ"; exit status 0 only if all are the same.
#
# Environment:
#   EHM_COMPARE_EXAMPLES  space-separated example stems (e.g. "consolidation five_spot") to
#                         restrict the set, run in that order (longest first is quickest);
#                         default: every examples/*.toml, in alphabetical order.
#   EHM_COMPARE_JOBS      examples run at once by "run" (default 2; each with --threads 1).
# Results do not depend on the thread count, so the two roots may come from different
# machines; the vtu/png files themselves are not compared, only their names.
set -uo pipefail

usage() {
    sed -n '2,/^set -uo/{/^set -uo/d;s/^# \{0,1\}//;p}' "$0" >&2
    exit 2
}

# Absolute path of $1 (which need not exist yet), relative to the caller's directory.
abspath() {
    case $1 in
        /*) printf '%s\n' "$1" ;;
        *) printf '%s\n' "$PWD/$1" ;;
    esac
}

repo=$(cd "$(dirname "$0")/../.." && pwd)

# The example stems, in order: EHM_COMPARE_EXAMPLES or every examples/*.toml.
stems() {
    local list f
    read -ra list <<<"${EHM_COMPARE_EXAMPLES:-}"
    if ((${#list[@]})); then
        printf '%s\n' "${list[@]}"
    else
        for f in "$repo"/examples/*.toml; do
            [[ -e $f ]] || continue
            f=${f##*/}
            printf '%s\n' "${f%.toml}"
        done
    fi
}

# ---------------------------------------------------------------------------------------
# run BINARY OUTROOT
# ---------------------------------------------------------------------------------------
run_one() { # STEM BINARY OUTROOT STATUSDIR
    local stem=$1 bin=$2 root=$3 status=$4
    local toml=examples/$stem.toml log=$root/$stem.log rc t0 t1 wall state=""
    if [[ ! -f $repo/$toml ]]; then
        echo "no such example: $toml" >"$log"
        rc=127
        wall=0.000
    else
        t0=$(date +%s%N)
        (cd "$repo" && OMP_WAIT_POLICY=passive "$bin" run "$toml" --out "$root/$stem" \
            --quiet --force --threads 1) >"$log" 2>&1
        rc=$?
        t1=$(date +%s%N)
        wall=$(( (t1 - t0) / 1000000 ))
        wall=$(printf '%d.%03d' $((wall / 1000)) $((wall % 1000)))
        if [[ -f $root/$stem/summary.json ]]; then
            state=$(/usr/bin/python3 -c 'import json, sys
print(json.load(open(sys.argv[1])).get("status", "?"))' "$root/$stem/summary.json" 2>/dev/null)
        fi
    fi
    echo "$rc" >"$status/$stem"
    if [[ $rc -eq 0 ]]; then
        printf '%-24s wall %9s s  %s\n' "$stem" "$wall" "${state:+status $state}"
    else
        printf '%-24s wall %9s s  FAILED (exit %d, see %s)\n' "$stem" "$wall" "$rc" "$log"
        tail -n 5 "$log" | sed 's/^/    /'
    fi
}

cmd_run() {
    [[ $# -eq 2 ]] || usage
    local bin root njobs stem t0 t1 n=0 failed=0 rc
    bin=$(abspath "$1")
    root=$(abspath "$2")
    njobs=${EHM_COMPARE_JOBS:-2}
    if [[ ! -x $bin ]]; then
        echo "compare_runs.sh: $1 is not an executable" >&2
        exit 2
    fi
    mkdir -p "$root" || exit 2
    status=$(mktemp -d)   # global: the EXIT trap needs it
    trap 'rm -rf "$status"' EXIT
    echo "running the examples with $bin into $root ($njobs at a time, 1 thread each)"
    t0=$(date +%s)
    while read -r stem; do
        while (($(jobs -rp | wc -l) >= njobs)); do
            wait -n
        done
        run_one "$stem" "$bin" "$root" "$status" &
        n=$((n + 1))
    done < <(stems)
    wait
    t1=$(date +%s)
    while read -r stem; do
        rc=$(cat "$status/$stem" 2>/dev/null || echo 1)
        if [[ $rc -ne 0 ]]; then
            failed=$((failed + 1))
        fi
    done < <(stems)
    echo "$n examples in $((t1 - t0)) s, $failed failed"
    [[ $failed -eq 0 ]]
}

# ---------------------------------------------------------------------------------------
# compare REFROOT NEWROOT
# ---------------------------------------------------------------------------------------

# The first difference of two summary.json files, timings and machine keys aside; prints
# nothing when they agree, exit status 2 if a file cannot be read.
summary_diff() { # REF NEW
    /usr/bin/python3 - "$1" "$2" <<'EOF'
import json, math, sys

DROP = {"wall_seconds", "setup_seconds", "time_loop_seconds", "particle_steps_per_second", "threads",
        "fracture.bookkeeping_seconds", "coupling.seconds"}

def timing(path, key):
    return path in DROP or key == "seconds" or key.endswith("_seconds")

def strip(value, prefix=""):
    if isinstance(value, dict):
        return {k: strip(v, prefix + k + ".") for k, v in value.items()
                if not timing(prefix + k, k)}
    if isinstance(value, list):
        return [strip(v, prefix) for v in value]
    return value

def same(a, b):
    if type(a) is not type(b):
        return False
    if isinstance(a, float):
        return a == b and math.copysign(1.0, a) == math.copysign(1.0, b) or (a != a and b != b)
    return a == b

diffs = []

def walk(a, b, path):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in list(a) + [k for k in b if k not in a]:
            p = path + "." + k if path else k
            if k not in a:
                diffs.append((p, "absent", json.dumps(b[k])))
            elif k not in b:
                diffs.append((p, json.dumps(a[k]), "absent"))
            else:
                walk(a[k], b[k], p)
    elif isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        for i, (x, y) in enumerate(zip(a, b)):
            walk(x, y, "%s[%d]" % (path, i))
    elif not same(a, b):
        diffs.append((path or "(top)", json.dumps(a), json.dumps(b)))

try:
    ref, new = (strip(json.load(open(f))) for f in sys.argv[1:3])
except (OSError, ValueError) as e:
    print("summary.json unreadable (%s)" % e)
    sys.exit(2)
walk(ref, new, "")
if diffs:
    path, a, b = diffs[0]
    short = lambda s: s if len(s) <= 40 else s[:37] + "..."
    more = " and %d more key(s)" % (len(diffs) - 1) if len(diffs) > 1 else ""
    print("summary.json %s: %s vs %s%s" % (path, short(a), short(b), more))
EOF
}

# The files under DIR that match the glob patterns, one relative name a line, sorted.
listing() { # DIR PATTERN...
    local dir=$1
    shift
    (
        cd "$dir" 2>/dev/null || exit 0
        shopt -s nullglob
        for pattern in "$@"; do
            for f in $pattern; do # unquoted: expanded here, inside DIR
                [[ -f $f ]] && printf '%s\n' "$f"
            done
        done
    ) | LC_ALL=C sort
}

compare_one() { # REFDIR NEWDIR; prints the differences, one a line
    local ref=$1 new=$2 f only
    if [[ ! -d $ref || ! -d $new ]]; then
        [[ -d $ref ]] || echo "no folder in the reference root"
        [[ -d $new ]] || echo "no folder in the new root"
        return
    fi
    # Byte-compared files: the same set on both sides, then cmp each.
    local kinds=("history.csv" "cracks.csv" "lines/*.csv" "probes/*.csv")
    only=$(comm -23 <(listing "$ref" "${kinds[@]}") <(listing "$new" "${kinds[@]}") | tr '\n' ' ')
    [[ -n $only ]] && echo "only in the reference: ${only% }"
    only=$(comm -13 <(listing "$ref" "${kinds[@]}") <(listing "$new" "${kinds[@]}") | tr '\n' ' ')
    [[ -n $only ]] && echo "only in the new: ${only% }"
    local differ=()
    while read -r f; do
        cmp -s "$ref/$f" "$new/$f" || differ+=("$f")
    done < <(comm -12 <(listing "$ref" "${kinds[@]}") <(listing "$new" "${kinds[@]}"))
    ((${#differ[@]})) && echo "differ: ${differ[*]}"
    # Field frames and images: names only.
    local named=("fields/*.vtu" "images/*.png")
    only=$(comm -23 <(listing "$ref" "${named[@]}") <(listing "$new" "${named[@]}") | tr '\n' ' ')
    [[ -n $only ]] && echo "frames/images only in the reference: ${only% }"
    only=$(comm -13 <(listing "$ref" "${named[@]}") <(listing "$new" "${named[@]}") | tr '\n' ' ')
    [[ -n $only ]] && echo "frames/images only in the new: ${only% }"
    # summary.json, timings aside.
    if [[ -f $ref/summary.json && -f $new/summary.json ]]; then
        summary_diff "$ref/summary.json" "$new/summary.json"
    elif [[ -f $ref/summary.json ]]; then
        echo "summary.json only in the reference"
    elif [[ -f $new/summary.json ]]; then
        echo "summary.json only in the new"
    else
        # Failed on both sides (run's exit status said so): the outputs written until the
        # failure are compared above, and the error lines of the logs here.
        local e1 e2
        e1=$(grep -s '^error' "$ref.log")
        e2=$(grep -s '^error' "$new.log")
        if [[ $e1 != "$e2" ]]; then
            local i=0
            while [[ ${e1:i:1} == "${e2:i:1}" ]]; do i=$((i + 1)); done
            i=$((i > 20 ? i - 20 : 0))
            echo "no summary.json on either side and the errors differ:" \
                "'...${e1:i:70}...' vs '...${e2:i:70}...'"
        fi
    fi
}

cmd_compare() {
    [[ $# -eq 2 ]] || usage
    local ref new stem out nsame=0 ndiffer=0
    ref=$(abspath "$1")
    new=$(abspath "$2")
    for d in "$ref" "$new"; do
        if [[ ! -d $d ]]; then
            echo "compare_runs.sh: no folder $d" >&2
            exit 2
        fi
    done
    while read -r stem; do
        out=$(compare_one "$ref/$stem" "$new/$stem")
        if [[ -z $out ]]; then
            if [[ -f $ref/$stem/summary.json ]]; then
                printf '%-24s same\n' "$stem"
            else
                printf '%-24s same (the run failed on both sides, at the same place)\n' "$stem"
            fi
            nsame=$((nsame + 1))
        else
            printf '%-24s %s\n' "$stem" "$(sed '2,$s/^/; /' <<<"$out" | tr -d '\n')"
            ndiffer=$((ndiffer + 1))
        fi
    done < <(stems)
    echo "$nsame same, $ndiffer differ"
    [[ $ndiffer -eq 0 ]]
}

case ${1:-} in
    run) shift; cmd_run "$@" ;;
    compare) shift; cmd_compare "$@" ;;
    *) usage ;;
esac
