#pragma once
// A stage: one piece of physics (or of the run's bookkeeping) as the stepper sees it. The
// stepper knows no physics; it calls every stage's phases in the order of the paper's Fig 13
// (Stepper::advance, stepper.cpp) and asks them for their stable step, their guard, their
// kept state and frame fields, and their part of the summary. Every hook does nothing unless
// a stage overrides it.
#include "ehm/core/field_store.hpp"
#include "ehm/core/types.hpp"
#include "ehm/time/history_log.hpp"

#include <limits>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

namespace ehm {

// One step as the stages see it.
struct StepWindow {
    long step = 0;      // the step being taken (1 for the first)
    double dt = 0.0;    // fixed-step runs: the step; variable-step runs: 0
    double start = 0.0; // time at the step's start
    double limit = 0.0; // the step must not end after this time
    double end = std::numeric_limits<double>::quiet_NaN(); // time at its end (set by the clock)
    double middle = std::numeric_limits<double>::quiet_NaN(); // fixed-step runs: (step - 1/2) dt
    bool steady = false; // the one "step" of a steady solve
};

// Links of these particles changed in this step (fracture), sorted and unique.
struct LinkBreaks {
    std::vector<Index> touched;
};

// A failed guard: which particle (or -1) and what is wrong.
struct GuardFailure {
    std::string who; // "solid", "seepage": the stage that set it
    Index particle = -1;
    std::string what;
    [[nodiscard]] bool failed() const { return !what.empty(); }
};

// Where a stage registers what it owns: kept state and frame fields, history columns.
struct Registry {
    FieldStore &fields;
    HistoryLog &history;
};

class Stage {
public:
    virtual ~Stage() = default;

    // The stable step this stage allows (s); infinity when it sets none.
    [[nodiscard]] virtual double stable_step() const {
        return std::numeric_limits<double>::infinity();
    }
    // Registers its kept state, frame fields and history columns (once, before the run
    // starts or resumes).
    virtual void register_fields(Registry & /*registry*/) {}
    // A fresh run, before step 1; or a resumed one, after the store's entries are restored.
    virtual void start() {}
    virtual void restored() {}

    // The phases of one step, in the stepper's order (paper Fig 13).
    virtual void begin_step(StepWindow & /*w*/) {} // loads of the step: ramps, tractions
    virtual void seepage(StepWindow & /*w*/) {}    // seepage to the step's end, its push
    virtual void drift(StepWindow & /*w*/) {}      // the skeleton's first kick and drift
    virtual void midstep(StepWindow & /*w*/) {}    // loads read at the new positions (Biot)
    virtual void kick(StepWindow & /*w*/) {}       // the skeleton's second kick
    virtual void fracture(StepWindow & /*w*/, LinkBreaks & /*breaks*/) {} // links that break
    virtual void links_changed(const StepWindow & /*w*/, const LinkBreaks & /*breaks*/) {}

    // A distributed run (parallel/halo.hpp): every rank receives every particle's values of
    // the state this stage keeps, before a guard, an output or a checkpoint reads it.
    virtual void collect() {}
    // Between steps: a state that must not be checkpointed or continued.
    virtual void guard(GuardFailure & /*failure*/) const {}
    // Output: before a history row (values the row's columns read), before a frame is
    // written (logs that must agree with it), and the stage's part of summary.json.
    virtual void history(long /*step*/, double /*time*/) {}
    virtual void frame(long /*step*/, double /*time*/) {}
    // Logs kept in memory are written (before a checkpoint and at frames).
    virtual void flush() {}
    // The run completed (final pictures).
    virtual void finish() {}
    virtual void summary(nlohmann::json & /*j*/) const {}
};

} // namespace ehm
