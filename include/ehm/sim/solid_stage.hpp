#pragma once
// The skeleton's stage in a solid or coupled run: the TLSPH velocity-Verlet step split into
// the stepper's phases (platen ramp, first kick and drift, second kick), the external work of
// the prescribed motion and the loads, the nominal stress-strain curve of the platens, the
// guard (finite state, bounded displacements, kinetic energy below 1000 times the work of
// every load put in), the kept state, the frame fields and maps of the skeleton, and its summary.
#include "ehm/parallel/halo.hpp"
#include "ehm/setup/solid_setup.hpp"
#include "ehm/sim/frame_writer.hpp"
#include "ehm/time/stage.hpp"

#include <optional>
#include <utility>

namespace ehm {

// Nominal stress-strain curve analysis (docs/model.md): the peak, the elastic modulus as the
// least-squares slope of the loading branch's points (up to the peak) whose stress lies
// between 20 % and 50 % of the peak, and the residual stress as the mean of the last tenth of
// the points after the peak (none when the peak is the last point).
struct CurveSummary {
    double peak_stress = 0.0, peak_strain = 0.0, modulus = 0.0;
    std::optional<double> residual_stress;
};
CurveSummary summarise_curve(const std::vector<double> &strain, const std::vector<double> &stress);

// The mechanical step and the stable step: mechanics.dt if given (InputError above the stable
// step), else half of it. With coupling.biot_source the stable step is that of the undrained
// skeleton (the pore water stiffens it).
template <int Dim>
std::pair<double, double> mechanical_step(const Scenario &sc, const SolidModel<Dim> &solid);

template <int Dim> class SolidStage final : public Stage {
public:
    SolidStage(const Scenario &sc, SolidSetup<Dim> &setup, FieldStore &store, double dt,
               double stable);

    [[nodiscard]] double stable_step() const override { return stable_; }
    void register_fields(Registry &registry) override;
    void start() override;
    void restored() override;
    void begin_step(StepWindow &w) override;
    void drift(StepWindow &w) override;
    void kick(StepWindow &w) override;
    void links_changed(const StepWindow &w, const LinkBreaks &breaks) override;
    void guard(GuardFailure &failure) const override;
    void collect() override;
    void history(long step, double time) override;
    void summary(nlohmann::json &j) const override;
    void add_maps(FrameWriter<Dim> &writer) const;

    // Compression positive: the platens' mean force per width, and the change of their
    // separation over the sample's height.
    [[nodiscard]] std::pair<double, double> nominal() const; // strain, stress
    // The same between outputs: in a distributed run the platens' forces and positions are
    // gathered first (every rank calls it in the same step).
    [[nodiscard]] std::pair<double, double> nominal_now();
    // A distributed run (halo.hpp): the skeleton steps this rank's particles
    // (SolidModel::distribute); collect() gives every rank the whole state.
    void distribute(Distribution &distribution);
    // The work of the platens and the loads so far (the sum of every particle's).
    [[nodiscard]] double external_work() const;
    [[nodiscard]] const std::vector<double> &curve_strain() const { return curve_strain_; }
    [[nodiscard]] const std::vector<double> &curve_stress() const { return curve_stress_; }
    [[nodiscard]] bool has_platens() const { return !top_.empty(); }

private:
    void register_frame_fields(FieldStore &store);
    void effective_stress(std::vector<double> &values) const;
    void total_stress(std::vector<double> &values);
    [[nodiscard]] double mean_up(const std::vector<Index> &set) const;

    const Scenario &sc_;
    SolidSetup<Dim> &setup_;
    SolidModel<Dim> &solid_;
    FieldStore &store_;
    double dt_, stable_;
    std::vector<Index> top_, bottom_; // platen particles
    double width_ = 1.0;              // sample width (2D, per unit thickness) or area (3D)
    double separation0_ = 0.0, height_ = 0.0;
    double kinetic0_ = 0.0;
    // Per particle: the work of the platens and the loads so far, and the step's power at its
    // start (summed per particle, so that the sum does not depend on the rank count).
    std::vector<double> work_, power_before_;
    std::vector<Index> platens_; // top_ and bottom_, ascending
    Distribution *distribution_ = nullptr;
    // The guard's energy floor: the strain energy of a uniform strain floor_strain, eight
    // orders above the round-off of an unloaded sample (about 1e-17) and far below any load's.
    static constexpr double floor_strain = 1e-9;
    double energy_floor_ = 0.0;
    std::vector<double> curve_strain_, curve_stress_;
    double strain_ = 0.0, stress_ = 0.0; // of the history row
    // The gauge (docs/model.md, Nominal curve): the rock rows nearest a quarter and three
    // quarters of the height, away from the compliant rows bonded to the platens.
    std::vector<Index> gauge_low_, gauge_high_;
    double gauge0_ = 0.0, gauge_strain_ = 0.0;
    std::vector<double> curve_gauge_;
    [[nodiscard]] double gauge_strain() const;
};

} // namespace ehm
