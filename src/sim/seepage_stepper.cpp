#include "ehm/sim/seepage_stepper.hpp"

#include "ehm/parallel/halo.hpp"
#include "ehm/time/ramp.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace ehm {

template <int Dim>
SeepageStepper<Dim>::SeepageStepper(const Scenario &sc, SeepageSample<Dim> &model)
    : sc_(sc), model_(model), head_(model.initial_head), rate_(model.particles.owned, 0.0),
      darcy_(model.particles.size(), Vec<Dim>::Zero()) {
    const auto integration = sc.seepage.integration;
    if (integration == Integration::Explicit) {
        stable_ = explicit_stable_step(*model.seepage);
        if (sc.seepage.dt) {
            if (*sc.seepage.dt > stable_.dt)
                throw InputError(
                    sc.seepage.dt_place,
                    fmt::format("key '{}': {:.4g} s is above the stable step of explicit "
                                "integration, {:.4g} s (scheme \"{}\"); use a smaller dt, leave it "
                                "out, or use integration = \"implicit\"",
                                sc.coupled() ? "coupling.seepage_dt" : "seepage.dt", *sc.seepage.dt,
                                stable_.dt,
                                sc.seepage.scheme == SeepageScheme::Paper ? "paper" : "brookshaw"));
            dt_ = *sc.seepage.dt;
        } else {
            dt_ = 0.9 * stable_.dt;
        }
    } else {
        // Only reported with implicit integration: a rougher estimate will do.
        stable_ = explicit_stable_step(*model.seepage, 30);
        implicit_ = std::make_unique<ImplicitSeepage<Dim>>(*model.seepage, sc.seepage.tolerance);
        if (sc.seepage.linear_solver == LinearSolver::Petsc) {
            if (!built_with_petsc())
                throw InputError(sc.seepage.linear_solver_place,
                                 "key 'seepage.linear_solver': \"petsc\" needs a build with "
                                 "PETSc (Debian's petsc-dev; ehmsph --version names it)");
            implicit_->use_petsc(sc.seepage.preconditioner, nullptr);
        }
        dt_ = sc.seepage.dt.value_or(0.0);
    }
}

template <int Dim> double SeepageStepper<Dim>::step(double limit) {
    double dt = std::min(dt_, limit - time_);
    // Do not leave a sliver of a step before the limit.
    if (limit - time_ - dt < 1e-6 * dt_)
        dt = limit - time_;
    // Ramped flaw pressures: the held heads at the end of the step (backward Euler reads them;
    // forward Euler keeps held heads out of the rates and takes them after the update).
    const double end = time_ + dt;
    for (const auto &r : model_.ramped)
        model_.seepage->hold(r.particle, r.head * cosine_ramp(end, r.ramp));
    if (implicit_) {
        const auto report = implicit_->step(head_, dt, source_);
        linear_iterations_ += report.iterations;
        collect_solution();
        if (dt >= 0.999 * dt_) {
            dt_ *= sc_.seepage.dt_growth;
            if (sc_.seepage.dt_max)
                dt_ = std::min(dt_, *sc_.seepage.dt_max);
        }
    } else {
        model_.seepage->head_rate(head_, darcy_, rate_);
        const auto &fixed = model_.seepage->fixed();
        const bool sourced = !source_.empty();
        const auto update = [&](Index i) {
            head_[i] += dt * (rate_[i] + (sourced && !fixed[i] ? source_[i] : 0.0));
        };
        if (distribution_) { // this rank's particles (their rates are the only ones computed)
            const auto mine = distribution_->plan().mine();
            const auto n = static_cast<std::ptrdiff_t>(mine.size());
#pragma omp parallel for schedule(static)
            for (std::ptrdiff_t t = 0; t < n; ++t)
                update(mine[t]);
        } else {
            const Index n = model_.particles.owned;
#pragma omp parallel for schedule(static)
            for (Index i = 0; i < n; ++i)
                update(i);
        }
        for (const auto &r : model_.ramped)
            head_[r.particle] = model_.seepage->fixed_head()[r.particle];
    }
    darcy_fresh_ = false;
    dt_min_used_ = steps_ == 0 ? dt : std::min(dt_min_used_, dt);
    dt_max_used_ = std::max(dt_max_used_, dt);
    time_ = (limit - time_ - dt == 0.0) ? limit : time_ + dt;
    ++steps_;
    return dt;
}

