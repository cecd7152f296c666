#pragma once
// The seepage time stepper: explicit (forward Euler at a checked stable step), implicit
// (backward Euler, optionally growing steps) or steady (one solve). Steps are shortened to
// land exactly on requested times.
#include "ehm/core/field_store.hpp"
#include "ehm/seepage/implicit_solver.hpp"
#include "ehm/seepage/stable_step.hpp"
#include "ehm/setup/seepage_setup.hpp"

#include <memory>
#include <optional>

namespace ehm {

// "explicit", "implicit" or "steady", as seepage.integration spells it.
const char *integration_name(Integration i);

// InputError where the scenario's seepage cannot run on `ranks` ranks: implicit or steady
// integration needs PETSc (seepage.linear_solver "petsc" or "auto").
void check_distributed_seepage(const Scenario &sc, int ranks);

template <int Dim> class SeepageStepper {
public:
    // Validates the step against the stability limit (InputError at seepage.dt if above).
    SeepageStepper(const Scenario &sc, SeepageSample<Dim> &model);

    // Advances by one step, not past `limit`. Returns the step taken.
    double step(double limit);
    // Solves the steady state (integration = "steady").
    void solve_steady();
    // The model's permeability changed: the implicit operator is assembled again.
    void permeability_changed() {
        if (implicit_)
            implicit_->refresh();
    }
    [[nodiscard]] bool is_implicit() const { return implicit_ != nullptr; }
    // A source added to dH/dt of the free particles in the steps to come (the Biot term of a
    // coupled run, hydro_coupling.hpp); empty = none.
    void set_source(std::span<const double> source) {
        source_.assign(source.begin(), source.end());
    }

    [[nodiscard]] double time() const { return time_; }
    [[nodiscard]] long steps() const { return steps_; }
    [[nodiscard]] std::span<double> head() { return head_; }
    [[nodiscard]] std::span<const double> head() const { return head_; }
    // Darcy velocity of the current head (computed on demand, ghosts included).
    [[nodiscard]] std::span<const Vec<Dim>> darcy();
    // The current head with its ghosts (and in a distributed run its halo) current.
    std::span<const double> fresh_head() {
        model_.seepage->refresh_heads(head_);
        return head_;
    }
    [[nodiscard]] double stable_dt() const { return stable_.dt; }
    [[nodiscard]] double planned_dt() const { return dt_; }
    [[nodiscard]] double smallest_dt() const { return dt_min_used_; }
    [[nodiscard]] double largest_dt() const { return dt_max_used_; }
    [[nodiscard]] long linear_iterations() const { return linear_iterations_; }
    // Everything the next step depends on, kept in checkpoints (docs/reliability.md); after a
    // restore, restored().
    void register_fields(FieldStore &store);
    void restored() { darcy_fresh_ = false; }
    // A distributed run: each rank steps its own particles (SeepageModel::distribute), or
    // with implicit integration PETSc solves each rank's rows (InputError where this build or
    // seepage.linear_solver cannot); collect() gives every rank every particle's head, before
    // an output or a checkpoint reads them (after an implicit step every rank has them).
    void distribute(Distribution &distribution);
    void collect();
    // What solves the implicit systems (the summary's "linear_solver"); empty if explicit.
    [[nodiscard]] std::string linear_solver() const {
        return implicit_ ? implicit_->solver_name() : std::string();
    }

    // Water stored relative to t = 0, sum S_i V_i (H_i - H_i(0)) over owned particles (m^3).
    [[nodiscard]] double stored_water() const;

private:
    void collect_solution();

    const Scenario &sc_;
    SeepageSample<Dim> &model_;
    StableStep stable_;
    double dt_ = 0.0;
    double time_ = 0.0;
    long steps_ = 0;
    double dt_min_used_ = 0.0, dt_max_used_ = 0.0;
    long linear_iterations_ = 0;
    std::vector<double> head_, rate_;
    std::vector<double> source_; // empty or one per owned particle, head per second
    std::vector<Vec<Dim>> darcy_;
    bool darcy_fresh_ = false;
    std::unique_ptr<ImplicitSeepage<Dim>> implicit_;
    Distribution *distribution_ = nullptr;
};

} // namespace ehm
