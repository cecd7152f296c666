#pragma once
// The implicit seepage's linear solve through PETSc (Debian's petsc-dev, built with hypre):
// KSP with BoomerAMG, Jacobi or incomplete factorisations of each rank's block, on one rank or
// distributed over MPI_COMM_WORLD. The rest of the code does not include petsc.h. Without PETSc in
// the build built_with_petsc() says false and the constructor throws a RunError; the seepage
// stepper refuses the choice before that, as an input error at seepage.linear_solver
// (seepage_stepper.cpp).
//
// The system is the implicit solver's own, a I - c L (implicit_solver.hpp), given as the
// replicated owned x owned CSR matrix. Each rank hands PETSc the rows of its own particles
// (`rows`, ascending), numbered rank-contiguously: rank r's particles, in ascending order,
// after those of ranks 0 .. r - 1. The pattern is given once (MatSetPreallocationCOO) and the
// values refreshed on it (MatSetValuesCOO) whenever they change. Two matrices share the
// pattern: the operator of this solve, and the one the preconditioner is built from, so
// that the multigrid hierarchy is set up again only when the caller says its values changed
// (as the built-in incomplete Cholesky is factored again).
//
// Parallel AMG is not invariant to the rank count: the heads of 1, 2 or 3 ranks agree to the
// solver's tolerance, not bit for bit (docs/developer.md, "Distributed runs").
#include "ehm/core/types.hpp"
#include "ehm/parallel/halo.hpp"
#include "ehm/seepage/block_cholesky.hpp"
#include "ehm/seepage/linear_solver_choice.hpp"

#include <memory>
#include <span>
#include <string>
#include <vector>

namespace ehm {

class PetscLinearSolver {
public:
    // `system` is the owned x owned matrix whose pattern is fixed from now on; `distribution`
    // is the run's (null: one rank, every row). symmetric: conjugate gradients, else BiCGSTAB
    // preconditioned from the right (so both test the unpreconditioned residual norm, as
    // their recurrences update it, against `tolerance` times ||b||). `preconditioner` is BoomerAmg,
    // Jacobi or Ilu (the caller resolves Auto): Ilu is block Jacobi over the ranks with ICC(0)
    // (symmetric) or ILU(0) with a positive-definite shift in each block.
    PetscLinearSolver(const SparseMatrix &system, const Distribution *distribution, bool symmetric,
                      PetscPreconditioner preconditioner, double tolerance);
    ~PetscLinearSolver();
    PetscLinearSolver(const PetscLinearSolver &) = delete;
    PetscLinearSolver &operator=(const PetscLinearSolver &) = delete;

    // The values the preconditioner is built from (same pattern as the constructor's).
    void set_preconditioner_values(const SparseMatrix &system);
    // Solves system x = rhs for this rank's rows, from `x` as the initial guess; afterwards
    // `x` (every owned particle) holds this rank's rows of the solution, the rest untouched.
    // The report is the built-in CG's (block_cholesky.hpp): error = the final residual norm
    // over ||b||.
    CgReport solve(const SparseMatrix &system, std::span<const double> rhs, std::span<double> x);
    // "petsc cg + boomeramg", "petsc bcgs + bjacobi/ilu" and the like, for the summary: the
    // KSP and PC types (a block PC with its first block's) as set up, PETSC_OPTIONS included.
    [[nodiscard]] std::string name() const;

private:
    struct State;
    std::unique_ptr<State> state_;
};

// The name() a solver of these choices will have (PETSC_OPTIONS aside), before it is made.
std::string planned_petsc_name(bool symmetric, PetscPreconditioner preconditioner);

// Finalises PETSc at the end of main if a solver initialised it (PETSc initialises itself
// lazily, on the first solver, so runs that never use it never start it).
class PetscSession {
public:
    PetscSession() = default;
    ~PetscSession();
    PetscSession(const PetscSession &) = delete;
    PetscSession &operator=(const PetscSession &) = delete;
};

} // namespace ehm
