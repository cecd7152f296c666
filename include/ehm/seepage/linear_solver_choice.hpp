#pragma once
// What solves the implicit seepage's linear systems (seepage.linear_solver and
// seepage.preconditioner, implicit_solver.hpp and petsc_solver.hpp): the built-in solvers
// (one rank), or PETSc's Krylov solvers with algebraic multigrid (one rank or distributed).
// LinearSolver::Auto: PETSc on more than one rank, the built-in solvers on one.
// PetscPreconditioner::Auto: BoomerAMG for the symmetric form (Brookshaw's scheme), Jacobi for
// the paper's unsymmetric two-pass operator, the preconditioner of the built-in BiCGSTAB too
// (there of each system, here of the preconditioner matrix, kept between set-ups): on the five-spot
// (examples/five_spot.toml with scheme = "paper") BiCGSTAB with BoomerAMG took 339 s and
// with ILU(0) broke down, where Jacobi took 9,714 iterations (bench/README.md). PETSc's own
// multigrid, GAMG, is not offered: with PETSc 3.18.5 its default smoother made CG stop on an
// indefinite preconditioner, and on two ranks its coarsening did not finish on the five-spot.
namespace ehm {

enum class LinearSolver { Auto, Builtin, Petsc };
enum class PetscPreconditioner { Auto, BoomerAmg, Jacobi };

// Whether this library was built with PETSc (ehmsph --version says it).
bool built_with_petsc();

} // namespace ehm
