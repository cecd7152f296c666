#include "ehm/boundary/ghosts.hpp"
#include "ehm/links/kernel.hpp"
#include "ehm/seepage/implicit_solver.hpp"
#include "ehm/seepage/stable_step.hpp"
#include "ehm/setup/seepage_setup.hpp"
#include "ehm/sim/seepage_stepper.hpp"
#include "scenario_text.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cstdio>
#include <gtest/gtest.h>
#include <random>
#include <utility>
#include <vector>

using namespace ehm;
using ehm::testing::box_scenario;
using ehm::testing::scenario_from;

namespace {

const char *scheme_text(SeepageScheme s) {
    return s == SeepageScheme::Paper ? "paper" : "brookshaw";
}

std::string with_scheme(std::string text, SeepageScheme s) {
    return text + "[seepage]\nscheme = \"" + scheme_text(s) + "\"\n";
}

class BothSchemes : public ::testing::TestWithParam<SeepageScheme> {};

} // namespace

// Patch test: a linear head along x between two held edges (antisymmetric ghosts) with no-flow
// walls along it (symmetric ghosts) is a steady state with a uniform Darcy velocity, at
// every particle including edges and corners.
TEST_P(BothSchemes, LinearHeadGivesUniformDarcyVelocityAndNoChange) {
    const double k = 1e-6, g = 0.5; // head gradient (m/m)
    const double h_left = 100.0 / water_unit_weight * 1e6;
    const std::string bc =
        "[[hydraulics.boundaries]]\nwhere = { edge = \"left\" }\npressure = " +
        std::to_string(h_left * water_unit_weight) +
        "\n[[hydraulics.boundaries]]\nwhere = { edge = \"right\" }\npressure = " +
        std::to_string((h_left - g * 10) * water_unit_weight) + "\n";
    auto sc = scenario_from(with_scheme(box_scenario(10, 6, 0, bc), GetParam()));
    auto m = build_seepage_sample<2>(sc);
    std::vector<double> head(m->particles.size());
    for (Index i = 0; i < m->particles.owned; ++i)
        head[i] = h_left - g * m->particles.position[i].x();
    std::vector<Vec<2>> darcy(m->particles.size());
    std::vector<double> rate(m->particles.owned);
    m->seepage->darcy_velocity(head, darcy);
    m->seepage->head_rate(head, darcy, rate);
    for (Index i = 0; i < m->particles.owned; ++i) {
        EXPECT_NEAR(darcy[i].x(), k * g, 1e-12 * k * g * 10) << i;
        EXPECT_NEAR(darcy[i].y(), 0.0, 1e-12 * k * g * 10) << i;
        EXPECT_NEAR(rate[i], 0.0, 1e-12 * k / 1e-5 * h_left)
            << i; // round-off of kappa H / (S dx^2)
    }
}

// The same patch test at free edges: the faces of an empty slot (particles removed, no
// ghosts), where only the gradient correction keeps the Darcy velocity exact. Damage
// thresholds [0.99, 1] keep the permeability uniform, so v = -kappa grad H exactly.
TEST(Seepage, LinearHeadGivesUniformDarcyVelocityAtFreeEdges) {
    const double k = 1e-6, g = 0.25, h0 = 50.0;
    const std::string bc = "damage_thresholds = [0.99, 1.0]\n"
                           "[[hydraulics.boundaries]]\nwhere = { edge = \"bottom\" }\npressure = " +
                           std::to_string(h0 * water_unit_weight) +
                           "\n[[hydraulics.boundaries]]\nwhere = { edge = \"top\" }\npressure = " +
                           std::to_string((h0 - 10 * g) * water_unit_weight) + "\n";
    auto sc =
        scenario_from(box_scenario(12, 10, 0, bc) +
                      "[[flaws]]\ncenter = [6, 5]\nlength = 4\nwidth = 2\nangle = \"20 deg\"\n");
    auto m = build_seepage_sample<2>(sc);
    ASSERT_LT(m->particles.owned, 120); // the slot removed particles
    std::vector<double> head(m->particles.size());
    for (Index i = 0; i < m->particles.owned; ++i)
        head[i] = h0 - g * m->particles.position[i].y();
    std::vector<Vec<2>> darcy(m->particles.size());
    m->seepage->darcy_velocity(head, darcy);
    for (Index i = 0; i < m->particles.owned; ++i) {
        EXPECT_NEAR(darcy[i].x(), 0.0, 1e-11 * k * g) << i;
        EXPECT_NEAR(darcy[i].y(), k * g, 1e-11 * k * g) << i;
    }
}

