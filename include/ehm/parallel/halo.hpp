#pragma once
// A distributed run's division of the work. Every rank holds the whole reference lattice and
// every particle's state (replicated); it computes the rates and updates of its own particles
// only (the part of the lattice that `bisect` gave it), and before each pass that reads
// partners it receives the values of its halo: the partners of its particles that other ranks
// own, found once from the reference links (a mirror ghost counts as its source, as in
// part_stats). Before any output or checkpoint every rank receives every particle's values
// (gather), so the outputs are the same functions of the same numbers on any rank count.
//
// A particle's update is the same arithmetic whichever rank computes it (the kernels gather
// per particle, in link order), so the state is bitwise the state of one rank.
#include "ehm/core/types.hpp"
#include "ehm/geom/particles.hpp"
#include "ehm/io/checkpoint_pieces.hpp"
#include "ehm/links/link_list.hpp"
#include "ehm/parallel/communicator.hpp"

#include <deque>
#include <memory>
#include <span>
#include <vector>

namespace ehm {

struct HaloPlan {
    int rank = 0, ranks = 1;
    std::vector<int> part;                   // per owned particle: its rank
    std::vector<std::vector<Index>> members; // per rank: its particles, ascending
    struct Neighbour {
        int rank = 0;
        std::vector<Index> send;    // this rank's particles that `rank` reads, ascending
        std::vector<Index> receive; // `rank`'s particles that this rank reads, ascending
    };
    std::vector<Neighbour> neighbours; // ascending rank
    // This rank's particles with no partner on another rank (a pass over them needs no halo
    // value, so it runs while the halo is in flight) and the rest, both ascending; the halo
    // (every neighbour's receive), ascending.
    std::vector<Index> interior, border, halo;

    [[nodiscard]] std::span<const Index> mine() const { return members[rank]; }
};

// The plan of `rank` for the parts `part` (per owned particle). Every rank computes every
// rank's plan the same way, so the sends of one are the receives of another without asking.
template <int Dim>
HaloPlan make_halo_plan(const Particles<Dim> &particles, const LinkList<Dim> &links,
                        std::vector<int> part, int rank, int ranks);

class Distribution;

// The run's parts as every rank computes them: `bisect` of the owned particles weighted by
// their links (decomposition.hpp), and this rank's plan for them.
template <int Dim>
std::unique_ptr<Distribution> distribute_by_links(const Communicator &comm,
                                                  const Particles<Dim> &particles,
                                                  const LinkList<Dim> &links);

// The plan and the messages that carry it out, for one communicator.
class Distribution {
public:
    Distribution(Communicator comm, HaloPlan plan);

    [[nodiscard]] const Communicator &comm() const { return comm_; }
    [[nodiscard]] const HaloPlan &plan() const { return plan_; }

    // The halo's values arrive from their owners: `values` holds `width` doubles per particle
    // (owned particles first, by global index); only the halo's entries change.
    void exchange(std::span<double> values, int width);
    // The same in two halves, for work that reads no halo value in between (the plan's
    // `interior`): begin sends this rank's values that neighbours read, end receives the
    // halo's. `slot` tells apart exchanges of one width in flight together.
    void begin_exchange(std::span<const double> values, int width, int slot = 0);
    void end_exchange(std::span<double> values, int width, int slot = 0);
    // Every rank's own values reach every rank: afterwards `values` (width per particle) is
    // the same everywhere for all owned particles.
    void gather(std::span<double> values, int width) const;
    // The same for items that are not particles (contact slots): item q belongs to rank
    // owner[q], and `values` holds `width` doubles per item.
    void gather_items(std::span<const int> owner, std::span<double> values, int width) const;
    // The same for the particles of `set` only (a platen's rows), read and written in place
    // in `values` (width per particle, as in gather).
    void gather_set(std::span<const Index> set, std::span<double> values, int width) const;

private:
    struct Channel {
        int width = 0, slot = 0;
        bool started = false;                           // begun and not yet ended
        std::vector<std::vector<double>> send, receive; // per neighbour
        Communicator::Exchange messages;
    };
    Channel &channel(int width, int slot);

    Communicator comm_;
    HaloPlan plan_;
    std::deque<Channel> channels_; // stable addresses: a channel may be in flight
    // The gathers' buffers, kept between calls: fresh ones of this size are new pages,
    // zeroed by the kernel on first touch, every time.
    struct Scratch {
        std::vector<double> packed, all;
    };
    mutable Scratch scratch_;
};

// The entries of a kept array over the owned particles (with `offsets`, over their links)
// that this rank writes into its checkpoint piece; none (the array whole in the manifest) on
// one rank.
inline io::KeptRows kept_rows(const Distribution *d, std::span<const std::int64_t> offsets = {}) {
    if (!d || !d->comm().distributed())
        return {};
    return {d->plan().mine(), static_cast<Index>(d->plan().part.size()), offsets, {}};
}

} // namespace ehm
