#include "ehm/sim/simulation.hpp"

#include "ehm/core/error.hpp"
#include "ehm/sim/run_assembly.hpp"
#include "ehm/sim/run_control.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <limits>
#include <omp.h>
#include <stdexcept>

namespace ehm {

namespace {

// OpenMP's own choice (OMP_NUM_THREADS, or the cores) as the process started, before any
// Simulation set its own: what threads = 0 means.
int default_threads() {
    static const int threads = omp_get_max_threads();
    return threads;
}

} // namespace

Simulation::Simulation(const Scenario &sc, const RunOptions &options)
    : scenario_(std::make_unique<const Scenario>(sc)), out_(options.out),
      dimension_(sc.dimension),
      threads_(options.threads > 0 ? options.threads : default_threads()) {
    use_threads();
    const Scenario &s = *scenario_; // the stages keep references to it
    try {
        check_memory(s, memory_estimate(s)); // before anything is allocated
        if (s.has_material)
            run_ = s.dimension == 3 ? assemble_solid_run<3>(s, options)
                                    : assemble_solid_run<2>(s, options);
        else
            run_ = s.dimension == 3 ? assemble_seepage_run<3>(s, options)
                                    : assemble_seepage_run<2>(s, options);
    } catch (const InputError &e) {
        throw locate_override_error(e, s.source, s.overrides);
    }
}

Simulation::~Simulation() = default;

void Simulation::use_threads() const {
    omp_set_num_threads(threads_);
}

void Simulation::interrupted(int signal) {
    if (!finished())
        run_->stepper->interrupt(signal, false);
    throw Interrupted(signal, fmt::format("interrupted by signal {} after the run finished",
                                          signal));
}

long Simulation::step(long n, const InterruptWatch *watch) {
    use_threads();
    long taken = 0;
    while (taken < n && !run_->stepper->finished()) {
        run_->stepper->step(watch);
        ++taken;
    }
    if (run_->stepper->finished() && !completed_)
        completed_ = run_->finish();
    return taken;
}

nlohmann::json Simulation::run_to_end(const InterruptWatch *watch) {
    step(std::numeric_limits<long>::max(), watch);
    if (!completed_) // a run resumed at its end, or a steady solve
        completed_ = run_->finish();
    return *completed_;
}

bool Simulation::finished() const {
    return run_->stepper->finished();
}

long Simulation::steps() const {
    return run_->stepper->steps();
}

double Simulation::time() const {
    return run_->stepper->time();
}

nlohmann::json Simulation::summary() const {
    use_threads(); // its "threads" figure
    return completed_ ? *completed_ : run_->stepper->summary("running");
}

void Simulation::checkpoint() {
    use_threads();
    run_->stepper->checkpoint();
}

std::vector<std::string> Simulation::field_names() const {
    return run_->store.field_names();
}

ParticleValues Simulation::field(std::string_view name) {
    auto &store = run_->store;
    std::string array(name);
    if (!store.has_field(array)) { // an output key with one array ("pressure")
        const auto of_key = store.fields_of(name);
        if (of_key.size() != 1) {
            std::string known;
            for (const auto &f : store.field_names())
                known += (known.empty() ? "" : ", ") + f;
            throw std::invalid_argument(
                fmt::format("no field '{}' in this run; it has {}", name, known));
        }
        array = of_key.front();
    }
    use_threads();
    store.invalidate(); // the state may have moved since the last frame
    const auto &f = store.field(array);
    ParticleValues v{f.name, f.components, {}};
    v.values.reserve(run_->rows.size() * f.components);
    for (const Index i : run_->rows)
        for (int c = 0; c < f.components; ++c)
            v.values.push_back(f.at(i, c));
    return v;
}

ParticleValues Simulation::positions() const {
    return run_->positions(false);
}

ParticleValues Simulation::reference_positions() const {
    return run_->positions(true);
}

LinkPairs Simulation::links() const {
    return run_->links();
}

std::string Simulation::history_text() const {
    return run_->stepper->history().text();
}

} // namespace ehm