TEST_P(BothSchemes, ConstantHeadGivesNoFlow) {
    auto m = build_seepage_sample<2>(scenario_from(with_scheme(box_scenario(8, 8), GetParam())));
    std::vector<double> head(m->particles.size(), 42.0), rate(m->particles.owned);
    std::vector<Vec<2>> darcy(m->particles.size(), Vec<2>::Ones());
    m->seepage->head_rate(head, darcy, rate);
    m->seepage->darcy_velocity(head, darcy);
    for (Index i = 0; i < m->particles.owned; ++i) {
        EXPECT_EQ(darcy[i].norm(), 0.0);
        EXPECT_EQ(rate[i], 0.0);
    }
}

// The assembled sparse operator (implicit and steady solves) is the same operator as the
// matrix-free passes, with held edges, a reservoir slot and a cut line.
TEST_P(BothSchemes, AssembledOperatorMatchesMatrixFreePasses) {
    const std::string extra =
        "[[hydraulics.boundaries]]\nwhere = { edge = \"left\" }\npressure = \"1 MPa\"\n"
        "[[hydraulics.boundaries]]\nwhere = { edge = \"top\" }\npressure = \"-2 MPa\"\n";
    const std::string flaws =
        "[[flaws]]\ncenter = [6, 4]\nlength = 3\nwidth = 2\nwater_pressure = \"3 MPa\"\n"
        "[[flaws]]\ncenter = [3, 6]\nlength = 3\nangle = \"30 deg\"\n";
    auto m = build_seepage_sample<2>(
        scenario_from(with_scheme(box_scenario(12, 9, 0, extra), GetParam()) + flaws));
    const auto op = assemble_operator(*m->seepage);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    const Index n = m->particles.owned;
    std::vector<double> head(m->particles.size()), rate(n);
    for (Index i = 0; i < n; ++i)
        head[i] = 100 * u(rng);
    std::vector<Vec<2>> darcy(m->particles.size());
    m->seepage->head_rate(head, darcy, rate);
    const Eigen::VectorXd assembled =
        op.matrix * Eigen::Map<Eigen::VectorXd>(head.data(), n) + op.shift;
    double scale = 0;
    for (Index i = 0; i < n; ++i)
        scale = std::max(scale, std::abs(rate[i]));
    for (Index i = 0; i < n; ++i)
        EXPECT_NEAR(assembled[i], rate[i], 1e-12 * scale) << i;
}

// Why the paper's scheme diverges in examples/penetrating_flaw.toml under implicit steps
// (docs/developer.md): beside a flaw (a cut line or a slot, dry or water-filled: faces where
// the corrected gradients of the two passes are one-sided) the two-pass operator L of
// dH/dt = L H + b has eigenvalues with a positive real part, modes that backward Euler
// amplifies by 1 / (1 - dt lambda) per step, whatever the step. Without a flaw it has none,
// and Brookshaw's operator, symmetric in its pair weights, has none beside any of them.
TEST(Seepage, PaperSchemeGrowsBesideFlawsBrookshawDoesNot) {
    // 40 x 8 particles, held left and right edges; `aperture` 7.8e-6 m gives the flaws' damaged
    // rows kappa_d = rho_w g b0^2 / (12 eta) = 5e-5 m/s, 50 times the rock's (the example: 35
    // times), 0 makes them less permeable than the rock.
    const auto sample = [](SeepageScheme s, const std::string &flaw, const std::string &aperture) {
        const std::string extra =
            "aperture = " + aperture +
            "\nviscosity = 1e-3\ndamage_thresholds = [0, 0.5]\n"
            "[[hydraulics.boundaries]]\nwhere = { edge = \"left\" }\npressure = \"9.5 MPa\"\n"
            "[[hydraulics.boundaries]]\nwhere = { edge = \"right\" }\npressure = \"4.5 MPa\"\n";
        return build_seepage_sample<2>(
            scenario_from(with_scheme(box_scenario(40, 8, 0, extra), s) + flaw));
    };
    // The largest real part of L's eigenvalues in units of kappa / (S dx^2) (dx = 1 m).
    const auto growth = [&](SeepageScheme s, const std::string &flaw,
                            const std::string &aperture = "7.8e-6") {
        const auto m = sample(s, flaw, aperture);
        const Eigen::MatrixXd l = Eigen::MatrixXd(assemble_operator(*m->seepage).matrix);
        const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(l, false).eigenvalues();
        double rate = 0.0;
        for (Eigen::Index k = 0; k < ev.size(); ++k)
            rate = std::max(rate, ev[k].real());
        return rate / (1e-6 / 1e-5);
    };
    const std::string at = "[[flaws]]\ncenter = [20, 4]\n";
    const std::vector<std::pair<std::string, std::string>> flaws = {
        {"full-length cut", at + "length = 40\nwidth = 0\n"},
        {"10 m cut", at + "length = 10\nwidth = 0\n"},
        {"dry slot", at + "length = 10\nwidth = 2\n"},
        {"water-filled slot", at + "length = 10\nwidth = 2\nwater_pressure = \"1 MPa\"\n"}};
    for (const auto &[name, flaw] : flaws) {
        const double paper = growth(SeepageScheme::Paper, flaw);
        const double brookshaw = growth(SeepageScheme::Brookshaw, flaw);
        std::printf("largest Re(lambda) S dx^2 / kappa beside a %s: paper %.3g, Brookshaw %.3g\n",
                    name.c_str(), paper, brookshaw);
        EXPECT_GT(paper, 1e-4) << name;
        EXPECT_LE(brookshaw, 1e-9) << name;
    }
    const double tight = growth(SeepageScheme::Paper, flaws[0].second, "0");
    const double plain = growth(SeepageScheme::Paper, "");
    std::printf("paper: %.3g beside the full-length cut with aperture 0, %.3g without a flaw\n",
                tight, plain);
    EXPECT_GT(tight, 1e-4);
    EXPECT_LE(plain, 1e-9);
}

