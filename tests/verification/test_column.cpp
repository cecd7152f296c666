// One-dimensional transient seepage in a column held at H1 on the left edge and 0 on the
// right, against Fourier-series solutions, D = kappa / S:
//  - dry start (H = 0):  H = H1 (1 - x/L) - sum_n 2 H1 / (n pi) sin(n pi x / L) exp(-(n pi / L)^2 D
//  t)
//  - smooth start (H = H1 (1 - x/L) + A sin(pi x / L)):  the sine decays as exp(-(pi / L)^2 D t).
// The dry start's jump at the held edge excites the lattice's odd-even modes, which the
// paper's two-pass operator never damps (guide); the smooth start does not.
#include "ehm/setup/seepage_setup.hpp"
#include "ehm/sim/seepage_stepper.hpp"
#include "column_scenario.hpp"
#include "run_helpers.hpp"
#include "scenario_text.hpp"

#include <cmath>
#include <filesystem>
#include <gtest/gtest.h>

using namespace ehm;

namespace {

constexpr double length = ehm::testing::column_length, kappa = ehm::testing::column_kappa,
                 storage = ehm::testing::column_storage, t_end = ehm::testing::column_end,
                 head_left = 100.0;

constexpr double smooth_amplitude = 30.0;

double exact_head(double x, double t, bool smooth) {
    const double diffusivity = kappa / storage;
    if (smooth)
        return head_left * (1 - x / length) +
               smooth_amplitude * std::sin(M_PI * x / length) *
                   std::exp(-M_PI * M_PI * diffusivity * t / (length * length));
    double h = head_left * (1 - x / length);
    for (int n = 1; n < 2000; ++n) {
        const double a = n * M_PI / length;
        const double term =
            2 * head_left / (n * M_PI) * std::sin(a * x) * std::exp(-a * a * diffusivity * t);
        h -= term;
        if (std::abs(term) < 1e-16)
            break;
    }
    return h;
}

std::string column(int cells, const std::string &scheme, const std::string &integration,
                   int dimension) {
    return ehm::testing::column_scenario(cells, scheme, integration, dimension,
                                         head_left * water_unit_weight);
}

template <int Dim>
double column_error(int cells, const std::string &scheme, const std::string &integration,
                    bool smooth = false) {
    const auto sc = ehm::testing::scenario_from(column(cells, scheme, integration, Dim));
    auto m = build_seepage_sample<Dim>(sc);
    if (smooth)
        for (Index i = 0; i < m->particles.owned; ++i)
            m->initial_head[i] = exact_head(m->particles.position[i].x(), 0, true);
    SeepageStepper<Dim> run(sc, *m);
    if (integration == "steady")
        run.solve_steady();
    else
        while (run.time() < t_end)
            run.step(t_end);
    const double t = integration == "steady" ? 1e30 : t_end;
    double err = 0;
    for (Index i = 0; i < m->particles.owned; ++i)
        err = std::max(
            err, std::abs(run.head()[i] - exact_head(m->particles.position[i].x(), t, smooth)));
    return err / head_left;
}

class ColumnScheme : public ::testing::TestWithParam<std::string> {};

} // namespace

TEST_P(ColumnScheme, SmoothStartConvergesAtSecondOrder) {
    const double e20 = column_error<2>(20, GetParam(), "explicit", true);
    const double e40 = column_error<2>(40, GetParam(), "explicit", true);
    const double e80 = column_error<2>(80, GetParam(), "explicit", true);
    const double order = std::log2(e40 / e80);
    std::printf("column %s smooth start: max error %.3e %.3e %.3e (of H1), order %.2f\n",
                GetParam().c_str(), e20, e40, e80, order);
    EXPECT_LT(e80, 1e-3);
    EXPECT_GT(order, 1.8);
}

TEST_P(ColumnScheme, ImplicitAgreesWithExplicitAndTheSeries) {
    const double ee = column_error<2>(40, GetParam(), "explicit", true);
    const double ei = column_error<2>(40, GetParam(), "implicit", true);
    std::printf("column %s smooth start, 40 cells: explicit %.3e, implicit %.3e\n",
                GetParam().c_str(), ee, ei);
    EXPECT_LT(ei, 2.0 * ee + 1e-4);
}

