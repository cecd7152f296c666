#pragma once
// What a run is made of once assembled: the stages, the field store, the schedule and the
// stepper, with the few facts the Simulation's readers need (which particles are output
// rows, their positions and links). One assembly for solid and coupled runs
// (sim/solid_run.cpp), one for seepage runs (sim/driver.cpp).
#include "ehm/core/field_store.hpp"
#include "ehm/sim/simulation.hpp"
#include "ehm/time/schedule.hpp"
#include "ehm/time/stepper.hpp"

#include <chrono>
#include <memory>
#include <vector>

namespace ehm {

// The stepper's options for a run of `sc` into options.out: its `kind` ("seepage", "solid",
// "coupled"), its owned `particles`, and the setup time since `built_from` (the start of its
// assembly).
StepperOptions stepper_options(const Scenario &sc, const RunOptions &options, std::string kind,
                               Index particles, std::chrono::steady_clock::time_point built_from);

struct RunAssembly {
    virtual ~RunAssembly() = default;
    // The stepper's last output, then what the run writes after it (the stress-strain plot).
    virtual nlohmann::json finish() { return stepper->finish(); }
    [[nodiscard]] virtual ParticleValues positions(bool reference) const = 0;
    [[nodiscard]] virtual LinkPairs links() const = 0;

    FieldStore store;
    std::unique_ptr<Schedule> schedule;
    std::unique_ptr<Stepper> stepper;
    std::vector<Index> rows; // the particle of each output row
};

// Positions of the rows as three components (z = 0 in 2D).
template <int Dim, class Position>
ParticleValues row_positions(const std::vector<Index> &rows, Position &&x) {
    ParticleValues p{"position_m", 3, {}};
    fill_vectors<Dim>(p.values, static_cast<Index>(rows.size()),
                      [&](Index r) { return Vec<Dim>(x(rows[r])); });
    return p;
}

// The links among the rows of a CSR link list, each pair once.
template <class Links>
LinkPairs row_links(const std::vector<Index> &rows, Index owned, const Links &links) {
    std::vector<std::int64_t> row_of(static_cast<std::size_t>(owned), -1);
    for (std::size_t r = 0; r < rows.size(); ++r)
        row_of[rows[r]] = static_cast<std::int64_t>(r);
    LinkPairs out;
    for (Index i = 0; i < owned; ++i)
        for (auto k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const Index j = links.partner[k];
            if (j >= owned || j <= i || row_of[i] < 0 || row_of[j] < 0)
                continue; // a ghost, the pair's other direction, or a platen
            out.first.push_back(row_of[i]);
            out.second.push_back(row_of[j]);
            out.factor.push_back(links.factor[k]);
        }
    return out;
}

template <int Dim>
std::unique_ptr<RunAssembly> assemble_solid_run(const Scenario &sc, const RunOptions &options);
template <int Dim>
std::unique_ptr<RunAssembly> assemble_seepage_run(const Scenario &sc, const RunOptions &options);

} // namespace ehm