// A closed box (mirror walls everywhere) stores every drop: sum_i S_i V_i H_i is constant.
TEST_P(BothSchemes, ClosedBoxConservesStoredWater) {
    auto sc = scenario_from(with_scheme(box_scenario(16, 12), GetParam()));
    auto m = build_seepage_sample<2>(sc);
    SeepageStepper<2> run(sc, *m);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0, 50);
    for (Index i = 0; i < m->particles.owned; ++i)
        run.head()[i] = u(rng);
    auto total = [&] {
        double s = 0;
        for (Index i = 0; i < m->particles.owned; ++i)
            s += run.head()[i];
        return s;
    };
    const double before = total();
    for (int k = 0; k < 500; ++k)
        run.step(1e30);
    EXPECT_NEAR(total(), before, 1e-10 * before);
}

INSTANTIATE_TEST_SUITE_P(Seepage, BothSchemes,
                         ::testing::Values(SeepageScheme::Paper, SeepageScheme::Brookshaw),
                         [](const auto &info) { return std::string(scheme_text(info.param)); });

// Guide: the two-pass operator is blind to the checkerboard (and to the (pi, 0) stripes):
// away from the walls it leaves such a field unchanged, while Brookshaw's damps it.
TEST(Seepage, PaperSchemeIsBlindToTheCheckerboardBrookshawIsNot) {
    for (auto scheme : {SeepageScheme::Paper, SeepageScheme::Brookshaw}) {
        auto m = build_seepage_sample<2>(scenario_from(with_scheme(box_scenario(24, 24), scheme)));
        const auto &p = m->particles;
        std::vector<double> head(p.size()), rate(p.owned);
        for (Index i = 0; i < p.owned; ++i)
            head[i] = (p.cell[i][0] + p.cell[i][1]) % 2 ? 1.0 : -1.0;
        std::vector<Vec<2>> darcy(p.size());
        m->seepage->head_rate(head, darcy, rate);
        double interior_max = 0;
        for (Index i = 0; i < p.owned; ++i) {
            const auto &x = p.position[i];
            if (x.x() > 7 && x.x() < 17 && x.y() > 7 && x.y() < 17)
                interior_max = std::max(interior_max, std::abs(rate[i]));
        }
        const double scale = 1e-6 / 1e-5; // kappa / (S dx^2)
        if (scheme == SeepageScheme::Paper)
            EXPECT_LT(interior_max, 1e-12 * scale);
        else
            EXPECT_GT(interior_max, 1.0 * scale);
    }
}

// The power-iteration stable step against an independent Fourier analysis of the two-pass
// operator on the infinite lattice: lambda_max = (kappa/S) max_xi |sum_j V B g_j sin(xi.r_j)|^2.
TEST(Seepage, StableStepAgreesWithFourierAnalysisAndTheGuide) {
    auto sc = scenario_from(with_scheme(box_scenario(40, 40), SeepageScheme::Paper));
    auto m = build_seepage_sample<2>(sc);
    const auto step = explicit_stable_step(*m->seepage, 400);

    const CubicSpline<2> w(3.015);
    std::vector<Vec<2>> offsets;
    for (int a = -3; a <= 3; ++a)
        for (int b = -3; b <= 3; ++b)
            if ((a || b) && a * a + b * b <= 3.015 * 3.015)
                offsets.emplace_back(a, b);
    Mat<2> mm = Mat<2>::Zero();
    for (const auto &r : offsets)
        mm += (-w.derivative(r.norm()) / r.norm() * r) * r.transpose();
    const Mat<2> b = mm.inverse();
    double smax = 0;
    for (int p = 0; p <= 200; ++p)
        for (int q = 0; q <= 200; ++q) {
            const Vec<2> xi(M_PI * p / 200, M_PI * q / 200);
            Vec<2> s = Vec<2>::Zero();
            for (const auto &r : offsets)
                s += b * (-w.derivative(r.norm()) / r.norm() * r) * std::sin(xi.dot(r));
            smax = std::max(smax, s.squaredNorm());
        }
    const double lambda_fourier = 1e-6 / 1e-5 * smax;
    EXPECT_NEAR(step.lambda_max, lambda_fourier, 0.03 * lambda_fourier);
    // Guide: about 4 dx^2 S / kappa for the two-pass scheme.
    EXPECT_NEAR(step.dt / (1e-5 / 1e-6), 4.0, 0.2);
}

