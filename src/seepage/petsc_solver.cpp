#include "ehm/seepage/petsc_solver.hpp"

#include "ehm/core/error.hpp"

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

} // namespace

struct PetscLinearSolver::State {
    MPI_Comm comm = MPI_COMM_SELF;
    std::vector<Index> rows;         // this rank's particles, ascending
    std::vector<std::int64_t> entry; // per COO entry: its place in the CSR values
    ::Mat operator_matrix = nullptr, preconditioner_matrix = nullptr;
    ::Vec b = nullptr, x = nullptr;
    KSP ksp = nullptr;
    bool rebuild = true; // the preconditioner's values changed since it was set up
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

    const auto local = static_cast<PetscInt>(s.rows.size());
    for (::Mat *m : {&s.operator_matrix, &s.preconditioner_matrix}) {
        check(MatCreate(s.comm, m), "MatCreate");
        check(MatSetSizes(*m, local, local, PETSC_DETERMINE, PETSC_DETERMINE), "MatSetSizes");
        check(MatSetType(*m, MATAIJ), "MatSetType");
        // The arrays may be changed by the call: copies.
        std::vector<PetscInt> ci = coo_i, cj = coo_j;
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
    } else {
        check(PCSetType(pc, PCJACOBI), "PCSetType(jacobi)");
    }
    check(KSPSetFromOptions(s.ksp), "KSPSetFromOptions");
    check(KSPSetOperators(s.ksp, s.operator_matrix, s.preconditioner_matrix), "KSPSetOperators");
    set_preconditioner_values(system);
}

PetscLinearSolver::~PetscLinearSolver() = default;

void PetscLinearSolver::set_preconditioner_values(const SparseMatrix &system) {
    state_->load(state_->preconditioner_matrix, system);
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
