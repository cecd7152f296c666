#pragma once
// The regular interior of a lattice as a stencil: particles whose links reach the same
// offsets in index space (partner = i + delta[s]) with the same row of per-link values (one
// shared row of LinkRows, link_list.hpp) are gathered in runs of consecutive indices. A pass
// over a run then sweeps each stencil link along the run: its partners are contiguous, so the
// loads are streams and the arithmetic vectorises, where the link-by-link gather is bound by
// its loads. Each particle's sum keeps the link order, so a run gives the same bits as the
// gather.
#include "ehm/links/link_list.hpp"

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

namespace ehm {

struct IndexRun {
    Index first = 0, last = 0; // [first, last)
};

template <int Dim> struct LinkStencil {
    std::vector<Index> delta;   // partner index minus the particle's, per stencil link
    std::vector<Vec<Dim>> grad; // the seepage's shared corrected gradients, per stencil link
    Index model = -1;           // a particle on the stencil (its row is the shared one)
    double volume = 0.0;        // V_j, the same for every partner of a run's particle
    std::vector<IndexRun> runs; // consecutive particles on the stencil
    std::vector<Index> others;  // the owned particles in no run, ascending
    std::vector<std::uint8_t> member; // per owned particle: on the pattern
    // Per owned particle, or empty: 1 for another rank's (a distributed run, halo.hpp), which
    // is in no run and not in `others`: this rank never sweeps it.
    std::vector<std::uint8_t> foreign;
    Index min_run = 8;

    [[nodiscard]] Index size() const { return static_cast<Index>(delta.size()); }
    [[nodiscard]] Index on_stencil() const;
    // runs and others from member: runs of at least min_run consecutive members.
    void make_runs();
    // From now on only the particles of `kept` (among those swept now) are swept, the others
    // marked foreign: a rank's particles (HaloPlan::mine), or a part of them for a pass in two
    // halves (the runs made again).
    void keep_only(std::span<const Index> kept);
};

// The most common (row, partner offsets) pattern among the owned particles whose partners
// are all owned and all of one volume (`row_shift`: where each particle's row starts, as in
// LinkRows::shift), and its runs of at least min_run consecutive particles; with
// `partners_too`, only particles whose partners are all on the pattern as well (then the row
// a partner reads back is the shared one too). An empty stencil (every particle in `others`)
// when there are no rows.
template <int Dim>
LinkStencil<Dim> find_stencil(const LinkList<Dim> &links, Index owned,
                              std::span<const double> volume, std::span<const LinkIndex> row_shift,
                              bool partners_too = false, Index min_run = 8);
// The seepage's: on the corrected gradients of the links (links.grad).
template <int Dim>
LinkStencil<Dim> find_stencil(const LinkList<Dim> &links, Index owned,
                              std::span<const double> volume, Index min_run = 8);

// After the rows of `touched` changed (links broke): they, and with `partners_too` their
// partners, leave the stencil; the runs are made again.
template <int Dim>
void leave_stencil(LinkStencil<Dim> &st, const LinkList<Dim> &links, std::span<const Index> touched,
                   bool partners_too);

// The stencil runs are swept in blocks of this many particles: the block's sums stay in
// registers while the stencil's links go by, and each link's partners are contiguous loads.
inline constexpr Index stencil_block = 8;
using StencilBlock = Eigen::Array<double, stencil_block, 1>;

// In one parallel region: block(a) for each whole block [a, a + stencil_block) of every run,
// and one(i) for the particles left at a run's end and for every particle off the stencil.
template <int Dim, class BlockFn, class OneFn, Index Size = stencil_block>
void sweep_stencil(const LinkStencil<Dim> &st, const BlockFn &block, const OneFn &one) {
#pragma omp parallel
    {
#pragma omp for schedule(static) nowait
        for (std::size_t r = 0; r < st.runs.size(); ++r) {
            Index a = st.runs[r].first;
            for (; a + Size <= st.runs[r].last; a += Size)
                block(a);
            for (; a < st.runs[r].last; ++a)
                one(a);
        }
#pragma omp for schedule(static)
        for (std::size_t q = 0; q < st.others.size(); ++q)
            one(st.others[q]);
    }
}

} // namespace ehm
