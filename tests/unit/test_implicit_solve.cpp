// The implicit seepage solve: the symmetric form of Brookshaw's operator (conjugate gradients
// with incomplete Cholesky), its refresh by value, and the step against a direct solve of the
// unscaled backward-Euler equations.
#include "ehm/seepage/implicit_solver.hpp"
#include "ehm/setup/seepage_setup.hpp"
#include "scenario_text.hpp"

#include <Eigen/SparseLU>
#include <gtest/gtest.h>
#include <random>

using namespace ehm;
using ehm::testing::box_scenario;
using ehm::testing::scenario_from;

namespace {

// Held edges (antisymmetric ghosts), mirror walls, a held box (Shortley-Weller crossings), a
// water-filled flaw and a dry one; permeability and storage varying by a factor 100 between
// particles, as damage and Eq 20 make them.
std::unique_ptr<SeepageSample<2>> mixed_sample(const char *scheme, unsigned seed) {
    const std::string extra =
        "[[hydraulics.boundaries]]\nwhere = { edge = \"left\" }\npressure = \"1 MPa\"\n"
        "[[hydraulics.boundaries]]\nwhere = { box = [[9.5, 6.5], [12, 9]] }\n"
        "pressure = \"-0.5 MPa\"\n";
    const std::string rest = std::string("[seepage]\nscheme = \"") + scheme +
                             "\"\n[[flaws]]\ncenter = [6, 4]\nlength = 3\nwidth = 2\n"
                             "water_pressure = \"3 MPa\"\n"
                             "[[flaws]]\ncenter = [3, 6]\nlength = 3\nangle = \"30 deg\"\n";
    auto m = build_seepage_sample<2>(scenario_from(box_scenario(12, 9, 0, extra) + rest));
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> decade(-1, 1);
    const Index n = m->particles.owned;
    std::vector<double> kappa(n), storage(n);
    for (Index i = 0; i < n; ++i) {
        kappa[i] = 1e-6 * std::pow(10.0, decade(rng));
        storage[i] = 1e-5 * std::pow(10.0, decade(rng));
    }
    m->seepage->set_permeability(kappa);
    m->seepage->set_storage(storage);
    return m;
}

// H^{n+1} of (I - dt L) H^{n+1} = H^n + dt b on free rows, H = held head on held rows, by a
// sparse LU of that system as it stands (no scaling, no held columns moved).
Eigen::VectorXd direct_step(const SeepageModel<2> &model, const Eigen::VectorXd &head, double dt) {
    const auto op = assemble_operator(model);
    const Index n = model.particles().owned;
    std::vector<Eigen::Triplet<double>> entries;
    Eigen::VectorXd rhs(n);
    for (Index i = 0; i < n; ++i) {
        const bool held = model.fixed()[i] != 0;
        rhs[i] = held ? model.fixed_head()[i] : head[i] + dt * op.shift[i];
        entries.emplace_back(i, i, 1.0);
        if (held)
            continue;
        for (SparseMatrix::InnerIterator e(op.matrix, i); e; ++e)
            entries.emplace_back(i, e.col(), -dt * e.value());
    }
    Eigen::SparseMatrix<double> a(n, n);
    a.setFromTriplets(entries.begin(), entries.end());
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(a);
    return lu.solve(rhs);
}

} // namespace

TEST(ImplicitSolve, BrookshawIsSymmetricWhenScaledAndThePaperSchemeIsNot) {
    auto brookshaw = mixed_sample("brookshaw", 1);
    auto paper = mixed_sample("paper", 1);
    EXPECT_TRUE(ImplicitSeepage<2>(*brookshaw->seepage, 1e-12).symmetric());
    EXPECT_FALSE(ImplicitSeepage<2>(*paper->seepage, 1e-12).symmetric());
}

