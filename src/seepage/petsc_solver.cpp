#include "ehm/seepage/petsc_solver.hpp"

#include "ehm/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numeric>

#ifdef EHM_HAVE_PETSC
#include <petscksp.h>
#endif

namespace ehm {

#ifdef EHM_HAVE_PETSC

namespace {

// PETSc returns error codes (the return handler below keeps it from printing its own trace):
// each becomes a RunError naming the call.
void check(PetscErrorCode code, const char *what) {
    if (code == 0)
        return;
    const char *text = nullptr;
    PetscErrorMessage(code, &text, nullptr);
    throw RunError(fmt::format("PETSc: {} failed: {}", what, text ? text : "unknown error"));
}

// PETSc starts on the first solver. Its signal handler is left out: SIGINT and SIGTERM are the
// run's own (a checkpoint, then "interrupted"), and a crash is reported as without PETSc.
// PETSC_OPTIONS in the environment still reaches it (KSPSetFromOptions below, with the
// prefix "seepage_").
void start_petsc() {
    PetscBool started = PETSC_FALSE;
    check(PetscInitialized(&started), "PetscInitialized");
    if (started)
        return;
    check(PetscOptionsSetValue(nullptr, "-no_signal_handler", nullptr), "PetscOptionsSetValue");
    check(PetscInitializeNoArguments(), "PetscInitialize");
    check(PetscPushErrorHandler(PetscReturnErrorHandler, nullptr), "PetscPushErrorHandler");
}

// Each block of a block Jacobi PC (unless PETSC_OPTIONS made it another PC): ICC(0) for the
// symmetric form, else ILU(0) with a positive-definite shift (unshifted, ILU(0) of the paper's
// operator meets a zero pivot on the five-spot); the blocks' own options after.
void configure_blocks(KSP ksp, bool symmetric) {
    PC pc = nullptr;
    check(KSPGetPC(ksp, &pc), "KSPGetPC");
    PetscBool block_jacobi = PETSC_FALSE;
    check(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(pc), PCBJACOBI, &block_jacobi),
          "PetscObjectTypeCompare");
    if (!block_jacobi)
        return;
    check(KSPSetUp(ksp), "KSPSetUp"); // makes the blocks
    PetscInt blocks = 0;
    KSP *sub = nullptr;
    check(PCBJacobiGetSubKSP(pc, &blocks, nullptr, &sub), "PCBJacobiGetSubKSP");
    for (PetscInt b = 0; b < blocks; ++b) {
        PC sub_pc = nullptr;
        check(KSPGetPC(sub[b], &sub_pc), "KSPGetPC");
        check(PCSetType(sub_pc, symmetric ? PCICC : PCILU), "PCSetType(block)");
        if (!symmetric)
            check(PCFactorSetShiftType(sub_pc, MAT_SHIFT_POSITIVE_DEFINITE),
                  "PCFactorSetShiftType");
        check(KSPSetFromOptions(sub[b]), "KSPSetFromOptions(block)");
    }
}

// The preconditioner matrix's entries for the ILU(0) of the paper's operator (places in the
// CSR values of `rows`, with their COO rows and columns). The two passes' stencil has about
// 100 entries per row, more than half of them under 5 % of the row's largest off the
// diagonal (the kernel's tails reached twice): the ILU(0) of the rest (about 44 per row on
// the five-spot) takes about half as long to apply and a third as long to make, and more
// than pays for the iterations it adds (bench/README.md). The pattern is chosen once, from the
// first values (off the diagonal they are the operator's times dt, so the choice does not depend on
// dt); dropped values are left out, not added to the diagonal (that was no faster).
std::vector<std::int64_t> thinned_entries(const SparseMatrix &system, std::span<const Index> rows,
                                          std::span<const PetscInt> number,
                                          std::vector<PetscInt> &coo_i,
                                          std::vector<PetscInt> &coo_j) {
    constexpr double drop = 0.05;
    const auto *start = system.outerIndexPtr();
    const auto *column = system.innerIndexPtr();
    const double *v = system.valuePtr();
    std::vector<std::int64_t> kept;
    coo_i.clear(), coo_j.clear();
    for (const Index i : rows) {
        double largest = 0.0;
        for (auto e = start[i]; e < start[i + 1]; ++e)
            if (column[e] != i)
                largest = std::max(largest, std::abs(v[e]));
        for (auto e = start[i]; e < start[i + 1]; ++e)
            if (column[e] == i || std::abs(v[e]) >= drop * largest) {
                kept.push_back(e);
                coo_i.push_back(number[i]);
                coo_j.push_back(number[column[e]]);
            }
    }
    return kept;
}

} // namespace

