#pragma once
// probes/<name>.csv of a solid or coupled run: at each frame, the total stress sampled at each
// probe point from the store's "stress_Pa" field, its principal values and, in a coupled run,
// the pore pressure ("pressure_Pa") and the largest effective principal stress (the
// criteria's), s1 + alpha p. The logs are kept in checkpoints.
#include "ehm/config/scenario.hpp"
#include "ehm/io/csv_log.hpp"
#include "ehm/sim/line_sampler.hpp"
#include "ehm/time/stage.hpp"

namespace ehm {

template <int Dim> class ProbeOutput final : public Stage {
public:
    ProbeOutput(const Scenario &sc, const Particles<Dim> &particles, FieldStore &store,
                const std::filesystem::path &out, bool coupled);
    void register_fields(Registry &registry) override;
    void frame(long step, double time) override;

private:
    FieldStore &store_;
    bool coupled_;
    double biot_;
    std::vector<std::string> names_;
    std::vector<LineSampler<Dim>> samplers_;
    std::vector<CsvLog> logs_;
};

} // namespace ehm
