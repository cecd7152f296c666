#pragma once
// What solves the implicit seepage's linear systems (seepage.linear_solver and
// seepage.preconditioner, implicit_solver.hpp and petsc_solver.hpp): the built-in solvers
// (one rank), or PETSc's Krylov solvers with algebraic multigrid (one rank or distributed).
// LinearSolver::Auto: PETSc under mpirun, the built-in solvers otherwise.
// PetscPreconditioner::Auto: BoomerAMG for the symmetric form (Brookshaw's scheme), Jacobi for
// the paper's unsymmetric two-pass operator, as the built-in BiCGSTAB has: on the five-spot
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
