#pragma once
// The seepage-only run's stage: the seepage stepper (SeepageStepper) of the sample, its frame
// fields (pressure, head, damage, permeability, Darcy velocity, Eq 16 seepage force,
// reservoirs), its maps, its history columns, its guard and its summary.
#include "ehm/setup/seepage_setup.hpp"
#include "ehm/sim/frame_writer.hpp"
#include "ehm/sim/seepage_stepper.hpp"
#include "ehm/time/stage.hpp"

namespace ehm {

const char *scheme_name(SeepageScheme s);

template <int Dim> class SeepageStage final : public Stage {
public:
    SeepageStage(const Scenario &sc, SeepageSample<Dim> &model, SeepageStepper<Dim> &run);

    [[nodiscard]] double stable_step() const override { return run_.stable_dt(); }
    void register_fields(Registry &registry) override;
    void restored() override { run_.restored(); }
    void seepage(StepWindow &w) override;
    void collect() override { run_.collect(); }
    void guard(GuardFailure &failure) const override;
    void history(long step, double time) override;
    void summary(nlohmann::json &j) const override;
    // The maps of the requested fields.
    void add_maps(FrameWriter<Dim> &writer) const;

private:
    void register_frame_fields(FieldStore &store);
    void seepage_force(std::vector<double> &values);

    const Scenario &sc_;
    SeepageSample<Dim> &model_;
    SeepageStepper<Dim> &run_;
    double head_reach_;             // the guard's scale (head_bounds.hpp), m
    bool steady_solved_ = false;    // integration = "steady": the heads are the steady result
    std::vector<Index> near_water_; // rock particles within two spacings of flaw water
    double seepage_force_peak_ = 0.0, seepage_force_max_ = 0.0;
    Vec<Dim> seepage_force_max_at_ = Vec<Dim>::Zero();
    double mean_pressure_ = 0.0, max_pressure_ = 0.0, max_darcy_ = 0.0; // of the history row
};

} // namespace ehm