TEST_P(ColumnScheme, ThreeDimensionalColumnMatchesTheSeries) {
    const double e2 = column_error<2>(20, GetParam(), "explicit", true);
    const double e3 = column_error<3>(20, GetParam(), "explicit", true);
    std::printf("column %s smooth start, 20 cells: 2D %.3e, 3D %.3e\n", GetParam().c_str(), e2, e3);
    EXPECT_LT(e3, 1.5 * e2 + 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Column, ColumnScheme, ::testing::Values("paper", "brookshaw"));

TEST(Column, DryStartConvergesWithBrookshaw) {
    const double e20 = column_error<2>(20, "brookshaw", "explicit");
    const double e40 = column_error<2>(40, "brookshaw", "explicit");
    const double e80 = column_error<2>(80, "brookshaw", "explicit");
    std::printf("column brookshaw dry start: max error %.3e %.3e %.3e, order %.2f\n", e20, e40, e80,
                std::log2(e40 / e80));
    EXPECT_LT(e80, 2e-3);
    EXPECT_GT(std::log2(e40 / e80), 1.5);
}

// Characterises, not excuses: the paper scheme's error after a dry start is dominated by the
// odd-even mode the start excites, and does not fall below a few percent under refinement.
TEST(Column, DryStartLeavesOddEvenErrorInThePaperScheme) {
    const double e20 = column_error<2>(20, "paper", "explicit");
    const double e80 = column_error<2>(80, "paper", "explicit");
    std::printf("column paper dry start: max error %.3e at 20 cells, %.3e at 80 cells\n", e20, e80);
    EXPECT_GT(e80, 0.01);
}

TEST(Column, SteadyBrookshawIsTheLinearProfile) {
    EXPECT_LT(column_error<2>(20, "brookshaw", "steady"), 1e-8);
}

// The steady run end to end: its result and its initial state both carry t = 0 and step 0, and
// the `steady` marker tells them apart in lines/*.csv (last column), history.csv and
// fields.pvd (name="steady"), and the initial state's frame file is its own.
TEST(Column, SteadyRunMarksItsResult) {
    auto text = column(20, "brookshaw", "steady", 2);
    text += "[output]\nimages = false\n"
            "lines = [{ name = \"axis\", from = [0.025, 0.075], to = [0.975, 0.075], points = 5 }]\n";
    auto sc = ehm::testing::scenario_from(text);
    sc.name = "column-steady";
    const auto out = ehm::testing::run_quietly(sc);
    const auto line = out / "lines" / "axis.csv";
    const auto steady = ehm::testing::csv_column(line, "steady");
    const auto head = ehm::testing::csv_column(line, "head_m");
    const auto x = ehm::testing::csv_column(line, "x_m");
    ASSERT_EQ(steady.size(), 10u); // two frames of 5 points
    const auto csv = ehm::testing::slurp(line);
    const auto header = csv.substr(0, csv.find('\n'));
    EXPECT_TRUE(header.ends_with(",steady")) << header;
    for (std::size_t k = 0; k < steady.size(); ++k) {
        const bool result = k >= 5;
        EXPECT_EQ(steady[k], result ? 1.0 : 0.0) << k;
        // The result is the linear profile; the initial state is dry (beyond the kernel's
        // reach of the held edge's mirror ghosts).
        if (result)
            EXPECT_NEAR(head[k], head_left * (1 - x[k] / length), 1e-3 * head_left) << k;
        else if (k % 5 != 0 && k % 5 != 4)
            EXPECT_EQ(head[k], 0.0) << k;
    }
    const auto rows = ehm::testing::csv_column(out / "history.csv", "steady");
    EXPECT_EQ(rows, (std::vector<double>{0.0, 1.0}));
    const auto pvd = ehm::testing::slurp(out / "fields.pvd");
    const auto named = pvd.find("name=\"steady\"");
    ASSERT_NE(named, std::string::npos) << pvd;
    EXPECT_EQ(pvd.find("name=\"steady\"", named + 1), std::string::npos) << pvd; // once
    EXPECT_LT(pvd.rfind("<DataSet", named), named); // on the second DataSet, the result
    EXPECT_NE(pvd.find("<DataSet"), pvd.rfind("<DataSet", named));
    // The result keeps the step's file name; the initial state has its own.
    EXPECT_NE(pvd.find("file=\"fields/frame_000000_initial.vtu\""), std::string::npos) << pvd;
    EXPECT_NE(pvd.find("file=\"fields/frame_000000.vtu\" name=\"steady\""), std::string::npos)
        << pvd;
    EXPECT_TRUE(std::filesystem::exists(out / "fields" / "frame_000000_initial.vtu"));
    std::filesystem::remove_all(out);
}