struct PetscLinearSolver::State {
    MPI_Comm comm = MPI_COMM_SELF;
    std::vector<Index> rows;         // this rank's particles, ascending
    std::vector<std::int64_t> entry; // per COO entry: its place in the CSR values
    // The preconditioner matrix's entries, where its pattern is the operator's thinned (the
    // paper's operator under ILU(0)): per entry its place in the CSR values.
    std::vector<std::int64_t> kept;
    ::Mat operator_matrix = nullptr, preconditioner_matrix = nullptr;
    ::Vec b = nullptr, x = nullptr;
    KSP ksp = nullptr;
    bool rebuild = true; // the preconditioner's values changed since it was set up
    bool symmetric = false;
    // Block Jacobi's blocks get their factorisation's type and shift once it made them (at
    // the first set-up), with their own options ("-seepage_sub_...") applied after.
    bool configure_blocks = false;
    std::vector<PetscScalar> values;

    ~State() {
        // Destroyed before PetscFinalize (PetscSession outlives every run).
        KSPDestroy(&ksp);
        VecDestroy(&x);
        VecDestroy(&b);
        MatDestroy(&preconditioner_matrix);
        MatDestroy(&operator_matrix);
    }

    void load(::Mat target, const SparseMatrix &system) {
        const double *v = system.valuePtr();
        for (std::size_t k = 0; k < entry.size(); ++k)
            values[k] = v[entry[k]];
        check(MatSetValuesCOO(target, values.data(), INSERT_VALUES), "MatSetValuesCOO");
    }

    void load_preconditioner(const SparseMatrix &system) {
        if (kept.empty()) {
            load(preconditioner_matrix, system);
            return;
        }
        const double *v = system.valuePtr();
        for (std::size_t k = 0; k < kept.size(); ++k)
            values[k] = v[kept[k]];
        check(MatSetValuesCOO(preconditioner_matrix, values.data(), INSERT_VALUES),
              "MatSetValuesCOO");
    }
};

