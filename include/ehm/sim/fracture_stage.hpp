#pragma once
// Fracture as the stepper's stage: after each step the links whose stress meets a criterion
// break (Eqs 25-27, LinkFracture), each logged in cracks.csv and counted by mode for the
// crack-mode field and map; the crack-initiation analysis per flaw tip (crack_analysis.hpp);
// the breakdown of pressurised flaws (breakdown.hpp); the fracture part of summary.json.
#include "ehm/io/csv_log.hpp"
#include "ehm/parallel/halo.hpp"
#include "ehm/setup/solid_setup.hpp"
#include "ehm/sim/breakdown.hpp"
#include "ehm/sim/crack_analysis.hpp"
#include "ehm/sim/solid_stage.hpp"
#include "ehm/time/stage.hpp"

namespace ehm {

template <int Dim> class FractureStage final : public Stage {
public:
    FractureStage(const Scenario &sc, SolidSetup<Dim> &setup, SolidStage<Dim> &solid_stage,
                  FieldStore &store, const std::filesystem::path &out);

    // A distributed run (halo.hpp): each rank tests its own particles' links, and every rank
    // applies, logs and counts every rank's breaks.
    void distribute(const Distribution &distribution) { distribution_ = &distribution; }

    void register_fields(Registry &registry) override;
    void fracture(StepWindow &w, LinkBreaks &breaks) override;
    void links_changed(const StepWindow &w, const LinkBreaks &breaks) override;
    void frame(long step, double time) override;
    void flush() override { log_.flush(); }
    void summary(nlohmann::json &j) const override;
    [[nodiscard]] const CrackAnalysis<Dim> &cracks() const { return cracks_; }
    [[nodiscard]] const WallBreakdown<Dim> &breakdown() const { return breakdown_; }

private:
    // 0 intact (D < 0.25), else 1 or 2: most of the particle's broken links broke in tension
    // or shear. The threshold keeps the maps to the cracks: a particle next to a straight crack
    // has D of about 0.5, one a horizon away from it a few per cent.
    [[nodiscard]] double crack_mode(Index i) const;
    void write_mode_map(long step, double time) const;
    void gather_breaks(std::vector<Vec<Dim>> &normals, std::vector<double> &touches);

    const Scenario &sc_;
    SolidSetup<Dim> &setup_;
    SolidStage<Dim> &solid_stage_;
    LinkFracture<Dim> &fracture_;
    std::filesystem::path out_;
    CsvLog log_;
    std::vector<std::uint16_t> tension_breaks_, shear_breaks_;
    CrackAnalysis<Dim> cracks_;
    WallBreakdown<Dim> breakdown_;
    std::vector<BreakEvent> events_;   // of this step
    std::vector<Vec<Dim>> midpoints_;  // of this step's events
    double seconds_ = 0.0;
    const Distribution *distribution_ = nullptr;
};

} // namespace ehm
