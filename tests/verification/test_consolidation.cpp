// Terzaghi's one-dimensional consolidation (examples/consolidation.toml) against the series
// solution: the full Biot coupling (coupling.biot_source), an edge traction and a drained edge.
#include "ehm/sim/edge_tractions.hpp"
#include "ehm/coupling/hydro_coupling.hpp"
#include "ehm/sim/solid_stage.hpp"
#include "run_helpers.hpp"

#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <gtest/gtest.h>

using namespace ehm;

namespace {

// The 1D quasi-static Biot column of height H on an impermeable rigid base (z = 0), drained
// at its top (z = H), loaded there by a total stress q(t) = q_f r(t), r = (1 - cos(pi t /
// t_r)) / 2 until t_r. Equilibrium gives the strain e = (alpha p - q) / M (M the constrained
// modulus), and the storage equation S_p dp/dt + alpha de/dt = (kappa / rho_w g) p'' becomes
//     dp/dt = c_v p'' + B dq/dt,  c_v = kappa / (rho_w g (S_p + alpha^2 / M)),
//     B = (alpha / M) / (S_p + alpha^2 / M)   (S_p = S / rho_w g),
// with p'(0) = 0, p(H) = 0, p = 0 at t = 0. In the modes cos(l_m z), l_m = (2m + 1) pi / (2 H):
// p = sum_m a_m(t) cos(l_m z), da_m/dt = -c_v l_m^2 a_m + B c_m dq/dt, c_m = 4 (-1)^m / ((2m + 1)
// pi), so a_m(t) = B c_m int_0^t q'(tau) exp(-k_m (t - tau)) dtau (Duhamel; closed form for the
// sine-shaped q'). Settlement s = int_0^H -e dz = (q H - alpha sum_m a_m (-1)^m / l_m) / M.
struct Terzaghi {
    double height, modulus, biot, storage_p, permeability, load, ramp;

