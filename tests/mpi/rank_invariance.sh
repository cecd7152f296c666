#!/usr/bin/env bash
# Distributed runs give the files of one rank (docs/developer.md, "Distributed runs"). CTest
# runs it as
#     bash tests/mpi/rank_invariance.sh <path-to-ehmsph> <path-to-mpiexec> <project-source-dir>
# with ranks oversubscribed, one thread each. Checks, for the explicit seepage cases
# tests/mpi/explicit_seepage.toml (2D) and explicit_seepage_3d.toml with both schemes, the
# dry fracture cases tests/mpi/dry_fracture.toml (2D) and dry_fracture_3d.toml, and the
# coupled case tests/mpi/coupled_fracture.toml (explicit seepage, flaw water, to failure):
#   - np = 2, 3, 4 (3D fracture: 2, 3; the coupled case's variants with the flaw water as a
#     traction and with the Biot source: 2 each; with the stress-dependent permeability of
#     Eqs 20-22: 2 and 3) write byte-identical history.csv,
#     cracks.csv, lines and probes to the plain one-rank run's, frames that are .pvtu of np
#     non-empty pieces holding the one-rank frames' arrays bit for bit (frames_match.py), and
#     summary.json equal but for timings and the rank count; so do 2 ranks of 2 threads each;
#   - a 2-rank run killed with SIGKILL after its first checkpoint, resumed on 1, 2 and 3
#     ranks, ends with the same files as the uninterrupted run (seepage, fracture, coupled),
#     and its checkpoints are a manifest with a piece per rank (io/checkpoint_pieces.hpp),
#     at most the newest two kept, no piece folder without its manifest; a damaged piece of the
#     newest checkpoint is skipped with a warning, and a piece one rank cannot write stops
#     every rank (fracture, the full scope only);
#   - the fracture and coupled cases on 2 ranks x 2 threads, and the fracture case stopped
#     by SIGINT to mpiexec and resumed (the full scope only);
#   - in a build with PETSc, implicit seepage (np 2, 3; growing steps; both schemes in the
#     full scope), a steady solve (np 3)
#     and an implicit coupled run without breaks but with Eqs 20-22 (np 2), at a linear
#     tolerance of 1e-12, within 1e-9 of the one-rank run of the built-in solvers
#     (close_files), and so an implicit run killed on 2 ranks and resumed on 1, 2 and 3; the
#     built-in solvers under mpirun are refused;
#   - what does not run distributed (implicit seepage without PETSc) exits 2 naming the
#     key, and writes nothing; a failure on rank 0 alone ends every rank with exit 1.
# With a fourth argument "quick" (the sanitized build: every run is about 13 times slower)
# a subset: 2D seepage (Brookshaw, np 3) and 3D (paper, np 2), 2D fracture (np 3), the
# coupled case (np 2), ranks x threads for the seepage, the fracture case killed on 2 ranks
# and resumed on 3, implicit seepage (np 3) and coupled (np 2) where PETSc is built, and the
# refusals.
# Every check prints "ok - ..." or "not ok - ..."; the exit status is non-zero when one failed.
set -u
if [[ $# -lt 3 || $# -gt 4 ]]; then
    echo "usage: bash $0 <path-to-ehmsph> <path-to-mpiexec> <project-source-dir> [quick]" >&2
    exit 2
fi
EHMSPH=$(realpath "$1")
MPIEXEC=$2
SRC=$(realpath "$3")
SCOPE=${4:-full}
quick() { [[ $SCOPE == quick ]]; }
# The frames' check needs numpy: the interpreter CTest passes, else Debian's.
PYTHON=${EHMSPH_PYTHON:-/usr/bin/python3}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/ehmsph-mpi.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
cd "$WORK" || exit 1
# Open MPI refuses root without these; more ranks than cores need oversubscription. Its
# allocations outlive MPI_Finalize, which the leak checker would report.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1 OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive
export ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0

passed=0
failed=0
# Each check's line ends with the seconds since the previous one (for the scope's cost).
last=$SECONDS
ok() {
    echo "ok - $1 ($((SECONDS - last)) s)"
    last=$SECONDS
    passed=$((passed + 1))
}
not_ok() {
    echo "not ok - $1 ($((SECONDS - last)) s)"
    last=$SECONDS
    shift
    [[ $# -gt 0 ]] && printf '%s\n' "$@" | head -n 30 | sed 's/^/    # /'
    failed=$((failed + 1))
}

# run NP OUT ARGS...: $CASE on NP ranks (1: without mpiexec) into OUT; its output in OUT.log.
run() {
    local np=$1 out=$2
    shift 2
    if [[ $np -eq 1 ]]; then
        "$EHMSPH" run "$CASE" --out "$out" --threads 1 --quiet "$@" >"$out.log" 2>&1
    else
        "$MPIEXEC" -n "$np" "$EHMSPH" run "$CASE" --out "$out" --threads 1 --quiet "$@" \
            >"$out.log" 2>&1
    fi
}

# newest_pieces OUT: the pieces of the newest checkpoint in OUT (0: one file, a one-rank run's).
newest_pieces() {
    local manifest
    manifest=$(compgen -G "$1/checkpoints/step_*.ckpt" | sort | tail -n 1)
    [[ -n $manifest ]] || { echo none; return; }
    compgen -G "${manifest%.ckpt}.pieces/rank_*.ckpt" | wc -l
}

# same_files A B PIECES: the files a run writes that must not depend on the rank count, B a
# distributed run whose frames have PIECES pieces ("2,3": 2 or 3, a run resumed on 3).
same_files() {
    local a=$1 b=$2 pieces=$3 f diff="" frames
    for f in history.csv $(cd "$a" && ls lines/*.csv probes/*.csv cracks.csv 2>/dev/null); do
        cmp -s "$a/$f" "$b/$f" || diff+="$f differs; "
    done
    # The frames: B's .pvtu pieces joined hold A's .vtu arrays bit for bit.
    frames=$("$PYTHON" "$SRC/tests/mpi/frames_match.py" "$SRC" "$a" "$b" "$pieces" 2>&1) ||
        diff+="frames differ: $frames; "
    # summary.json: equal but for the timings, the throughput and the rank and thread counts.
    python3 - "$a/summary.json" "$b/summary.json" <<'PY' || diff+="summary.json differs; "
import json, sys
skip = {"wall_seconds", "setup_seconds", "time_loop_seconds", "particle_steps_per_second",
        "ranks", "threads", "resumed_from_step"}
a, b = (json.load(open(p)) for p in sys.argv[1:])
for j in (a, b):  # timings of their own
    j.get("fracture", {}).pop("bookkeeping_seconds", None)
    j.get("coupling", {}).pop("seconds", None)
bad = [k for k in set(a) | set(b) if k not in skip and a.get(k) != b.get(k)]
if bad:
    print("summary.json keys differ:", ", ".join(sorted(bad)))
    sys.exit(1)
PY
    echo "$diff"
}

# close_files A B PIECES RTOL: as same_files for runs whose linear solves differ (implicit
# seepage through PETSc): frames, history.csv, lines and probes within RTOL of each array's or
# column's largest magnitude (the CSV files also within their last printed digit), summary.json so too but for the solver's own entries and the
# places of maxima (*_at_m: a symmetric sample's maximum is a tie that round-off breaks; the
# maxima themselves are compared).
close_files() {
    local a=$1 b=$2 pieces=$3 rtol=$4 diff="" frames
    frames=$("$PYTHON" "$SRC/tests/mpi/frames_match.py" "$SRC" "$a" "$b" "$pieces" "$rtol" 2>&1) ||
        diff+="frames differ: $frames; "
    "$PYTHON" - "$a" "$b" "$rtol" <<'PY' || diff+="files differ; "
import csv, json, sys
from pathlib import Path
import numpy as np
a, b, rtol = Path(sys.argv[1]), Path(sys.argv[2]), float(sys.argv[3])
bad = []
tables = ["history.csv"] + sorted(str(p.relative_to(a)) for p in
                                  [*a.glob("lines/*.csv"), *a.glob("probes/*.csv")])
for name in tables:
    x, y = (list(csv.reader(open(d / name))) for d in (a, b))
    if x[0] != y[0] or len(x) != len(y):
        bad.append(f"{name}: header or rows")
        continue
    X, Y = (np.array(t[1:], dtype=float) for t in (x, y))
    scale = np.abs(X).max(axis=0) if len(X) else 0.0
    # The CSV files print 9 significant digits: they agree no closer than their last digit
    # (the frames, full doubles, are held to RTOL alone). A NaN on either side is far.
    digit = 1e-8 * np.maximum(np.abs(X), np.abs(Y))
    far = ~(np.abs(X - Y) <= rtol * scale + digit)
    if far.any():
        r, c = np.argwhere(far)[0]
        bad.append(f"{name}: {x[0][c]} row {r + 1}: {X[r, c]!r} against {Y[r, c]!r}")
skip = {"wall_seconds", "setup_seconds", "time_loop_seconds", "particle_steps_per_second",
        "ranks", "threads", "resumed_from_step", "linear_iterations", "linear_solver",
        "seconds", "bookkeeping_seconds"}
def close(p, q, where):
    if isinstance(p, dict) and isinstance(q, dict):
        for k in set(p) | set(q):
            if k not in skip and not k.endswith("_at_m"):
                close(p.get(k), q.get(k), f"{where}.{k}")
    elif isinstance(p, list) and isinstance(q, list) and len(p) == len(q):
        for k, (u, v) in enumerate(zip(p, q)):
            close(u, v, f"{where}[{k}]")
    elif isinstance(p, float) and isinstance(q, (int, float)):
        if not abs(p - q) <= rtol * max(abs(p), abs(q)):
            bad.append(f"summary{where}: {p!r} against {q!r}")
    elif p != q:
        bad.append(f"summary{where}: {p!r} against {q!r}")
close(*(json.load(open(d / "summary.json")) for d in (a, b)), "")
if bad:
    print("; ".join(bad[:5]))
    sys.exit(1)
PY
    echo "$diff"
}

# refused WHAT KEY FILE ARGS...: FILE on 2 ranks exits 2 with one error naming KEY and
# writes nothing.
refused() {
    local what=$1 key=$2 file=$3 rc
    shift 3
    rm -rf refused
    "$MPIEXEC" -n 2 "$EHMSPH" run "$file" --out refused "$@" >refused.log 2>&1
    rc=$?
    [[ $rc -eq 2 && ! -e refused ]] && grep -q "$key" refused.log &&
        [[ $(grep -c '^error:' refused.log) -eq 1 ]] &&
        ok "$what: exit 2, one error naming $key, nothing written" ||
        not_ok "$what is refused" "exit $rc" "$(cat refused.log)"
}

# against TAG NP ARGS...: $CASE on NP ranks, compared with the one-rank run one-TAG.
against() {
    local tag=$1 np=$2 d
    shift 2
    if ! run "$np" "np$np-$tag" "$@"; then
        not_ok "$tag: np = $np runs" "$(cat "np$np-$tag.log")"
        return
    fi
    d=$(same_files "one-$tag" "np$np-$tag" "$np")
    [[ -z $d ]] && ok "$tag: np = $np writes the one-rank run's files" ||
        not_ok "$tag: np = $np writes the one-rank run's files" "$d"
}

for dim in 2d 3d; do
    CASE=$SRC/tests/mpi/explicit_seepage.toml
    [[ $dim == 3d ]] && CASE=$SRC/tests/mpi/explicit_seepage_3d.toml
    for scheme in brookshaw paper; do
        quick && [[ $dim-$scheme != 2d-brookshaw && $dim-$scheme != 3d-paper ]] && continue
        tag=$dim-$scheme
        if ! run 1 "one-$tag" --set seepage.scheme="$scheme"; then
            not_ok "$tag: the one-rank run" "$(cat "one-$tag.log")"
            continue
        fi
        nps=(2 3 4)
        quick && nps=(3)
        [[ $SCOPE-$dim == quick-3d ]] && nps=(2)
        for np in "${nps[@]}"; do
            against "$tag" "$np" --set seepage.scheme="$scheme"
        done
    done
done

for dim in 2d 3d; do
    CASE=$SRC/tests/mpi/dry_fracture.toml
    nps=(2 3 4)
    quick && nps=(3)
    [[ $SCOPE-$dim == quick-3d ]] && continue
    if [[ $dim == 3d ]]; then
        CASE=$SRC/tests/mpi/dry_fracture_3d.toml
        nps=(2 3)
    fi
    tag=$dim-fracture
    # quick: the options of the kill-and-resume check below, whose reference this run is then
    fargs=()
    quick && fargs=(--set output.checkpoint.every=100 --set output.images=false)
    if ! run 1 "one-$tag" "${fargs[@]}"; then
        not_ok "$tag: the one-rank run" "$(cat "one-$tag.log")"
        continue
    fi
    grep -q '"tension_breaks": [1-9]' "one-$tag/summary.json" ||
        not_ok "$tag: the case breaks links" "$(cat "one-$tag/summary.json")"
    for np in "${nps[@]}"; do
        against "$tag" "$np" "${fargs[@]}"
    done
done

CASE=$SRC/tests/mpi/coupled_fracture.toml
for variant in paper traction biot eq20; do
    quick && [[ $variant != paper ]] && continue
    tag=coupled-$variant
    args=() nps=(2 3 4)
    quick && nps=(2)
    [[ $variant == traction ]] && args=(--set coupling.flaw_water=traction) nps=(2)
    [[ $variant == biot ]] && args=(--set coupling.biot_source=true) nps=(2)
    # Eqs 20-22: the permeability follows the skeleton's mean effective stress.
    [[ $variant == eq20 ]] && nps=(2 3) &&
        args=(--set 'hydraulics.stress_permeability={ a = 0.1, biot_modulus = "10 GPa" }')
    if ! run 1 "one-$tag" "${args[@]}"; then
        not_ok "$tag: the one-rank run" "$(cat "one-$tag.log")"
        continue
    fi
    python3 -c "import json,sys; j=json.load(open(sys.argv[1])); sys.exit(not (j['coupling']['seepage_steps'] > 100 and j['pore_pressure_peak_Pa'] > 1e6 and j['fracture']['tension_breaks'] > 0))" \
        "one-$tag/summary.json" || not_ok "$tag: the case steps the seepage, holds water and breaks links"
    [[ $variant == eq20 ]] && { [[ ! -f one-coupled-paper/history.csv ]] ||
        cmp -s one-coupled-paper/history.csv "one-$tag/history.csv"; } &&
        not_ok "$tag: the stress-dependent permeability changes the run"
    for np in "${nps[@]}"; do
        against "$tag" "$np" "${args[@]}"
    done
done
CASE=$SRC/tests/mpi/explicit_seepage.toml

# Ranks and threads together: 2 ranks of 2 threads each.
"$MPIEXEC" -n 2 "$EHMSPH" run "$CASE" --out np2x2 --threads 2 --quiet >np2x2.log 2>&1 &&
    d=$(same_files one-2d-brookshaw np2x2 2) && [[ -z $d ]] &&
    ok "2d-brookshaw: 2 ranks x 2 threads write the one-rank run's files" ||
    not_ok "2d-brookshaw: 2 ranks x 2 threads write the one-rank run's files" "$d" "$(cat np2x2.log)"

# Ranks and threads together for the fracture and coupled cases (the full scope only).
if ! quick; then
    for kind in fracture coupled; do
        CASE=$SRC/tests/mpi/dry_fracture.toml one=one-2d-fracture
        [[ $kind == coupled ]] && CASE=$SRC/tests/mpi/coupled_fracture.toml one=one-coupled-paper
        "$MPIEXEC" -n 2 "$EHMSPH" run "$CASE" --out "np2x2-$kind" --threads 2 --quiet \
            >"np2x2-$kind.log" 2>&1 &&
            d=$(same_files "$one" "np2x2-$kind" 2) && [[ -z $d ]] &&
            ok "$kind: 2 ranks x 2 threads write the one-rank run's files" ||
            not_ok "$kind: 2 ranks x 2 threads write the one-rank run's files" "$d" \
                "$(cat "np2x2-$kind.log")"
    done
    CASE=$SRC/tests/mpi/explicit_seepage.toml
fi

# SIGINT to mpiexec, as a user's Ctrl-C: mpiexec waits odls_base_sigkill_timeout (1 s by
# default), sends the ranks SIGTERM, and after as long again SIGKILL; the ranks agree on the
# signal at the end of a step, checkpoint, write an "interrupted" summary and exit before
# that. --resume on 2 ranks then gives the uninterrupted run's files (the full scope only).
# The run is made long enough (6000 steps) to be still running when SIGTERM arrives.
if ! quick; then
    CASE=$SRC/tests/mpi/dry_fracture.toml
    long=(--set output.checkpoint.every=100 --set output.images=false --set time.steps=6000)
    run 1 long-one-interrupt "${long[@]}" || not_ok "the long one-rank run" "$(cat long-one-interrupt.log)"
    # A script's background job ignores SIGINT; env gives mpiexec the default action back.
    env --default-signal=INT "$MPIEXEC" -n 2 "$EHMSPH" run "$CASE" --out interrupted \
        --threads 1 --quiet "${long[@]}" >interrupted.log 2>&1 &
    pid=$!
    for _ in $(seq 1 600); do
        compgen -G "interrupted/checkpoints/step_*.ckpt" >/dev/null && break
        sleep 0.05
    done
    kill -INT "$pid"
    wait "$pid"
    rc=$?
    status=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['status'])" \
        interrupted/summary.json 2>/dev/null)
    "$MPIEXEC" -n 2 "$EHMSPH" run "$CASE" --resume interrupted --threads 1 --quiet "${long[@]}" \
        >interrupted.resume.log 2>&1
    rc2=$?
    d=$(same_files long-one-interrupt interrupted 2)
    [[ $status == interrupted && $rc2 -eq 0 && -z $d ]] &&
        ok "fracture: SIGINT to mpiexec stops both ranks with a checkpoint (status $status, exit $rc); --resume gives the uninterrupted run's files" ||
        not_ok "fracture: SIGINT to mpiexec, then --resume" "status '$status', exit $rc, resume exit $rc2" \
            "$d" "$(cat interrupted.log interrupted.resume.log)"
    CASE=$SRC/tests/mpi/explicit_seepage.toml
fi

# SIGKILL of a 2-rank run after its first checkpoint; --resume on 2 and on 3 ranks. The
# seepage case runs longer than its own (0.1 s of simulated time), so that the kill lands
# inside the run; the fracture and coupled cases checkpoint every 100 of their 1600 steps.
# Implicit seepage through PETSc (a build with it) resumes too, within its tolerance of the
# one-rank built-in solve (close_files below).
kinds=(seepage fracture coupled)
"$EHMSPH" --version | grep -q PETSc && kinds+=(implicit)
for kind in "${kinds[@]}"; do
    quick && [[ $kind != fracture ]] && continue
    long=(--set output.checkpoint.every=100 --set output.images=false)
    case $kind in
    seepage)
        CASE=$SRC/tests/mpi/explicit_seepage.toml
        long=(--set time.end_time="0.1 s" --set output.images=false)
        ;;
    implicit)
        CASE=$SRC/tests/mpi/explicit_seepage.toml
        long=(--set time.end_time="0.1 s" --set output.images=false
            --set seepage.integration=implicit --set seepage.dt="1e-4 s"
            --set seepage.tolerance=1e-12)
        ;;
    fracture) CASE=$SRC/tests/mpi/dry_fracture.toml ;;
    coupled) CASE=$SRC/tests/mpi/coupled_fracture.toml ;;
    esac
    reference=long-one-$kind
    if quick && [[ $kind == fracture ]]; then
        reference=one-2d-fracture # the same options
    else
        run 1 "$reference" "${long[@]}" || not_ok "the long one-rank run" "$(cat "$reference.log")"
    fi
    resume_nps=(1 2 3)
    quick && resume_nps=(3)
    for resume_np in "${resume_nps[@]}"; do
        out=killed-$kind-$resume_np
        "$MPIEXEC" -n 2 "$EHMSPH" run "$CASE" --out "$out" --threads 1 --quiet "${long[@]}" \
            >"$out.log" 2>&1 &
        pid=$!
        for _ in $(seq 1 600); do
            compgen -G "$out/checkpoints/step_*.ckpt" >/dev/null && break
            sleep 0.05
        done
        # The ranks first (mpiexec does not take them down with it), as a crash would.
        pkill -KILL -P "$pid" 2>/dev/null
        kill -KILL "$pid" 2>/dev/null
        wait "$pid" 2>/dev/null
        finished_before_kill=$(grep -c '"completed"' "$out/summary.json" 2>/dev/null)
        killed_pieces=$(newest_pieces "$out")
        if [[ $resume_np -eq 1 ]]; then
            "$EHMSPH" run "$CASE" --resume "$out" --threads 1 --quiet "${long[@]}" \
                >"$out.resume.log" 2>&1
        else
            "$MPIEXEC" -n "$resume_np" "$EHMSPH" run "$CASE" --resume "$out" --threads 1 --quiet \
                "${long[@]}" >"$out.resume.log" 2>&1
        fi
        rc=$?
        if [[ $kind == implicit ]]; then
            d=$(close_files "$reference" "$out" "2,$resume_np" 1e-9)
        else
            d=$(same_files "$reference" "$out" "2,$resume_np")
        fi
        # The checkpoints: a manifest with one piece per rank (one file on one rank).
        resumed_pieces=$(newest_pieces "$out")
        [[ $killed_pieces == 2 ]] || d+="the killed run's newest checkpoint has $killed_pieces pieces; "
        want=$resume_np
        [[ $resume_np -eq 1 ]] && want=0
        [[ $resumed_pieces == "$want" ]] ||
            d+="the resumed run's newest checkpoint has $resumed_pieces pieces, not $want; "
        manifests=$(compgen -G "$out/checkpoints/step_*.ckpt" | wc -l)
        [[ $manifests -ge 1 && $manifests -le 2 ]] || d+="$manifests checkpoints kept (keep = 2); "
        for folder in $(compgen -G "$out/checkpoints/step_*.pieces"); do
            [[ -f ${folder%.pieces}.ckpt ]] || d+="$folder has no manifest; "
        done
        what="$kind killed on 2 ranks (completed before the kill: ${finished_before_kill:-0}), resumed on $resume_np"
        [[ $rc -eq 0 && -z $d ]] && ok "$what: the uninterrupted run's files" ||
            not_ok "$what: the uninterrupted run's files" "exit $rc" "$d" "$(cat "$out.resume.log")"
    done
    # A damaged piece of the newest checkpoint (the finished run's last step, on 2 ranks):
    # --resume warns, resumes from the checkpoint before it and ends with the same files.
    if [[ $kind == fracture ]] && ! quick; then
        out=killed-$kind-2
        manifest=$(compgen -G "$out/checkpoints/step_*.ckpt" | sort | tail -n 1)
        piece=${manifest%.ckpt}.pieces/rank_0001.ckpt
        printf '\xff' | dd of="$piece" bs=1 seek=100 conv=notrunc status=none
        "$MPIEXEC" -n 2 "$EHMSPH" run "$CASE" --resume "$out" --threads 1 "${long[@]}" \
            >"$out.damaged.log" 2>&1
        rc=$?
        d=$(same_files "$reference" "$out" "2")
        grep -q "warning: skipped .*rank_0001.ckpt" "$out.damaged.log" || d+="no warning naming the piece; "
        grep -q "resuming at step 1500" "$out.damaged.log" || d+="not resumed from step 1500; "
        [[ $rc -eq 0 && -z $d ]] &&
            ok "fracture: a damaged piece of the newest checkpoint is skipped with a warning; --resume from the one before gives the same files" ||
            not_ok "fracture: a damaged piece, then --resume" "exit $rc" "$d" "$(cat "$out.damaged.log")"
        # A piece that one rank cannot write (a folder where its file goes): every rank
        # stops with exit 1, the error names that rank, and no manifest names the piece.
        out=killed-$kind-1 # finished on one rank: its last checkpoint removed, resumed on 2
        rm -f "$out/checkpoints/step_000000001600.ckpt"
        mkdir -p "$out/checkpoints/step_000000001600.pieces/rank_0001.ckpt"
        "$MPIEXEC" -n 2 "$EHMSPH" run "$CASE" --resume "$out" --threads 1 --quiet "${long[@]}" \
            >"$out.unwritable.log" 2>&1
        rc=$?
        d=""
        grep -q "error: rank 1: " "$out.unwritable.log" || d+="no error from rank 1; "
        grep -q "rank 1 could not write its checkpoint piece" "$out.unwritable.log" ||
            d+="rank 0 does not name rank 1; "
        [[ -e $out/checkpoints/step_000000001600.ckpt ]] && d+="a manifest was written; "
        [[ $rc -eq 1 && -z $d ]] &&
            ok "fracture: a checkpoint piece that rank 1 cannot write stops both ranks (exit 1), named, with no manifest" ||
            not_ok "fracture: an unwritable piece" "exit $rc" "$d" "$(cat "$out.unwritable.log")"
    fi
done
CASE=$SRC/tests/mpi/explicit_seepage.toml

# Implicit seepage, alone and coupled, through PETSc (a build with PETSc: ehmsph --version).
# Parallel multigrid is not invariant to the rank count: the runs agree with the one-rank run
# of the built-in solvers (an independent solver) within 1e-9 of each array's or column's
# largest magnitude, at a linear tolerance of 1e-12. Without PETSc they are refused.
if "$EHMSPH" --version | grep -q PETSc; then
    for kind in implicit implicit-paper steady coupled; do
        quick && [[ $kind == steady || $kind == implicit-paper ]] && continue
        case $kind in
        implicit | implicit-paper)
            CASE=$SRC/tests/mpi/explicit_seepage.toml
            # Steps growing through six powers of two: the multigrid is set up six times.
            # The paper's scheme: BiCGSTAB with each rank's ILU(0) against the built-in
            # BiCGSTAB with Jacobi.
            args=(--set seepage.integration=implicit --set seepage.dt="1e-5 s"
                --set seepage.dt_growth=1.25 --set seepage.dt_max="5e-4 s"
                --set seepage.tolerance=1e-12)
            [[ $kind == implicit-paper ]] && args+=(--set seepage.scheme=paper)
            nps=(2 3)
            ;;
        steady)
            CASE=$SRC/tests/mpi/explicit_seepage.toml
            args=(--set seepage.integration=steady --set flaws.0.water_pressure="0.5 MPa"
                --set seepage.tolerance=1e-12)
            nps=(3)
            ;;
        coupled)
            # No breaks (strengths far above the load): the comparison is of the coupling.
            # With Eqs 20-22 the operator changes at every seepage step, and so the multigrid.
            CASE=$SRC/tests/mpi/coupled_fracture.toml
            args=(--set seepage.integration=implicit --set coupling.seepage_dt="1e-6 s"
                --set seepage.tolerance=1e-12 --set material.tensile_strength="4 GPa"
                --set material.cohesion="20 GPa"
                --set 'hydraulics.stress_permeability={ a = 0.1, biot_modulus = "10 GPa" }')
            nps=(2)
            ;;
        esac
        quick && nps=(3)
        [[ $SCOPE-$kind == quick-coupled ]] && nps=(2)
        if ! run 1 "one-$kind" "${args[@]}"; then
            not_ok "$kind (PETSc): the one-rank run" "$(cat "one-$kind.log")"
            continue
        fi
        for np in "${nps[@]}"; do
            if ! run "$np" "np$np-$kind" "${args[@]}"; then
                not_ok "$kind (PETSc): np = $np runs" "$(cat "np$np-$kind.log")"
                continue
            fi
            d=$(close_files "one-$kind" "np$np-$kind" "$np" 1e-9)
            solver=$(python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print((j.get('seepage') or j['coupling'])['linear_solver'])" "np$np-$kind/summary.json" 2>/dev/null)
            [[ -z $d && $solver == petsc* ]] &&
                ok "$kind: np = $np ($solver) within 1e-9 of the one-rank built-in solve" ||
                not_ok "$kind: np = $np within 1e-9 of the one-rank built-in solve" \
                    "solver '$solver'" "$d"
        done
    done
    refused "the built-in linear solver on 2 ranks" seepage.linear_solver \
        "$SRC/tests/mpi/explicit_seepage.toml" --set seepage.integration=implicit \
        --set seepage.dt=1e-4 --set seepage.linear_solver=builtin
    refused "a coupled run with the built-in linear solver on 2 ranks" seepage.linear_solver \
        "$SRC/tests/mpi/coupled_fracture.toml" --set seepage.integration=implicit \
        --set coupling.seepage_dt="1e-6 s" --set seepage.linear_solver=builtin
else
    refused "implicit seepage on 2 ranks without PETSc" seepage.integration \
        "$SRC/tests/mpi/explicit_seepage.toml" --set seepage.integration=implicit \
        --set seepage.dt=1e-4
fi
CASE=$SRC/tests/mpi/explicit_seepage.toml

# A failure on rank 0 alone (its folder cannot be made) ends every rank: exit 1, no hang.
timeout 120 "$MPIEXEC" -n 2 "$EHMSPH" run "$CASE" --out /proc/ehmsph-cannot-write --quiet \
    >unwritable.log 2>&1
rc=$?
[[ $rc -eq 1 ]] && grep -q "^error: run failed: cannot create" unwritable.log &&
    ok "a write failing on rank 0 alone: every rank ends, exit 1" ||
    not_ok "a write failing on rank 0 alone ends every rank" "exit $rc" "$(cat unwritable.log)"

echo "$passed passed, $failed failed"
[[ $failed -eq 0 ]]