PetscLinearSolver::PetscLinearSolver(const SparseMatrix &system, const Distribution *distribution,
                                     bool symmetric, PetscPreconditioner preconditioner,
                                     double tolerance)
    : state_(std::make_unique<State>()) {
    start_petsc();
    auto &s = *state_;
    const Index n = system.rows();
    // Rank-contiguous numbering: rank r's particles after those of the ranks before it.
    std::vector<PetscInt> number(n);
    if (distribution) {
        s.comm = PETSC_COMM_WORLD;
        const auto &members = distribution->plan().members;
        PetscInt next = 0;
        for (const auto &part : members)
            for (const Index i : part)
                number[i] = next++;
        const auto mine = distribution->plan().mine();
        s.rows.assign(mine.begin(), mine.end());
    } else {
        std::iota(number.begin(), number.end(), PetscInt{0});
        s.rows.resize(n);
        std::iota(s.rows.begin(), s.rows.end(), Index{0});
    }
    const auto *start = system.outerIndexPtr();
    const auto *column = system.innerIndexPtr();
    std::vector<PetscInt> coo_i, coo_j;
    for (const Index i : s.rows)
        for (auto e = start[i]; e < start[i + 1]; ++e) {
            coo_i.push_back(number[i]);
            coo_j.push_back(number[column[e]]);
            s.entry.push_back(e);
        }
    s.values.resize(s.entry.size());
    std::vector<PetscInt> pc_i = coo_i, pc_j = coo_j;
    if (!symmetric && preconditioner == PetscPreconditioner::Ilu)
        s.kept = thinned_entries(system, s.rows, number, pc_i, pc_j);

    const auto local = static_cast<PetscInt>(s.rows.size());
    for (::Mat *m : {&s.operator_matrix, &s.preconditioner_matrix}) {
        check(MatCreate(s.comm, m), "MatCreate");
        check(MatSetSizes(*m, local, local, PETSC_DETERMINE, PETSC_DETERMINE), "MatSetSizes");
        check(MatSetType(*m, MATAIJ), "MatSetType");
        // The arrays may be changed by the call: copies.
        const bool thinned = m == &s.preconditioner_matrix;
        std::vector<PetscInt> ci = thinned ? pc_i : coo_i, cj = thinned ? pc_j : coo_j;
        check(MatSetPreallocationCOO(*m, static_cast<PetscCount>(ci.size()), ci.data(), cj.data()),
              "MatSetPreallocationCOO");
        // The symmetric form is an M-matrix, so SPD for every value it will take.
        if (symmetric)
            for (const auto option : {MAT_SPD, MAT_SPD_ETERNAL})
                check(MatSetOption(*m, option, PETSC_TRUE), "MatSetOption(MAT_SPD)");
    }
    check(MatCreateVecs(s.operator_matrix, &s.x, &s.b), "MatCreateVecs");

    check(KSPCreate(s.comm, &s.ksp), "KSPCreate");
    // PETSC_OPTIONS reaches this solver with the prefix "seepage_" (-seepage_ksp_monitor).
    check(KSPSetOptionsPrefix(s.ksp, "seepage_"), "KSPSetOptionsPrefix");
    const bool ilu = preconditioner == PetscPreconditioner::Ilu;
    s.symmetric = symmetric;
    check(KSPSetType(s.ksp, symmetric ? KSPCG : KSPBCGS), "KSPSetType");
    if (!symmetric)
        check(KSPSetPCSide(s.ksp, PC_RIGHT), "KSPSetPCSide");
    // The unpreconditioned residual norm against ||b||, as the built-in solvers test it.
    check(KSPSetNormType(s.ksp, KSP_NORM_UNPRECONDITIONED), "KSPSetNormType");
    check(KSPSetTolerances(s.ksp, tolerance, PETSC_DEFAULT, PETSC_DEFAULT, 20000),
          "KSPSetTolerances");
    check(KSPSetInitialGuessNonzero(s.ksp, PETSC_TRUE), "KSPSetInitialGuessNonzero");
    PC pc = nullptr;
    check(KSPGetPC(s.ksp, &pc), "KSPGetPC");
    if (preconditioner == PetscPreconditioner::BoomerAmg) {
        check(PCSetType(pc, PCHYPRE), "PCSetType(hypre)");
        check(PCHYPRESetType(pc, "boomeramg"), "PCHYPRESetType");
    } else if (ilu) {
        check(PCSetType(pc, PCBJACOBI), "PCSetType(bjacobi)");
        s.configure_blocks = true;
    } else {
        check(PCSetType(pc, PCJACOBI), "PCSetType(jacobi)");
    }
    check(KSPSetFromOptions(s.ksp), "KSPSetFromOptions");
    check(KSPSetOperators(s.ksp, s.operator_matrix, s.preconditioner_matrix), "KSPSetOperators");
    set_preconditioner_values(system);
}

PetscLinearSolver::~PetscLinearSolver() = default;

void PetscLinearSolver::set_preconditioner_values(const SparseMatrix &system) {
    state_->load_preconditioner(system);
    state_->rebuild = true;
}