const char *integration_name(Integration i) {
    return i == Integration::Explicit   ? "explicit"
           : i == Integration::Implicit ? "implicit"
                                        : "steady";
}

void check_distributed_seepage(const Scenario &sc, int ranks) {
    if (sc.seepage.integration == Integration::Explicit)
        return;
    if (sc.seepage.linear_solver == LinearSolver::Builtin)
        throw InputError(sc.seepage.linear_solver_place,
                         fmt::format("key 'seepage.linear_solver': \"builtin\" runs on one "
                                     "rank; under mpirun ({} ranks) use \"petsc\" or \"auto\"",
                                     ranks));
    if (!built_with_petsc())
        throw InputError(sc.seepage.integration_place,
                         fmt::format("key 'seepage.integration': \"{}\" under mpirun ({} ranks) "
                                     "needs a build with PETSc (Debian's petsc-dev; ehmsph "
                                     "--version names it); use \"explicit\" or one rank",
                                     integration_name(sc.seepage.integration), ranks));
}

template <int Dim> void SeepageStepper<Dim>::distribute(Distribution &distribution) {
    if (implicit_) {
        check_distributed_seepage(sc_, distribution.comm().size());
        implicit_->use_petsc(sc_.seepage.preconditioner, &distribution);
    }
    distribution_ = &distribution;
    model_.seepage->distribute(distribution);
}

template <int Dim> void SeepageStepper<Dim>::collect_solution() {
    // PETSc left each rank its own rows: every rank gets every head, so that the next solve's
    // guess, the coupling and the outputs read the same state on every rank.
    if (distribution_ && implicit_)
        distribution_->gather(std::span<double>(head_).first(model_.particles.owned), 1);
}

template <int Dim> void SeepageStepper<Dim>::collect() {
    if (!distribution_)
        return;
    distribution_->gather(std::span<double>(head_).first(model_.particles.owned), 1);
    darcy_fresh_ = false;
}

template <int Dim> void SeepageStepper<Dim>::solve_steady() {
    const auto report = implicit_->steady(head_);
    linear_iterations_ += report.iterations;
    collect_solution();
    darcy_fresh_ = false;
}

template <int Dim> std::span<const Vec<Dim>> SeepageStepper<Dim>::darcy() {
    if (!darcy_fresh_)
        model_.seepage->darcy_velocity(head_, darcy_);
    darcy_fresh_ = true;
    return darcy_;
}

template <int Dim> void SeepageStepper<Dim>::register_fields(FieldStore &store) {
    store.keep("head", head_, kept_rows(distribution_));
    store.keep_value("dt", dt_);
    store.keep_value("time", time_);
    store.keep_value("steps", steps_);
    store.keep_value("dt_min_used", dt_min_used_);
    store.keep_value("dt_max_used", dt_max_used_);
    store.keep_value("linear_iterations", linear_iterations_);
    if (!implicit_)
        return;
    store.keep_custom(
        "implicit_previous",
        [this](io::CheckpointWriter &w) {
            w.add<double>("implicit_previous", implicit_->previous());
            w.add_value<double>("implicit_previous_dt", implicit_->previous_dt());
        },
        [this](const io::CheckpointReader &r) {
            implicit_->restore_previous(r.get<double>("implicit_previous"),
                                        r.value<double>("implicit_previous_dt"));
        });
}

template <int Dim> double SeepageStepper<Dim>::stored_water() const {
    const auto &p = model_.particles;
    const auto &s = model_.seepage->storage();
    double total = 0.0; // serial: the same sum for any thread count
    for (Index i = 0; i < p.owned; ++i)
        total += s[i] * p.volume[i] * (head_[i] - model_.initial_head[i]);
    return total;
}

template class SeepageStepper<2>;
template class SeepageStepper<3>;

} // namespace ehm
