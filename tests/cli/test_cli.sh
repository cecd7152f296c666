#!/usr/bin/env bash
# End-to-end tests of the ehmsph command line: exit codes, the error format, --set, and the
# output folder. CTest runs it as
#     bash tests/cli/test_cli.sh <path-to-ehmsph> <project-source-dir>
# Every check prints "ok - ..." or "not ok - ..." (followed by the offending output); the last
# line is "N passed, M failed" and the exit status is non-zero when any check failed.
#
# The bad-input corpus is tests/cli/bad/NN-short-name.toml: each is a small variation of one valid
# scenario. Its first line is "# expect: <substring of the error message>" and its second line
# "# at: LINE[:COL]" (where the error must point) or "# at: none" (no place can be given).
# Every case must exit 2, print "error: FILE:LINE:COL: ..." on stderr and write nothing.
#
# Scenarios are tiny (10 x 10 particles, 5 explicit steps): the whole script takes seconds.

set -u

if [[ $# -ne 2 ]]; then
    echo "usage: bash $0 <path-to-ehmsph> <project-source-dir>" >&2
    exit 2
fi
EHMSPH=$(realpath "$1")
SRC=$(realpath "$2")
if [[ ! -x $EHMSPH ]]; then
    echo "not ok - $EHMSPH is not an executable"
    echo "0 passed, 1 failed"
    exit 1
fi

WORK=$(mktemp -d "${TMPDIR:-/tmp}/ehmsph-cli.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
CAP=$WORK/.captured # stdout and stderr of the last command, kept outside the folders under test
mkdir -p "$CAP"
cd "$WORK" || exit 1
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
START_SECONDS=$SECONDS

passed=0
failed=0
RC=0
OUT=""
ERR=""

ok() {
    echo "ok - $1"
    passed=$((passed + 1))
}

# not_ok DESCRIPTION [DETAIL...]: the details (the offending output) are indented under the line.
not_ok() {
    echo "not ok - $1"
    shift
    local d
    for d in "$@"; do
        [[ -n $d ]] && printf '%s\n' "$d" | head -n 40 | sed 's/^/    # /'
    done
    failed=$((failed + 1))
}

# check DESCRIPTION CONDITION-RESULT(0/1) [DETAIL...]
check() {
    local what=$1 result=$2
    shift 2
    if [[ $result -eq 0 ]]; then ok "$what"; else not_ok "$what" "$@"; fi
}

# ehm ARGS...: runs ehmsph in the current folder; sets RC, OUT (stdout) and ERR (stderr).
ehm() {
    timeout 120 "$EHMSPH" "$@" >"$CAP/stdout" 2>"$CAP/stderr"
    RC=$?
    OUT=$(<"$CAP/stdout")
    ERR=$(<"$CAP/stderr")
}

# Describes the last command for a failure message.
last() {
    printf 'exit code: %s\nstdout: %s\nstderr: %s' "$RC" "$OUT" "$ERR"
}

# is_empty_dir DIR: true if DIR exists and holds nothing.
is_empty_dir() {
    [[ -d $1 ]] || return 1
    local entries
    entries=$(shopt -s dotglob nullglob; e=("$1"/*); echo "${#e[@]}")
    [[ $entries -eq 0 ]]
}

# ---------------------------------------------------------------------------------------------
# The valid tiny scenario: 10 x 10 particles at 1 m, two boundaries (a box and an edge), a cut
# flaw, a sampling line, 5 explicit steps, output every 2 steps.
cat >"$WORK/tiny.toml" <<'EOF'
# A tiny valid scenario for the command-line tests.
name = "tiny"
dimension = 2

[domain]
box = [["0 m", "0 m"], ["10 m", "10 m"]]
spacing = "1 m"

[hydraulics]
permeability = "0.0342 m/d"
porosity = 0.05
initial_pressure = "0 MPa"

[[hydraulics.boundaries]]
where = { box = [["0 m", "0 m"], ["2 m", "2 m"]] }
pressure = "8 MPa"

[[hydraulics.boundaries]]
where = { edge = "right" }
pressure = "-1 MPa"

[[flaws]]
center = ["5 m", "5 m"]
length = "3 m"
angle = "30 deg"

[seepage]
integration = "explicit"

[time]
steps = 5

[output]
every = 2
lines = [{ name = "diag", from = ["0 m", "0 m"], to = ["10 m", "10 m"], points = 11 }]
EOF
TINY=$WORK/tiny.toml

# The same sample with a box that is not a whole number of spacings: a run warns on stderr.
sed -e 's/\["10 m", "10 m"\]\]$/["10.5 m", "10 m"]]/' -e 's/^name = "tiny"/name = "trimmed"/' \
    "$TINY" >"$WORK/trimmed.toml"

# Checks the output folder of a run of tiny.toml; DESC names the run.
check_output_folder() {
    local dir=$1 desc=$2 f
    check "$desc: folder ${dir#"$WORK"/} exists" "$([[ -d $dir ]]; echo $?)" "$(ls -la "$(dirname "$dir")" 2>&1)"
    [[ -d $dir ]] || return

    f=$dir/summary.json
    check "$desc: summary.json says \"status\": \"completed\"" \
        "$(grep -Eq '"status": *"completed"' "$f" 2>/dev/null; echo $?)" "$(cat "$f" 2>&1)"
    check "$desc: summary.json has \"particles\": 100 and \"steps\": 5" \
        "$(grep -Eq '"particles": *100,?$' "$f" 2>/dev/null && grep -Eq '"steps": *5,?$' "$f"; echo $?)" \
        "$(cat "$f" 2>&1)"

    f=$dir/scenario.resolved.toml
    check "$desc: scenario.resolved.toml names the scenario and has SI values" \
        "$(grep -q "^name = 'tiny'" "$f" 2>/dev/null && grep -Eq '^spacing = 1(\.0)?$' "$f"; echo $?)" \
        "$(cat "$f" 2>&1)"

    f=$dir/history.csv
    local rows last_step
    rows=$(($(wc -l <"$f" 2>/dev/null || echo 1) - 1))
    last_step=$(tail -n 1 "$f" 2>/dev/null | cut -d, -f1)
    check "$desc: history.csv has the header step,time_s,... and rows up to step 5" \
        "$(head -n 1 "$f" 2>/dev/null | grep -q '^step,time_s' && [[ $rows -ge 2 && $last_step == 5 ]]; echo $?)" \
        "$(cat "$f" 2>&1)"

    local vtus pvd_ok=0 ref
    vtus=$(find "$dir/fields" -name '*.vtu' 2>/dev/null | wc -l)
    check "$desc: fields/ holds .vtu files (one per frame, >= 2)" \
        "$([[ $vtus -ge 2 ]]; echo $?)" "$(ls -la "$dir/fields" 2>&1)"
    f=$dir/fields.pvd
    if grep -q '<VTKFile' "$f" 2>/dev/null; then
        while read -r ref; do
            [[ -f $dir/$ref ]] || pvd_ok=1
        done < <(grep -o 'file="[^"]*"' "$f" | sed 's/^file="//; s/"$//')
        [[ $(grep -c 'file="' "$f") -eq $vtus ]] || pvd_ok=1
    else
        pvd_ok=1
    fi
    check "$desc: fields.pvd lists every fields/*.vtu and each file exists" "$pvd_ok" \
        "$(cat "$f" 2>&1)" "$(ls "$dir/fields" 2>&1)"
    local bad_vtu=0 v
    for v in "$dir"/fields/*.vtu; do
        grep -q '<VTKFile' "$v" 2>/dev/null && grep -q 'pressure_Pa' "$v" || bad_vtu=1
    done
    check "$desc: every .vtu is a VTK file with pressure_Pa" "$bad_vtu"

    local pngs bad_png=0 p
    pngs=$(find "$dir/images" -name '*.png' 2>/dev/null | wc -l)
    for p in "$dir"/images/*.png; do
        [[ $(head -c 8 "$p" 2>/dev/null | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] || bad_png=1
    done
    check "$desc: images/ holds PNG files (with the PNG signature)" \
        "$([[ $pngs -ge 1 && $bad_png -eq 0 ]]; echo $?)" "$(ls -la "$dir/images" 2>&1)"

    f=$dir/lines/diag.csv
    local lrows
    lrows=$(($(wc -l <"$f" 2>/dev/null || echo 1) - 1))
    check "$desc: lines/diag.csv has its header and 11 points per frame" \
        "$(head -n 1 "$f" 2>/dev/null | grep -q '^time_s,distance_m,x_m,y_m,pressure_Pa' &&
            [[ $lrows -gt 0 && $((lrows % 11)) -eq 0 && $((lrows / 11)) -eq $vtus ]]; echo $?)" \
        "rows: $lrows, frames: $vtus" "$(head -n 3 "$f" 2>&1)"
}

# ---------------------------------------------------------------------------------------------
# Version, help, argument errors.
ehm --version
check "--version prints 'ehmsph X.Y...' and exits 0" \
    "$([[ $RC -eq 0 && $OUT =~ ^ehmsph\ [0-9]+\.[0-9]+ ]]; echo $?)" "$(last)"
ehm --help
check "--help exits 0 and lists run, check and schema" \
    "$([[ $RC -eq 0 && $OUT == *run* && $OUT == *check* && $OUT == *schema* ]]; echo $?)" "$(last)"
ehm run --help
check "run --help exits 0 and lists --out, --set, --threads, --quiet" \
    "$([[ $RC -eq 0 && $OUT == *--out* && $OUT == *--set* && $OUT == *--threads* && $OUT == *--quiet* ]]; echo $?)" \
    "$(last)"
ehm
check "no subcommand exits 2" "$([[ $RC -eq 2 ]]; echo $?)" "$(last)"
ehm --no-such-option
check "an unknown option exits 2" "$([[ $RC -eq 2 ]]; echo $?)" "$(last)"
ehm frobnicate "$TINY"
check "an unknown subcommand exits 2" "$([[ $RC -eq 2 ]]; echo $?)" "$(last)"
ehm run
check "run without a FILE exits 2" "$([[ $RC -eq 2 ]]; echo $?)" "$(last)"
mkdir -p "$WORK/args" && cd "$WORK/args" || exit 1
ehm run "$TINY" --threads 0
check "run --threads 0 exits 2 and writes nothing" \
    "$([[ $RC -eq 2 ]] && is_empty_dir .; echo $?)" "$(last)"
ehm run "$WORK/no-such-file.toml"
check "run of a missing file exits 2 with 'error: FILE: cannot open the scenario file'" \
    "$([[ $RC -eq 2 && $ERR == "error: $WORK/no-such-file.toml: cannot open the scenario file" ]] && is_empty_dir .; echo $?)" \
    "$(last)"
cd "$WORK" || exit 1

ehm schema
# shellcheck disable=SC2016 # the backquotes are literal Markdown
check "schema exits 0 and documents every scenario key" \
    "$([[ $RC -eq 0 && $OUT == "# Scenario reference"* && $OUT == *'`domain.spacing`'* &&
        $OUT == *'`hydraulics.boundaries[].where.edge`'* && $OUT == *'`output.lines[].points`'* ]]; echo $?)" \
    "$(last)"
if [[ -f $SRC/docs/scenario.md ]]; then
    check "schema output is identical to docs/scenario.md" \
        "$(diff <(printf '%s\n' "$OUT") <(cat "$SRC/docs/scenario.md") >/dev/null; echo $?)" \
        "$(diff <(printf '%s\n' "$OUT") "$SRC/docs/scenario.md" 2>&1)"
fi

# Every example is a valid scenario (check builds its model, so geometry errors show too).
for example in "$SRC"/examples/*.toml; do
    ehm check "$example"
    check "examples/$(basename "$example") passes check" "$([[ $RC -eq 0 ]]; echo $?)" "$(last)"
done

# ---------------------------------------------------------------------------------------------
# check: validates and prints counts, writes nothing.
mkdir -p "$WORK/check" && cd "$WORK/check" || exit 1
ehm check "$TINY"
check "check of the tiny scenario exits 0" "$([[ $RC -eq 0 ]]; echo $?)" "$(last)"
check "check prints 'is valid', the particle count (100 owned) and the link count" \
    "$([[ $OUT == *"scenario 'tiny' (2D) is valid"* && $OUT =~ particles\ +100\ owned && $OUT =~ links\ +[1-9][0-9]*\  ]]; echo $?)" \
    "$(last)"
check "check prints the 'stable explicit dt'" \
    "$([[ $OUT =~ stable\ explicit\ dt\ +[0-9.e+-]+\ s ]]; echo $?)" "$(last)"
check "check writes no output folder" "$(is_empty_dir .; echo $?)" "$(ls -laR . 2>&1)"
# The paper's scheme beside a flaw has growing modes: check and run say so, the default does not.
ehm check "$SRC/examples/penetrating_flaw.toml" --set seepage.scheme=paper
check "check of a flawed sample with the paper scheme warns of its growing modes" \
    "$([[ $RC -eq 0 && $OUT == *'seepage.scheme = "paper" with flaws'* ]]; echo $?)" "$(last)"
ehm check "$SRC/examples/single_flaw.toml" --set seepage.scheme=paper
check "the same for a coupled sample" \
    "$([[ $RC -eq 0 && $OUT == *'seepage.scheme = "paper" with flaws'* ]]; echo $?)" "$(last)"
ehm check "$SRC/examples/penetrating_flaw.toml"
check "the default scheme gives no such warning" \
    "$([[ $RC -eq 0 && $OUT != *'two-pass operator'* ]]; echo $?)" "$(last)"
ehm check "$TINY" --set domain.spacing=0.5
check "check --set domain.spacing=0.5 gives 400 particles" \
    "$([[ $RC -eq 0 && $OUT =~ particles\ +400\ owned ]] && is_empty_dir .; echo $?)" "$(last)"
ehm check "$TINY" --ranks 4
check "check --ranks 4 prints the decomposition: 4 rows whose particles add up to 100" \
    "$([[ $RC -eq 0 && $OUT == *"decomposition      4 ranks"* ]] &&
        [[ $(printf '%s\n' "$OUT" | awk '$1 ~ /^[0-3]$/ && NF == 6 { n += $2; rows++ }
            END { print rows, n }') == "4 100" ]]; echo $?)" "$(last)"
ehm check "$TINY" --ranks 0
check "check --ranks 0 is refused (exit 2)" "$([[ $RC -eq 2 ]]; echo $?)" "$(last)"
cd "$WORK" || exit 1

# ---------------------------------------------------------------------------------------------
# run: the default output folder out/<name>, relative to the current folder.
mkdir -p "$WORK/run-default" && cd "$WORK/run-default" || exit 1
ehm run "$TINY"
check "run of the tiny scenario exits 0 and reports 100 particles, 5 steps" \
    "$([[ $RC -eq 0 && $OUT == "tiny: 100 particles, 5 steps"*"output in out/tiny" ]]; echo $?)" "$(last)"
check "run writes only out/<name> in the current folder" \
    "$([[ $(ls -A .) == out && $(ls -A out) == tiny ]]; echo $?)" "$(ls -laR . 2>&1 | head -n 20)"
check_output_folder "$WORK/run-default/out/tiny" "run (default folder)"
cd "$WORK" || exit 1

# run --out DIR (a nested path that does not exist yet).
mkdir -p "$WORK/run-out" && cd "$WORK/run-out" || exit 1
ehm run "$TINY" --out results/first
check "run --out results/first exits 0 and names that folder" \
    "$([[ $RC -eq 0 && $OUT == *"output in results/first" ]]; echo $?)" "$(last)"
check "run --out writes no out/ folder" "$([[ ! -e out && $(ls -A .) == results ]]; echo $?)" \
    "$(ls -la . 2>&1)"
check_output_folder "$WORK/run-out/results/first" "run --out"
cd "$WORK" || exit 1

# --quiet: nothing at all on stdout or stderr, not even the trimmed-box warning.
mkdir -p "$WORK/run-quiet" && cd "$WORK/run-quiet" || exit 1
ehm run "$WORK/trimmed.toml"
check "run of a trimmed box warns on stderr ('warning: domain.box is not a whole number')" \
    "$([[ $RC -eq 0 && $ERR == *"warning: domain.box is not a whole number of spacings"* ]]; echo $?)" "$(last)"
ehm run "$WORK/trimmed.toml" --quiet --out quiet
check "run --quiet exits 0 and prints nothing on stdout or stderr" \
    "$([[ $RC -eq 0 && -z $OUT && -z $ERR ]]; echo $?)" "$(last)"
check "run --quiet still writes summary.json" \
    "$(grep -Eq '"status": *"completed"' quiet/summary.json 2>/dev/null; echo $?)" "$(ls -la quiet 2>&1)"
cd "$WORK" || exit 1

# --threads 1
mkdir -p "$WORK/run-threads" && cd "$WORK/run-threads" || exit 1
ehm run "$TINY" --threads 1 --quiet --out t1
check "run --threads 1 exits 0 and summary.json records \"threads\": 1" \
    "$([[ $RC -eq 0 ]] && grep -Eq '"threads": *1,?$' t1/summary.json 2>/dev/null &&
        grep -Eq '"particles": *100,?$' t1/summary.json; echo $?)" "$(last)" "$(cat t1/summary.json 2>&1)"
cd "$WORK" || exit 1

# A run that cannot create its folder fails with exit code 1; an output path that is a file is
# bad input (exit 2).
mkdir -p "$WORK/run-fail" && cd "$WORK/run-fail" || exit 1
: >a-file
ehm run "$TINY" --quiet --out a-file/sub
check "run --out under an existing regular file exits 1 with 'error: run failed:'" \
    "$([[ $RC -eq 1 && $ERR == "error: run failed: "* ]]; echo $?)" "$(last)"
ehm run "$TINY" --quiet --out a-file
check "run --out onto an existing regular file exits 2 ('is not a folder')" \
    "$([[ $RC -eq 2 && $ERR == *"is not a folder"* ]]; echo $?)" "$(last)"
cd "$WORK" || exit 1

# ---------------------------------------------------------------------------------------------
# --set overrides.
mkdir -p "$WORK/set" && cd "$WORK/set" || exit 1
ehm run "$TINY" --quiet --out s1 --set domain.spacing=0.5 \
    --set "hydraulics.initial_pressure=2 MPa" --set "hydraulics.boundaries.0.pressure=3 MPa"
R=s1/scenario.resolved.toml
check "run with three --set overrides exits 0" "$([[ $RC -eq 0 ]]; echo $?)" "$(last)"
check "--set domain.spacing=0.5 (a number): spacing = 0.5 and 400 particles" \
    "$(grep -Eq '^spacing = 0\.5$' "$R" 2>/dev/null && grep -Eq '"particles": *400,?$' s1/summary.json; echo $?)" \
    "$(grep -E '^spacing' "$R" 2>&1)" "$(grep particles s1/summary.json 2>&1)"
check "--set hydraulics.initial_pressure=2 MPa (a unit string, no quotes) resolves to 2000000" \
    "$(grep -Eq '^initial_pressure = 2000000(\.0)?$' "$R" 2>/dev/null; echo $?)" \
    "$(grep -E 'initial_pressure' "$R" 2>&1)"
pressures=$(grep -E '^ *pressure = ' "$R" 2>/dev/null | sed 's/^ *pressure = //' | tr '\n' ' ')
check "--set hydraulics.boundaries.0.pressure=3 MPa changes the first boundary only" \
    "$([[ $pressures =~ ^3000000(\.0)?\ -1000000(\.0)?\ $ ]]; echo $?)" "pressures in order: $pressures"
check "scenario.resolved.toml with --set overrides is valid TOML for check" \
    "$(timeout 60 "$EHMSPH" check "$R" >/dev/null 2>&1; echo $?)" "$(cat "$R" 2>&1 | head -n 20)"

ehm run "$TINY" --set hydraulics.boundaries.5.pressure=1
check "--set past the end of a table array exits 2 with 'error: --set ...: index 5 is past the end'" \
    "$([[ $RC -eq 2 && $ERR == "error: --set hydraulics.boundaries.5.pressure=1: "*"past the end"* ]]; echo $?)" \
    "$(last)"
ehm run "$TINY" --set domain.spacingg=1
check "--set of an unknown key exits 2 with 'error: --set' and 'did you mean'" \
    "$([[ $RC -eq 2 && $ERR == "error: --set domain.spacingg=1: "*"did you mean 'spacing'"* ]]; echo $?)" "$(last)"
ehm run "$TINY" --set domain.spacing
check "--set without '=' exits 2 with 'error: --set'" \
    "$([[ $RC -eq 2 && $ERR == "error: --set domain.spacing: "* ]]; echo $?)" "$(last)"
ehm run "$TINY" --set "domain.spacing=8 MPa"
check "--set with a unit of the wrong dimension exits 2 with 'error: --set'" \
    "$([[ $RC -eq 2 && $ERR == "error: --set domain.spacing=8 MPa: "*"has dimension"* ]]; echo $?)" "$(last)"
ehm run "$TINY" --set domain.spacing=2 --set hydraulics.porosity=3
check "with two --set, the error names the one at fault" \
    "$([[ $RC -eq 2 && $ERR == "error: --set hydraulics.porosity=3: "*"must be in [0, 1]"* ]]; echo $?)" "$(last)"
# Errors found only when the model is built (after loading) must also name the --set.
ehm run "$TINY" --set seepage.dt=1e9
check "--set seepage.dt=1e9 (above the stable step) exits 2 with 'error: --set seepage.dt=1e9: '" \
    "$([[ $RC -eq 2 && $ERR == "error: --set seepage.dt=1e9: "*"above the stable step"* ]]; echo $?)" "$(last)"
ehm run "$TINY" --set 'hydraulics.boundaries.0={ where = { box = [[0.1, 0.1], [0.2, 0.2]] }, pressure = 1 }'
check "--set of a boundary whose box holds no particle exits 2 with 'error: --set'" \
    "$([[ $RC -eq 2 && $ERR == "error: --set hydraulics.boundaries.0="*"holds no particle"* ]]; echo $?)" "$(last)"
check "failed --set runs write nothing" \
    "$([[ $(ls -A .) == s1 ]]; echo $?)" "$(ls -la . 2>&1)"
cd "$WORK" || exit 1

# ---------------------------------------------------------------------------------------------
# The bad-input corpus.
BAD=$SRC/tests/cli/bad
shopt -s nullglob
corpus=("$BAD"/[0-9][0-9]-*.toml)
shopt -u nullglob
check "the bad-input corpus $BAD holds at least 20 scenarios" \
    "$([[ ${#corpus[@]} -ge 20 ]]; echo $?)" "found ${#corpus[@]}"

PLACE_RE='^error: .*:[0-9]+:[0-9]+: '
for file in "${corpus[@]}"; do
    base=$(basename "$file" .toml)
    line1="" line2=""
    { IFS= read -r line1; IFS= read -r line2; } <"$file"
    expect=${line1#"# expect: "}
    at=${line2#"# at: "}
    [[ $expect == "$line1" ]] && expect=""
    [[ $at == "$line2" ]] && at=none
    if [[ -z $expect ]]; then
        not_ok "bad/$base: first line is '# expect: <message>'" "$(head -n 2 "$file")"
        continue
    fi
    for cmd in run check; do
        dir=$WORK/bad/$cmd-$base
        mkdir -p "$dir" && cd "$dir" || exit 1
        ehm "$cmd" "$file"
        problems=()
        [[ $RC -eq 2 ]] || problems+=("exit code $RC, expected 2")
        first=${ERR%%$'\n'*}
        if [[ $at == none ]]; then
            [[ $first == "error: "* ]] || problems+=("stderr does not start with 'error: '")
        else
            [[ $first =~ $PLACE_RE ]] || problems+=("stderr does not match '$PLACE_RE'")
            [[ $first == "error: $file:$at:"* ]] || problems+=("the error is not at $file:$at")
        fi
        [[ $ERR == *"$expect"* ]] || problems+=("stderr lacks '$expect'")
        [[ -z $OUT ]] || problems+=("stdout is not empty")
        is_empty_dir . || problems+=("it wrote: $(ls -A . | tr '\n' ' ')")
        desc="bad/$base: $cmd exits 2 with '${expect}' at ${at}, writes nothing"
        if [[ ${#problems[@]} -eq 0 ]]; then
            ok "$desc"
        else
            not_ok "$desc" "$(printf '%s\n' "${problems[@]}")" "stderr: $ERR"
        fi
        cd "$WORK" || exit 1
    done
done

# ---------------------------------------------------------------------------------------------
# Runs that survive (docs/reliability.md): output folder safety, checkpoints and --resume,
# SIGINT/SIGTERM, SIGKILL mid-run, damaged checkpoints, the memory check, on the small fracture
# run of tests/data/small_crack.toml (2,000 steps, a few seconds, a checkpoint every 250 steps).
mkdir -p "$WORK/survive" && cd "$WORK/survive" || exit 1
cp "$SRC/tests/data/small_crack.toml" crack.toml
ehm run crack.toml --quiet --out full
check "a checkpointed fracture run exits 0 and keeps the newest 2 checkpoints" \
    "$([[ $RC -eq 0 && $(ls full/checkpoints | tr '\n' ' ') == "step_000000001750.ckpt step_000000002000.ckpt " ]]; echo $?)" \
    "$(last)" "$(ls full/checkpoints 2>&1)"
# same_run DIR: history, crack log and last frame equal the uninterrupted run's, byte for byte.
same_run() {
    cmp -s full/history.csv "$1/history.csv" && cmp -s full/cracks.csv "$1/cracks.csv" &&
        cmp -s full/fields/frame_002000.vtu "$1/fields/frame_002000.vtu"
}

# The same scenario again into its folder: allowed (the folder is cleared first).
cp full/history.csv first-history.csv
ehm run crack.toml --quiet --out full
check "a rerun of the same scenario into its folder exits 0 and gives the same history" \
    "$([[ $RC -eq 0 ]] && cmp -s full/history.csv first-history.csv; echo $?)" "$(last)"
# Another scenario into that folder: refused, naming the key, nothing changed.
before=$(ls -lR full | md5sum)
ehm run crack.toml --quiet --out full --set material.young_modulus=11e9
check "another scenario into an existing run folder exits 2 naming the differing key" \
    "$([[ $RC -eq 2 && $ERR == *"material.young_modulus"* && $ERR == *"--force"* ]]; echo $?)" \
    "$(last)"
check "... and leaves the folder as it was" "$([[ $(ls -lR full | md5sum) == "$before" ]]; echo $?)"
mkdir -p notarun && echo data >notarun/keep.txt
ehm run crack.toml --quiet --out notarun
check "a folder that is not a run is refused without --force (exit 2), its files kept" \
    "$([[ $RC -eq 2 && -f notarun/keep.txt ]]; echo $?)" "$(last)"
ehm run crack.toml --quiet --out notarun --force --set time.steps=10
check "--force writes the run into it and removes nothing but run files" \
    "$([[ $RC -eq 0 && -f notarun/keep.txt && -f notarun/summary.json ]]; echo $?)" "$(last)"

# wait_for_checkpoint DIR: until the run in DIR has written its first checkpoint.
wait_for_checkpoint() {
    local _
    for _ in $(seq 1 600); do
        [[ -n $(ls "$1/checkpoints" 2>/dev/null) ]] && return 0
        sleep 0.05
    done
    return 1
}

# SIGKILL in the middle of the run, then --resume: the same files as the uninterrupted run.
"$EHMSPH" run crack.toml --quiet --out killed >/dev/null 2>&1 &
pid=$!
wait_for_checkpoint killed
sleep 0.3
kill -9 "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
killed_rc=$?
killed_at=$(ls killed/checkpoints 2>/dev/null | tail -n 1)
ehm run crack.toml --quiet --resume killed
check "SIGKILL mid-run (newest $killed_at, exit $killed_rc), then --resume: same history, crack log, fields" \
    "$([[ $killed_rc -eq 137 && $RC -eq 0 ]] && same_run killed; echo $?)" "$(last)"
check "... and the history has every step once" \
    "$([[ $(cut -d, -f1 killed/history.csv | tail -n +2 | sort -n | uniq | wc -l) -eq 2001 && $(wc -l <killed/history.csv) -eq 2002 ]]; echo $?)"

# SIGINT and SIGTERM: a checkpoint, an "interrupted" summary, exit 130 / 143, then --resume.
for sig in INT TERM; do
    "$EHMSPH" run crack.toml --quiet --out "sig$sig" >/dev/null 2>"$CAP/sigerr" &
    pid=$!
    wait_for_checkpoint "sig$sig"
    t0=$SECONDS
    kill -"$sig" "$pid"
    wait "$pid"
    rc=$?
    expected=$([[ $sig == INT ]] && echo 130 || echo 143)
    check "SIG$sig: exit $expected within 5 s with an 'interrupted' summary and a checkpoint" \
        "$([[ $rc -eq $expected && $((SECONDS - t0)) -le 5 ]] && grep -q '"status": "interrupted"' "sig$sig/summary.json"; echo $?)" \
        "exit $rc" "$(cat "$CAP/sigerr")"
    if [[ $sig == INT ]]; then
        ehm run crack.toml --quiet --out "sig$sig"
        check "a fresh run over the interrupted one is refused (exit 2, suggests --resume)" \
            "$([[ $RC -eq 2 && $ERR == *"--resume"* && -d sigINT/checkpoints ]]; echo $?)" "$(last)"
    fi
    ehm run crack.toml --quiet --resume "sig$sig"
    check "... --resume completes it to the same files" \
        "$([[ $RC -eq 0 ]] && same_run "sig$sig" && grep -q '"status": "completed"' "sig$sig/summary.json"; echo $?)" \
        "$(last)"
done

# --resume refuses another scenario, naming what differs; only [time] may change.
ehm run crack.toml --quiet --resume full --set material.cohesion=20e6
check "--resume with another scenario exits 2 naming the key" \
    "$([[ $RC -eq 2 && $ERR == *"material.cohesion"* ]]; echo $?)" "$(last)"
ehm run crack.toml --quiet --resume nowhere
check "--resume of a folder without checkpoints exits 2" "$([[ $RC -eq 2 ]]; echo $?)" "$(last)"
# A damaged newest checkpoint is skipped with a warning; the older one is used.
cp -r full damaged
printf 'garbage' | dd of=damaged/checkpoints/step_000000002000.ckpt bs=1 seek=100 conv=notrunc 2>/dev/null
ehm run crack.toml --resume damaged
check "--resume skips a damaged checkpoint (warning) and continues from the one before" \
    "$([[ $RC -eq 0 && $ERR == *"checksum"* && $ERR == *"resuming at step 1750"* ]] && same_run damaged; echo $?)" \
    "$(last)"

# Run-time guard: a runaway (a particle faster than the P-wave) stops the run with exit 1,
# naming the step, the particle and the quantity, with the frame and a checkpoint of that state
# for diagnosis.
ehm run crack.toml --quiet --out runaway --set 'loading.initial_velocity=["1e6 m/s", "0 m/s"]' \
    --set time.steps=200 --set output.every=100
failed_ck=$(ls runaway/checkpoints 2>/dev/null | grep '^failed_step_' | head -n 1)
check "a runaway run exits 1 naming step, particle and quantity, with a frame and a checkpoint" \
    "$([[ $RC -eq 1 && $ERR == *"diverged at step "* && $ERR == *"particle "* && $ERR == *"exceeds the P-wave speed"* && -n $failed_ck ]] && [[ -f runaway/fields/frame_$(printf %06d $((10#${failed_ck:12:12}))).vtu ]]; echo $?)" \
    "$(last)" "$(ls -R runaway 2>&1 | head -20)"

# A scenario that needs more memory than the machine has is refused before allocation.
ehm run crack.toml --quiet --out huge --set domain.spacing=1e-7
check "a scenario beyond the available memory exits 2 naming domain.spacing, writes nothing" \
    "$([[ $RC -eq 2 && $ERR == *"domain.spacing"* && $ERR == *"GiB"* && ! -e huge ]]; echo $?)" \
    "$(last)"
cd "$WORK" || exit 1

# ---------------------------------------------------------------------------------------------
echo "# $((SECONDS - START_SECONDS)) s"
echo "$passed passed, $failed failed"
[[ $failed -eq 0 ]]
