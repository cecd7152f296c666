#pragma once
// Implicit seepage: the discrete operator is affine, dH/dt = L H + b (b from fixed-pressure
// edges through the ghost offsets), assembled once as a sparse matrix over owned particles.
// Backward Euler solves (I - dt L) H^{n+1} = H^n + dt b; steady solves L H = -b. Reservoir
// rows are identities. The matrix is non-symmetric (corrected gradients), so BiCGSTAB with a
// Jacobi preconditioner: measured on the five-spot, incomplete LU cost 2.5-6 s to factor and
// broke down (NaN) at dt = 1 d, while Jacobi costs 2.5 ms per iteration. Each step starts
// from the linear extrapolation of the last two states.
#include "ehm/seepage/seepage_model.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>

namespace ehm {

// 32-bit column indices: the solve is bound by memory traffic, and a rank holds < 2^31 entries.
using SparseMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, std::int32_t>;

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
    void refresh() { op_ = assemble_operator(model_); }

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
    SolveReport solve(const Eigen::VectorXd &rhs, const Eigen::VectorXd &guess,
                      std::span<double> head);

    const SeepageModel<Dim> &model_;
    AffineOperator<Dim> op_;
    double tolerance_;
    SparseMatrix system_;
    Eigen::VectorXd previous_; // H^{n-1}, for the initial guess
    double previous_dt_ = 0.0;
};

} // namespace ehm
