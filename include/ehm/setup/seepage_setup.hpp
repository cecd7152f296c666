#pragma once
// From a scenario to the discrete model: lattice, slots, ghosts, links, damage, permeability,
// reservoirs and the initial head.
#include "ehm/config/scenario.hpp"
#include "ehm/geom/lattice.hpp"
#include "ehm/links/link_list.hpp"
#include "ehm/seepage/seepage_model.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace ehm {

template <int Dim> struct SeepageSample {
    Lattice<Dim> lattice;
    std::vector<Slot<Dim>> slots;
    Particles<Dim> particles;
    LinkList<Dim> links;
    std::vector<double> damage; // owned
    std::unique_ptr<SeepageModel<Dim>> seepage;
    std::vector<double> initial_head; // size(), ghosts refreshed at use
    // Reservoirs of flaws whose pressure is ramped: particle, full head (m), ramp (s).
    struct RampedReservoir {
        Index particle;
        double head;
        double ramp;
    };
    std::vector<RampedReservoir> ramped;
    Index singular_corrections = 0;
    Index reservoirs = 0;
    std::vector<std::string> warnings;
};

// The warning for the paper's scheme beside flaws: its two passes have modes there that grow
// under any step (Seepage.PaperSchemeGrowsBesideFlawsBrookshawDoesNot); none otherwise.
std::optional<std::string> paper_scheme_warning(const Scenario &sc);

// Throws InputError for geometry that the scenario reader cannot check alone (a boundary box
// or a flaw that selects no particle, an edge listed twice).
// Returned by pointer: the seepage model refers to the particles and links in place.
template <int Dim> std::unique_ptr<SeepageSample<Dim>> build_seepage_sample(const Scenario &sc);

} // namespace ehm