    [[nodiscard]] double cv() const {
        return permeability / (water_unit_weight * (storage_p + biot * biot / modulus));
    }
    [[nodiscard]] double b() const {
        return (biot / modulus) / (storage_p + biot * biot / modulus);
    }
    [[nodiscard]] double load_at(double t) const {
        return t >= ramp ? load : load * 0.5 * (1.0 - std::cos(M_PI * t / ramp));
    }
    // int_0^min(t, t_r) (q_f pi / (2 t_r)) sin(w tau) exp(-k (t - tau)) dtau, w = pi / t_r.
    [[nodiscard]] double duhamel(double k, double t) const {
        const double w = M_PI / ramp, end = std::min(t, ramp);
        auto primitive = [&](double tau) { // of sin(w tau) exp(-k (t - tau))
            return std::exp(-k * (t - tau)) * (k * std::sin(w * tau) - w * std::cos(w * tau)) /
                   (k * k + w * w);
        };
        return load * M_PI / (2.0 * ramp) * (primitive(end) - primitive(0.0));
    }
    [[nodiscard]] double mode(int m, double t) const {
        const double l = (2 * m + 1) * M_PI / (2.0 * height);
        const double c = 4.0 * (m % 2 == 0 ? 1.0 : -1.0) / ((2 * m + 1) * M_PI);
        return b() * c * duhamel(cv() * l * l, t);
    }
    [[nodiscard]] double pressure(double z, double t) const {
        double p = 0.0;
        for (int m = 0; m < 400; ++m)
            p += mode(m, t) * std::cos((2 * m + 1) * M_PI * z / (2.0 * height));
        return p;
    }
    [[nodiscard]] double settlement(double t) const {
        double integral = 0.0;
        for (int m = 0; m < 400; ++m) {
            const double l = (2 * m + 1) * M_PI / (2.0 * height);
            integral += mode(m, t) * (m % 2 == 0 ? 1.0 : -1.0) / l;
        }
        return (load_at(t) * height - biot * integral) / modulus;
    }
};

Scenario column(const std::vector<std::string> &sets = {}) {
    return load_scenario(std::string(EHM_SOURCE_DIR) + "/examples/consolidation.toml", sets);
}

// Runs the column to each T = c_v t / H^2 of `times` and compares there: the pore pressure of
// every row (mean of its particles) against the series at the row's centre, as a fraction of
// the undrained pressure p0 = B q, within 3 %, and the settlement of the loaded row against
// s(t), within 3 %.
void compare_with_series(const Scenario &sc, std::initializer_list<double> times) {
    auto setup = build_solid<2>(sc);
    auto &solid = *setup->solid;
    const double dt = mechanical_step(sc, solid).first;
    HydroCoupling<2> coupling(sc, *setup, dt);
    EdgeTractions<2> tractions(sc, *setup);
    const auto &law = solid.parameters().law;
    const Terzaghi ref{
        setup->sample.size()[1],    law.p_wave_modulus(),
        sc.hydraulics.biot_coefficient,         sc.hydraulics.specific_storage / water_unit_weight,
        sc.hydraulics.permeability, sc.tractions.at(0).pressure,
        sc.tractions.at(0).ramp};
    // The edge load adds up to the edge's length (per unit thickness) times the pressure.
    const Vec<2> total = tractions.total_per_pascal(0);
    EXPECT_NEAR(total.y(), -setup->sample.size()[0], 1e-9 * setup->sample.size()[0]);
    EXPECT_EQ(total.x(), 0.0);
    const double t1 = ref.height * ref.height / ref.cv(); // T = 1
    const double p0 = ref.b() * ref.load;
    std::printf("H = %.0f mm, M = %.4g GPa, c_v = %.4g m^2/s, T = 1 at %.4g s (%.0f steps), "
                "p0 = %.4g MPa, seepage %s\n",
                ref.height * 1e3, ref.modulus * 1e-9, ref.cv(), t1, t1 / dt, p0 * 1e-6,
                coupling.run().is_implicit() ? "implicit" : "explicit");
    if (sc.hydraulics.biot_coefficient == 1.0)
        ASSERT_NEAR(p0, 0.5 * ref.load, 1e-3 * ref.load) << "the example's S = rho_w g m_v";

    const auto &parts = setup->particles;
    const int rows = static_cast<int>(std::lround(ref.height / sc.spacing));
    tractions.apply(0.0, solid);
    solid.evaluate_forces();
    long step = 0;
    for (double big_t : times) {
        const long until = std::lround(big_t * t1 / dt);
        for (++step; step <= until; ++step) { // the driver's order with the Biot source
            tractions.apply((step - 0.5) * dt, solid);
            solid.kick_drift(dt);
            coupling.advance_to(step * dt);
            solid.kick(dt);
        }
        --step;
        const double t = step * dt;
        std::vector<double> row_p(rows, 0.0);
        std::vector<int> row_n(rows, 0);
        for (Index i = 0; i < parts.owned; ++i) {
            if (setup->kind[i] != SolidKind::Rock)
                continue;
            const int r = static_cast<int>(std::floor(parts.position[i][1] / sc.spacing));
            row_p[r] += coupling.pressure(i), ++row_n[r];
        }
        double worst = 0.0;
        int worst_row = 0;
        for (int r = 0; r < rows; ++r) {
            const double error =
                std::abs(row_p[r] / row_n[r] - ref.pressure((r + 0.5) * sc.spacing, t)) / p0;
            if (error > worst)
                worst = error, worst_row = r;
        }
        const double s = tractions.displacement(0, solid), s_ref = ref.settlement(t);
        std::printf("T = %.2f: base p %.4f MPa (series %.4f), largest error %.2f %% of p0 at row "
                    "%d; settlement %.5g m (series %.5g, %+.2f %%)\n",
                    big_t, row_p[0] / row_n[0] * 1e-6, ref.pressure(0.5 * sc.spacing, t) * 1e-6,
                    100 * worst, worst_row, s, s_ref, 100 * (s / s_ref - 1));
        EXPECT_LT(worst, 0.03) << "pore pressure at T = " << big_t;
        EXPECT_NEAR(s, s_ref, 0.03 * s_ref) << "settlement at T = " << big_t;
    }
}

} // namespace

// The column of examples/consolidation.toml (40 rows, explicit seepage at the mechanical step)
// up to T = 1.
TEST(Consolidation, PressureAndSettlementFollowTerzaghisSeries) {
    compare_with_series(column(), {0.05, 0.1, 0.2, 0.5, 1.0});
}