// Both forms (CG on the scaled, reduced system; BiCGSTAB on the system as it stands) against
// the direct solve, over steps from far below to far above the explicit stable step, and over
// three steps of one dt, where the factor is kept.
TEST(ImplicitSolve, StepsAgreeWithADirectSolveOfTheUnscaledSystem) {
    for (const char *scheme : {"brookshaw", "paper"}) {
        auto m = mixed_sample(scheme, 2);
        const Index n = m->particles.owned;
        ImplicitSeepage<2> solver(*m->seepage, 1e-13);
        std::mt19937 rng(5);
        std::uniform_real_distribution<double> u(-50, 50);
        std::vector<double> head(m->particles.size());
        for (Index i = 0; i < n; ++i)
            head[i] = m->seepage->fixed()[i] ? m->seepage->fixed_head()[i] : u(rng);
        for (double dt : {1e-4, 1.0, 1.0, 1.0, 1e4}) {
            const Eigen::VectorXd before = Eigen::Map<Eigen::VectorXd>(head.data(), n);
            const Eigen::VectorXd expected = direct_step(*m->seepage, before, dt);
            solver.step(head, dt);
            const Eigen::Map<Eigen::VectorXd> got(head.data(), n);
            EXPECT_LT((got - expected).norm(), 1e-9 * expected.norm()) << scheme << " dt " << dt;
        }
    }
}

namespace {
// The steady state of `solver` (on the sample m): L H = -b on free rows.
void expect_steady_state(const SeepageSample<2> &m, ImplicitSeepage<2> &solver) {
    const Index n = m.particles.owned;
    std::vector<double> head(m.particles.size(), 0.0);
    solver.steady(head);
    const auto &op = solver.op();
    const Eigen::VectorXd rate = op.matrix * Eigen::Map<Eigen::VectorXd>(head.data(), n) + op.shift;
    const double scale = (op.shift.cwiseAbs().maxCoeff());
    for (Index i = 0; i < n; ++i)
        if (!m.seepage->fixed()[i])
            EXPECT_NEAR(rate[i], 0.0, 1e-9 * scale) << i;
}
} // namespace

TEST(ImplicitSolve, SteadyStateHasNoResidualInTheUnscaledEquations) {
    auto m = mixed_sample("brookshaw", 3);
    ImplicitSeepage<2> solver(*m->seepage, 1e-13);
    expect_steady_state(*m, solver);
}

// refresh() writes the new permeability's values on the kept pattern: the same bits as the
// operator assembled anew.
TEST(ImplicitSolve, RefreshByValueIsTheOperatorAssembledAnew) {
    auto m = mixed_sample("brookshaw", 4);
    ImplicitSeepage<2> solver(*m->seepage, 1e-12);
    std::vector<double> kappa(m->seepage->permeability().begin(),
                              m->seepage->permeability().begin() + m->particles.owned);
    for (std::size_t i = 0; i < kappa.size(); i += 3)
        kappa[i] *= 1000.0; // a crack opening
    m->seepage->set_permeability(kappa);
    solver.refresh();
    const auto fresh = assemble_operator(*m->seepage);
    const auto &kept = solver.op();
    ASSERT_EQ(kept.matrix.nonZeros(), fresh.matrix.nonZeros());
    for (Index e = 0; e < fresh.matrix.nonZeros(); ++e) {
        EXPECT_EQ(kept.matrix.innerIndexPtr()[e], fresh.matrix.innerIndexPtr()[e]);
        EXPECT_EQ(kept.matrix.valuePtr()[e], fresh.matrix.valuePtr()[e]) << e;
    }
    for (Index i = 0; i < fresh.shift.size(); ++i)
        EXPECT_EQ(kept.shift[i], fresh.shift[i]) << i;
    EXPECT_TRUE(solver.symmetric());
}

// The factor follows the operator and dt: kept over steps of one dt (also when the last step is
// cut by round-off), of dt within the same power of two, and over a refresh that changes
// nothing; made again for a dt in another power of two or a changed permeability.
TEST(ImplicitSolve, FactorIsMadeAgainOnlyWhenTheSystemChanges) {
    auto m = mixed_sample("brookshaw", 6);
    ImplicitSeepage<2> solver(*m->seepage, 1e-10);
    std::vector<double> head(m->particles.size(), 0.0);
    solver.step(head, 0.5);
    solver.step(head, 0.5);
    solver.step(head, 0.5 * (1 + 1e-15));
    EXPECT_EQ(solver.factorisations(), 1);
    solver.refresh();
    solver.step(head, 0.5);
    solver.step(head, 0.9);
    EXPECT_EQ(solver.factorisations(), 1);
    solver.step(head, 1.2);
    EXPECT_EQ(solver.factorisations(), 2);
    std::vector<double> kappa(m->seepage->permeability().begin(),
                              m->seepage->permeability().begin() + m->particles.owned);
    kappa[7] *= 2.0;
    m->seepage->set_permeability(kappa);
    solver.refresh();
    solver.step(head, 1.2);
    EXPECT_EQ(solver.factorisations(), 3);
}

