#pragma once
// Implicit seepage: the discrete operator is affine, dH/dt = L H + b (b from fixed-pressure
// edges through the ghost offsets), assembled once as a sparse matrix over owned particles.
// Backward Euler solves (I - dt L) H^{n+1} = H^n + dt b; steady solves L H = -b. Reservoir
// rows are identities. Each step starts from the linear extrapolation of the last two states.
//  - Brookshaw's scheme: V_i S_i L_ij = V_j S_j L_ji (its pair weight is symmetric in i and j
//    but for the partner's volume), so rows scaled by V_i S_i, with the held heads moved to the
//    right-hand side, are a symmetric M-matrix. That form is solved by conjugate gradients with
//    a modified incomplete Cholesky preconditioner in row blocks (block_cholesky.hpp; natural
//    ordering within them: fewer iterations and half the time of AMD's on the 4.2 sample, as
//    measured with Eigen's incomplete Cholesky before), factored again only when
//    the operator's values change (permeability after breaks) or dt leaves its power of two.
//    Whether the form is symmetric is checked on the assembled matrix when the solver is built, not
//    assumed; a permeability that changes later keeps it (kappa_ij is a pair mean). After breaks
//    the operator is refreshed by value on its pattern.
//  - The paper's scheme is not symmetric (two passes of corrected gradients): BiCGSTAB with a
//    Jacobi preconditioner. Measured on the five-spot, incomplete LU cost 2.5-6 s to factor and
//    broke down (NaN) at dt = 1 d, while Jacobi costs 2.5 ms per iteration.
//  - Either form can go to PETSc instead (use_petsc: conjugate gradients or BiCGSTAB with
//    algebraic multigrid, petsc_solver.hpp), on one rank or distributed: every rank keeps the
//    whole operator (the replicated state of a distributed run, halo.hpp) and PETSc solves
//    each rank's rows; the multigrid is set up again where the built-in preconditioner would
//    be factored again.
#include "ehm/seepage/block_cholesky.hpp"
#include "ehm/seepage/petsc_solver.hpp"
#include "ehm/seepage/seepage_model.hpp"

#include <memory>
#include <string>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>

namespace ehm {

template <int Dim> struct AffineOperator {
    SparseMatrix matrix;   // L, owned x owned
    Eigen::VectorXd shift; // b
};

// L and b of the model's scheme, consistent with SeepageModel::head_rate().
template <int Dim> AffineOperator<Dim> assemble_operator(const SeepageModel<Dim> &model);

struct SolveReport {
    int iterations = 0;
    double residual = 0.0;
};

template <int Dim> class ImplicitSeepage {
public:
    ImplicitSeepage(const SeepageModel<Dim> &model, double tolerance);

    // One backward-Euler step of length dt on the owned heads; `source` (empty, or dH/dt per
    // owned particle) is added to the free rows' right-hand side.
    SolveReport step(std::span<double> head, double dt, std::span<const double> source = {});
    // The steady state.
    SolveReport steady(std::span<double> head);

    [[nodiscard]] const AffineOperator<Dim> &op() const { return op_; }
    // After the model's permeability changed (coupled runs, as links break): the operator
    // again, on the same pattern.
    void refresh();
    // Whether the solves use the symmetric form (conjugate gradients).
    [[nodiscard]] bool symmetric() const { return symmetric_; }
    // Preconditioner set-ups so far: incomplete Cholesky factorisations (the symmetric
    // form) or PETSc multigrid hierarchies.
    [[nodiscard]] long factorisations() const { return factorisations_; }
    // Solve through PETSc from the next step on, over `distribution`'s ranks (null: this
    // rank alone), with `preconditioner` (Auto: linear_solver_choice.hpp). Each solve leaves this
    // rank's rows of the heads; the caller gathers them.
    void use_petsc(PetscPreconditioner preconditioner, const Distribution *distribution);
    // What solves the systems, for the summary ("builtin cg + block mic", "petsc cg +
    // boomeramg", ...).
    [[nodiscard]] std::string solver_name() const;

    // The previous state the next initial guess extrapolates from (checkpoints).
    [[nodiscard]] std::span<const double> previous() const {
        return {previous_.data(), static_cast<std::size_t>(previous_.size())};
    }
    [[nodiscard]] double previous_dt() const { return previous_dt_; }
    void restore_previous(std::span<const double> head, double dt) {
        previous_ =
            Eigen::Map<const Eigen::VectorXd>(head.data(), static_cast<Eigen::Index>(head.size()));
        previous_dt_ = dt;
    }

private:
    void scale_rows(); // row_scale_ from the model's volumes and storage
    // system_ = a I - c L on free rows, identity on held rows; rhs holds the free rows' right-
    // hand side and the held heads, and leaves in the form that is solved.
    void assemble_system(double a, double c, Eigen::VectorXd &rhs);
    // assemble_system, after factoring the preconditioner again where the operator or c changed.
    void prepare_system(double a, double c, Eigen::VectorXd &rhs);
    SolveReport solve(const Eigen::VectorXd &rhs, const Eigen::VectorXd &guess,
                      std::span<double> head);

    const SeepageModel<Dim> &model_;
    AffineOperator<Dim> op_;
    double tolerance_;
    SparseMatrix system_;
    std::vector<std::int32_t> link_entry_; // Brookshaw: each link's entry (refresh by value)
    bool symmetric_ = false;
    Eigen::VectorXd row_scale_; // V_i S_i over its largest value: the symmetric form's rows
    std::vector<double> values_before_; // refresh(): the operator's values before it
    bool analysed_ = false;             // the preconditioner knows system_'s pattern
    bool factored_ = false;             // ... and its values, those of a I - c L:
    double factored_a_ = 0.0, factored_c_ = 0.0;
    long factorisations_ = 0;
    BlockCholesky preconditioner_;
    bool petsc_ = false; // use_petsc was called
    PetscPreconditioner petsc_preconditioner_{};
    const Distribution *distribution_ = nullptr;
    std::unique_ptr<PetscLinearSolver> petsc_solver_; // made on the first solve
    Eigen::VectorXd previous_; // H^{n-1}, for the initial guess
    double previous_dt_ = 0.0;
};

} // namespace ehm
