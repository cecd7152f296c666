#pragma once
// lines/<name>.csv of a seepage run: at each frame, the pressure, head, Darcy velocity, damage
// and permeability sampled along each output line (line_sampler.hpp), read from the store's
// frame fields by name; a steady run adds a last column `steady` (0: the initial state, 1: the
// steady result, both at t = 0). The logs are kept in checkpoints.
#include "ehm/config/scenario.hpp"
#include "ehm/io/csv_log.hpp"
#include "ehm/sim/line_sampler.hpp"
#include "ehm/time/stage.hpp"

namespace ehm {

template <int Dim> class LineOutput final : public Stage {
public:
    LineOutput(const Scenario &sc, const Particles<Dim> &particles, FieldStore &store,
               const std::filesystem::path &out);
    void register_fields(Registry &registry) override;
    void frame(long step, double time) override;

private:
    FieldStore &store_;
    bool steady_; // seepage.integration = "steady": the `steady` column
    std::vector<std::string> names_;
    std::vector<LineSampler<Dim>> samplers_;
    std::vector<CsvLog> logs_;
};

} // namespace ehm
