#pragma once
// What solves the implicit seepage's linear systems (seepage.linear_solver and
// seepage.preconditioner, implicit_solver.hpp and petsc_solver.hpp): the built-in solvers
// (one rank), or PETSc's Krylov solvers with algebraic multigrid (one rank or distributed).
// LinearSolver::Auto: PETSc on more than one rank, the built-in solvers on one.
// PetscPreconditioner::Auto: BoomerAMG for the symmetric form (Brookshaw's scheme); for the
// paper's unsymmetric two-pass operator, ILU(0) of each rank's block (block Jacobi) with a
// positive-definite shift, on the operator's pattern thinned to the entries of at least 5 %
// of their row's largest, under BiCGSTAB: on the five-spot (examples/five_spot.toml with
// scheme = "paper") BiCGSTAB with BoomerAMG took 339 s, ILU(0) without a shift broke down
// (a zero pivot), and this choice took 0.45-0.65 of the time of BiCGSTAB with Jacobi
// (bench/README.md). Ilu with the symmetric form is ICC(0) of each block under CG. PETSc's own
// multigrid, GAMG, is not offered: with PETSc 3.18.5 its default smoother made CG stop on an
// indefinite preconditioner, and on two ranks its coarsening did not finish on the five-spot.
namespace ehm {

enum class LinearSolver { Auto, Builtin, Petsc };
enum class PetscPreconditioner { Auto, BoomerAmg, Jacobi, Ilu };

// Whether this library was built with PETSc (ehmsph --version says it).
bool built_with_petsc();

} // namespace ehm
