#pragma once
// The regular interior of a lattice as a stencil: particles whose links reach the same
// offsets in index space (partner = i + delta[s]) with the same corrected gradients (one
// shared row of LinkGradients) are gathered in runs of consecutive indices. A pass over a run
// then sweeps each stencil link along the run: its partners are contiguous, so the loads are
// streams and the arithmetic vectorises, where the link-by-link gather is bound by its loads.
// Each particle's sum keeps the link order, so a run gives the same bits as the gather.
#include "ehm/links/link_list.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace ehm {

struct IndexRun {
    Index first = 0, last = 0; // [first, last)
};

template <int Dim> struct LinkStencil {
    std::vector<Index> delta;   // partner index minus the particle's, per stencil link
    std::vector<Vec<Dim>> grad; // the shared corrected gradients, per stencil link
    double volume = 0.0;        // V_j, the same for every partner of a run's particle
    std::vector<IndexRun> runs; // consecutive particles on the stencil
    std::vector<Index> others;  // the owned particles in no run, ascending

    [[nodiscard]] Index size() const { return static_cast<Index>(delta.size()); }
    [[nodiscard]] Index on_stencil() const;
};

// The most common (gradient row, partner offsets) pattern among the owned particles whose
// partners are all owned and all of one volume, and its runs of at least min_run consecutive
// particles; an empty stencil (every particle in `others`) when the links carry no gradients.
template <int Dim>
LinkStencil<Dim> find_stencil(const LinkList<Dim> &links, Index owned,
                              std::span<const double> volume, Index min_run = 8);

} // namespace ehm