namespace {

// The paper scheme's rates from a plain gather over every particle's links (Eq 4 as written
// in seepage_model.hpp), for comparison with the model's stencil sweeps.
template <int Dim>
std::vector<double> gathered_rates(const SeepageSample<Dim> &m, std::vector<double> head) {
    const auto &p = m.particles;
    const auto &L = m.links;
    const auto &kappa = m.seepage->permeability();
    const auto &s = *m.seepage;
    std::vector<Vec<Dim>> darcy(p.size(), Vec<Dim>::Zero());
    std::vector<double> rate(p.owned), scratch(p.owned);
    std::vector<Vec<Dim>> unused(p.size());
    s.head_rate(head, unused, scratch); // refreshes the ghost heads in `head`
    for (Index i = 0; i < p.owned; ++i) {
        Vec<Dim> v = Vec<Dim>::Zero();
        for (LinkIndex k = L.offset[i]; k < L.offset[i + 1]; ++k) {
            const Index j = L.partner[k];
            const double kappa_ij = 0.5 * (kappa[i] + kappa[j]);
            v += kappa_ij * p.volume[j] * (head[i] - head[j]) * L.grad(i, k);
        }
        darcy[i] = v;
    }
    update_ghost_vectors(p, std::span<Vec<Dim>>(darcy));
    for (Index i = 0; i < p.owned; ++i) {
        double sum = 0.0;
        for (LinkIndex k = L.offset[i]; k < L.offset[i + 1]; ++k) {
            const Index j = L.partner[k];
            sum += p.volume[j] * (darcy[i] - darcy[j]).dot(L.grad(i, k));
        }
        rate[i] = s.fixed()[i] ? 0.0 : sum / s.storage()[i];
    }
    return rate;
}

template <int Dim> void expect_stencil_matches_gather(const std::string &text) {
    auto m = build_seepage_sample<Dim>(scenario_from(text));
    const Index n = m->particles.owned;
    const auto &st = m->seepage->stencil();
    // The runs must carry most particles, and the gather the rest, for the test to see both.
    EXPECT_GT(st.on_stencil(), n / 5);
    EXPECT_GT(static_cast<Index>(st.others.size()), n / 20);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.5, 1.5);
    std::vector<double> kappa(n), head(m->particles.size());
    for (Index i = 0; i < n; ++i) {
        kappa[i] = 1e-6 * u(rng);
        head[i] = 100.0 * u(rng);
    }
    m->seepage->set_permeability(kappa);
    std::vector<Vec<Dim>> darcy(m->particles.size());
    std::vector<double> rate(n);
    auto h = head;
    m->seepage->head_rate(h, darcy, rate);
    const auto expected = gathered_rates(*m, head);
    Index differ = 0;
    for (Index i = 0; i < n; ++i)
        differ += rate[i] != expected[i]; // bit for bit
    EXPECT_EQ(differ, 0);
}

std::string off_binary_spacing(std::string text, const std::string &box) {
    text.replace(text.find("spacing = 1.0"), 13, "spacing = 0.37");
    const auto at = text.find("box = ");
    text.replace(at, text.find('\n', at) - at, "box = " + box);
    return with_scheme(text, SeepageScheme::Paper);
}

} // namespace

// The sweeps along the stencil's runs (link_stencil.hpp) add the same terms in the same order
// as the link-by-link gather, so they give the same bits: on a lattice at a spacing with no
// exact binary form (the gradients shared to round-off), around an empty slot, with a held
// edge, mirror ghosts and random permeabilities and heads.
TEST(Seepage, StencilRunsGiveTheGatherBitForBit) {
    const std::string bc = "[[hydraulics.boundaries]]\nwhere = { edge = \"left\" }\n"
                           "pressure = 1e5\n";
    expect_stencil_matches_gather<2>(
        off_binary_spacing(box_scenario(10, 10, 0, bc), "[[0, 0], [22.2, 14.8]]") +
        "[[flaws]]\ncenter = [11, 7]\nlength = 4\nwidth = 1\nangle = \"30 deg\"\n");
    expect_stencil_matches_gather<3>(
        off_binary_spacing(box_scenario(4, 4, 4, bc), "[[0, 0, 0], [5.92, 5.92, 5.92]]"));
}