CgReport PetscLinearSolver::solve(const SparseMatrix &system, std::span<const double> rhs,
                                  std::span<double> x) {
    auto &s = *state_;
    s.load(s.operator_matrix, system);
    // The multigrid hierarchy is set up again only when the preconditioner's values changed.
    check(KSPSetReusePreconditioner(s.ksp, s.rebuild ? PETSC_FALSE : PETSC_TRUE),
          "KSPSetReusePreconditioner");
    s.rebuild = false;
    if (s.configure_blocks) {
        s.configure_blocks = false;
        configure_blocks(s.ksp, s.symmetric);
    }
    PetscScalar *bv = nullptr, *xv = nullptr;
    check(VecGetArray(s.b, &bv), "VecGetArray");
    check(VecGetArray(s.x, &xv), "VecGetArray");
    for (std::size_t t = 0; t < s.rows.size(); ++t)
        bv[t] = rhs[s.rows[t]], xv[t] = x[s.rows[t]];
    check(VecRestoreArray(s.x, &xv), "VecRestoreArray");
    check(VecRestoreArray(s.b, &bv), "VecRestoreArray");
    PetscReal b_norm = 0.0;
    check(VecNorm(s.b, NORM_2, &b_norm), "VecNorm");
    check(KSPSolve(s.ksp, s.b, s.x), "KSPSolve");
    PetscInt iterations = 0;
    PetscReal r_norm = 0.0;
    KSPConvergedReason reason{};
    check(KSPGetIterationNumber(s.ksp, &iterations), "KSPGetIterationNumber");
    check(KSPGetResidualNorm(s.ksp, &r_norm), "KSPGetResidualNorm");
    check(KSPGetConvergedReason(s.ksp, &reason), "KSPGetConvergedReason");
    const PetscScalar *out = nullptr;
    check(VecGetArrayRead(s.x, &out), "VecGetArrayRead");
    for (std::size_t t = 0; t < s.rows.size(); ++t)
        x[s.rows[t]] = out[t];
    check(VecRestoreArrayRead(s.x, &out), "VecRestoreArrayRead");
    return {static_cast<int>(iterations), b_norm > 0.0 ? r_norm / b_norm : r_norm, reason > 0};
}

std::string PetscLinearSolver::name() const {
    // What KSP and PC actually are: PETSC_OPTIONS may have changed either.
    KSPType ksp_type = nullptr;
    PCType pc_type = nullptr;
    PC pc = nullptr;
    check(KSPGetType(state_->ksp, &ksp_type), "KSPGetType");
    check(KSPGetPC(state_->ksp, &pc), "KSPGetPC");
    check(PCGetType(pc, &pc_type), "PCGetType");
    std::string pc_name = pc_type ? pc_type : "none";
    PetscInt blocks = 0;
    KSP *sub = nullptr;
    if (pc_name == PCBJACOBI && PCBJacobiGetSubKSP(pc, &blocks, nullptr, &sub) == 0 && blocks > 0) {
        PC sub_pc = nullptr;
        PCType sub_type = nullptr;
        check(KSPGetPC(sub[0], &sub_pc), "KSPGetPC");
        check(PCGetType(sub_pc, &sub_type), "PCGetType");
        pc_name += fmt::format("/{}", sub_type ? sub_type : "none");
    }
    if (pc_name == PCHYPRE) {
        const char *hypre = nullptr;
        check(PCHYPREGetType(pc, &hypre), "PCHYPREGetType");
        pc_name = hypre ? hypre : "hypre";
    }
    return fmt::format("petsc {} + {}", ksp_type ? ksp_type : "none", pc_name);
}

bool built_with_petsc() {
    return true;
}

#endif

std::string planned_petsc_name(bool symmetric, PetscPreconditioner preconditioner) {
    using P = PetscPreconditioner;
    const bool ilu = preconditioner == P::Ilu;
    return fmt::format("petsc {} + {}", symmetric ? "cg" : "bcgs",
                       preconditioner == P::BoomerAmg ? "boomeramg"
                       : ilu                          ? (symmetric ? "bjacobi/icc" : "bjacobi/ilu")
                                                      : "jacobi");
}

#ifdef EHM_HAVE_PETSC

PetscSession::~PetscSession() {
    PetscBool started = PETSC_FALSE, finished = PETSC_FALSE;
    if (PetscInitialized(&started) == 0 && started && PetscFinalized(&finished) == 0 && !finished)
        PetscFinalize();
}

#else // built without PETSc

struct PetscLinearSolver::State {};

PetscLinearSolver::PetscLinearSolver(const SparseMatrix &, const Distribution *, bool,
                                     PetscPreconditioner, double) {
    throw RunError("seepage: this build has no PETSc (install petsc-dev and build again)");
}
PetscLinearSolver::~PetscLinearSolver() = default;
void PetscLinearSolver::set_preconditioner_values(const SparseMatrix &) {}
CgReport PetscLinearSolver::solve(const SparseMatrix &, std::span<const double>,
                                  std::span<double>) {
    return {};
}
std::string PetscLinearSolver::name() const {
    return {};
}
bool built_with_petsc() {
    return false;
}
PetscSession::~PetscSession() = default;

#endif

} // namespace ehm