namespace {
// Ends PETSc at exit, if a test below started it (as ehmsph's main does).
const PetscSession petsc_session;
} // namespace

// The same steps through PETSc (one rank), against the direct solve, as the built-in solvers
// above: conjugate gradients (Brookshaw) with BoomerAMG, Jacobi or ICC(0), BiCGSTAB (paper)
// with Jacobi or with the shifted ILU(0) of the thinned operator, and the automatic choice
// (BoomerAMG for Brookshaw, ILU(0) for the paper's operator).
TEST(ImplicitSolve, PetscStepsAgreeWithADirectSolveOfTheUnscaledSystem) {
    if (!built_with_petsc())
        GTEST_SKIP() << "built without PETSc";
    using P = PetscPreconditioner;
    const std::vector<std::tuple<const char *, P, const char *>> cases{
        {"brookshaw", P::BoomerAmg, "petsc cg + boomeramg"},
        {"brookshaw", P::Jacobi, "petsc cg + jacobi"},
        {"brookshaw", P::Auto, "petsc cg + boomeramg"},
        {"brookshaw", P::Ilu, "petsc cg + bjacobi/icc"},
        {"paper", P::Jacobi, "petsc bcgs + jacobi"},
        {"paper", P::Ilu, "petsc bcgs + bjacobi/ilu"},
        {"paper", P::Auto, "petsc bcgs + bjacobi/ilu"}};
    for (const auto &[scheme, preconditioner, name] : cases) {
        auto m = mixed_sample(scheme, 2);
        const Index n = m->particles.owned;
        ImplicitSeepage<2> solver(*m->seepage, 1e-13);
        solver.use_petsc(preconditioner, nullptr);
        EXPECT_EQ(solver.solver_name(), name); // as planned, before the first solve
        SCOPED_TRACE(solver.solver_name());
        std::mt19937 rng(5);
        std::uniform_real_distribution<double> u(-50, 50);
        std::vector<double> head(m->particles.size());
        for (Index i = 0; i < n; ++i)
            head[i] = m->seepage->fixed()[i] ? m->seepage->fixed_head()[i] : u(rng);
        for (double dt : {1e-4, 1.0, 1.0, 1e4}) {
            SCOPED_TRACE(dt);
            const Eigen::VectorXd before = Eigen::Map<Eigen::VectorXd>(head.data(), n);
            const Eigen::VectorXd expected = direct_step(*m->seepage, before, dt);
            const auto report = solver.step(head, dt);
            const Eigen::Map<Eigen::VectorXd> got(head.data(), n);
            EXPECT_LT((got - expected).norm(), 1e-9 * expected.norm())
                << solver.solver_name() << " dt " << dt;
            EXPECT_GT(report.iterations, 0);
            EXPECT_LE(report.residual, 1e-13);
        }
        EXPECT_EQ(solver.solver_name(), name);
        // Steps of 1e-4, 1 (twice) and 1e4 s: a multigrid set-up for each power of two.
        EXPECT_EQ(solver.factorisations(), 3);
    }
}

TEST(ImplicitSolve, PetscSteadyStateHasNoResidualInTheUnscaledEquations) {
    if (!built_with_petsc())
        GTEST_SKIP() << "built without PETSc";
    auto m = mixed_sample("brookshaw", 3);
    ImplicitSeepage<2> solver(*m->seepage, 1e-13);
    solver.use_petsc(PetscPreconditioner::Auto, nullptr);
    expect_steady_state(*m, solver);
}
