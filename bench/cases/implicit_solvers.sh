#!/usr/bin/env bash
# The implicit seepage's linear solvers on the five-spot to 100 d (examples/five_spot.toml,
# 40,000 particles, 56 backward-Euler steps growing from 0.002 d to 10 d, tolerance 1e-8),
# both schemes: the built-in solvers (conjugate gradients with block MIC(0) for Brookshaw's
# scheme, BiCGSTAB with Jacobi for the paper's) on 1 and 2 threads, and PETSc's
# (seepage.linear_solver = "petsc") on 1 rank and on 2 ranks of one thread each, with the
# automatic preconditioner (BoomerAMG for Brookshaw; for the paper, GMRES with each rank's
# ILU(0) of the thinned operator) and another (Jacobi for Brookshaw; BiCGSTAB with Jacobi,
# the earlier automatic choice, for the paper).
# Prints the solver as the summary names it, the linear iterations, the time loop's and the
# whole run's seconds. Usage: bench/cases/implicit_solvers.sh [BUILD_DIR] [CASE]
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=$(realpath "${1:-build/release}/ehmsph")
case=${2:-examples/five_spot.toml}
out=out/bench-implicit
mkdir -p "$out"
export OMP_WAIT_POLICY=passive OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
echo "| scheme | ranks x threads | solver | linear iterations | loop (s) | wall (s) |"
echo "|---|---|---|---|---|---|"
one() {
    local scheme=$1 ranks=$2 threads=$3
    shift 3
    local dir=$out/run launch=("$bin")
    rm -rf "$dir"
    [[ $ranks -gt 1 ]] && launch=(mpiexec -n "$ranks" --bind-to core "$bin")
    if ! "${launch[@]}" run "$case" --quiet --out "$dir" --threads "$threads" \
        --set seepage.scheme="$scheme" --set output.images=false "$@" >"$out/log" 2>&1; then
        echo "| $scheme | $ranks x $threads | $* | failed: $(grep -m1 error "$out/log") | | |"
        return
    fi
    python3 - "$dir/summary.json" "$scheme" "$ranks x $threads" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
q = s["seepage"]
print(f"| {sys.argv[2]} | {sys.argv[3]} | {q['linear_solver']} | {q['linear_iterations']} | "
      f"{s['time_loop_seconds']:.2f} | {s['wall_seconds']:.2f} |")
PY
}
for scheme in brookshaw paper; do
    other=jacobi
    one "$scheme" 1 1
    one "$scheme" 1 2
    one "$scheme" 1 1 --set seepage.linear_solver=petsc
    one "$scheme" 2 1
    one "$scheme" 2 1 --set seepage.preconditioner="$other"
done