// The same with implicit (backward Euler) seepage, a step per mechanical step, to T = 0.2.
TEST(Consolidation, ImplicitSeepageFollowsTheSeriesToo) {
    compare_with_series(column({"seepage.integration=implicit", "mechanics.dt=9e-8 s",
                                "coupling.seepage_dt=9e-8 s"}),
                        {0.05, 0.2});
}

// alpha = 0.8: the coefficient enters the source, the load and the undrained step; p0 = alpha
// m_v q / (alpha^2 m_v + S / rho_w g) = 0.488 q.
TEST(Consolidation, BiotCoefficientBelowOneFollowsTheSeries) {
    compare_with_series(column({"hydraulics.biot_coefficient=0.8"}), {0.05, 0.2});
}

// The command's own run (run_solid: the traction at the middle of each step, the Biot order of
// the coupled step): its history column top_displacement_m follows the series too.
TEST(Consolidation, TheRunsSettlementHistoryFollowsTheSeries) {
    const auto sc = column({"name=consolidation-history", "time.end_time=4e-4 s"}); // T = 0.2
    const auto out = ehm::testing::run_quietly(sc);
    const auto time = ehm::testing::csv_column(out / "history.csv", "time_s");
    const auto settlement = ehm::testing::csv_column(out / "history.csv", "top_displacement_m");
    ASSERT_FALSE(time.empty());
    const double modulus = 12e9, storage_p = sc.hydraulics.specific_storage / water_unit_weight;
    const Terzaghi ref{0.02, modulus, 1.0, storage_p, sc.hydraulics.permeability, 1e6, 5e-5};
    int compared = 0;
    for (std::size_t k = 0; k < time.size(); ++k)
        if (time[k] >= 1e-4) { // T >= 0.05
            EXPECT_NEAR(settlement[k], ref.settlement(time[k]), 0.03 * ref.settlement(time[k]))
                << "t = " << time[k];
            ++compared;
        }
    EXPECT_GT(compared, 100);
}

// Without any dissipation (no damping, no artificial viscosity) and almost no flow, the Biot
// source makes the water a stiff spring on the skeleton: the energy stays bounded by the work
// the traction put in (read before the step, the lagged spring amplified).
TEST(Consolidation, UndampedUndrainedColumnStaysBounded) {
    const auto sc = column({"name=consolidation-undamped", "hydraulics.permeability=1e-14 m/s",
                            "mechanics.damping=0 1/s", "mechanics.artificial_viscosity.alpha=0",
                            "mechanics.artificial_viscosity.beta=0", "time.end_time=4e-4 s"});
    const auto out = ehm::testing::run_quietly(sc);
    const auto kinetic = ehm::testing::csv_column(out / "history.csv", "kinetic_energy_J");
    const auto work = ehm::testing::csv_column(out / "history.csv", "external_work_J");
    ASSERT_GT(kinetic.size(), 1000u);
    double largest = 0.0;
    for (std::size_t k = 0; k < kinetic.size(); ++k)
        largest = std::max(largest, kinetic[k] / std::max(work.back(), 1e-30));
    EXPECT_LT(largest, 1.0) << "kinetic energy above the work put in";
}

// A split run (300 + 300 steps) writes what the whole run writes: the source's reference
// volumes and the edge loads survive the checkpoint.
TEST(Consolidation, ResumesBitIdentically) {
    auto scenario = [](const std::string &name, long steps) {
        return column({"name=" + name, "mechanics.dt=9e-8 s",
                       fmt::format("time.end_time={} s", 9e-8 * double(steps)), "output.every=150",
                       "output.checkpoint.every=1000"});
    };
    const auto whole = ehm::testing::run_quietly(scenario("consolidation-whole", 600));
    const auto split = ehm::testing::run_quietly(scenario("consolidation-split", 300));
    RunOptions opt;
    opt.out = split;
    opt.quiet = true;
    opt.resume = true;
    const auto resumed = run_scenario(scenario("consolidation-split", 600), opt);
    EXPECT_EQ(resumed["resumed_from_step"].get<long>(), 300);
    for (const char *f : {"history.csv", "probes/base.csv", "fields/frame_000600.vtu"})
        EXPECT_TRUE(ehm::testing::slurp(whole / f) == ehm::testing::slurp(split / f)) << f;
}
