// Results do not depend on the thread count: every loop is in gather form and every
// reduction that reaches a result is serial.
#include "ehm/sim/model_setup.hpp"
#include "ehm/sim/seepage_run.hpp"
#include "scenario_text.hpp"

#include <gtest/gtest.h>
#include <omp.h>

using namespace ehm;

namespace {
std::vector<double> run_with(int threads, const std::string& integration) {
    omp_set_num_threads(threads);
    const auto sc = ehm::testing::scenario_from(ehm::testing::box_scenario(40, 30, 0,
        "[[hydraulics.boundaries]]\nwhere = { edge = \"left\" }\npressure = \"2 MPa\"\n") +
        "[[flaws]]\ncenter = [20, 15]\nlength = 12\nangle = \"30 deg\"\n"
        "[[flaws]]\ncenter = [30, 10]\nlength = 6\nwidth = 2\nwater_pressure = \"1 MPa\"\n"
        "[seepage]\nintegration = \"" + integration + "\"\n" +
        (integration == std::string("implicit") ? "dt = 0.5\n" : ""));
    auto m = build_model<2>(sc);
    SeepageRun<2> run(sc, *m);
    for (int k = 0; k < 40; ++k) run.step(1e30);
    const auto h = run.head();
    std::vector<double> out(h.begin(), h.begin() + m->particles.owned);
    const auto d = run.darcy();
    for (Index i = 0; i < m->particles.owned; ++i) out.push_back(d[i].x()), out.push_back(d[i].y());
    return out;
}
} // namespace

TEST(Threads, ExplicitAndImplicitResultsAreBitIdenticalOnOneAndTwoThreads) {
    for (const char* integration : {"explicit", "implicit"}) {
        const auto one = run_with(1, integration);
        const auto two = run_with(2, integration);
        ASSERT_EQ(one.size(), two.size());
        for (std::size_t k = 0; k < one.size(); ++k) ASSERT_EQ(one[k], two[k]) << integration << " entry " << k;
    }
}
