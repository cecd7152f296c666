#pragma once
// Domain decomposition of the reference lattice for distributed runs: weighted recursive
// coordinate bisection (RCB). Total Lagrangian: the particles never leave their reference
// places, so the partition is computed once and ownership never changes. It is a pure
// function of the reference positions, the weights and the number of parts, computed the same
// on every rank (no communication, no dependence on the thread count).
//
// Each bisection cuts the current set across the longest side of its bounding box (ties: the
// highest axis: the lattice numbers particles x fastest, so each side keeps long ranges of
// consecutive indices), after ordering it by that coordinate and then by particle index, at the
// prefix whose weight is nearest to the share of the parts on the low side (parts / 2 of
// them, rounded down). The weight of a particle is 1 + its number of links: the link passes
// dominate a step, and a particle without links still costs its own update.
//
// The halo of a part is exactly the partners of its particles that other parts own (a mirror
// ghost counts as the particle it mirrors), found from the links of the reference
// configuration.
#include "ehm/geom/particles.hpp"
#include "ehm/links/link_list.hpp"

#include <span>
#include <string>
#include <vector>

namespace ehm {

// Per owned particle: 1 + its number of links.
template <int Dim> std::vector<double> link_weights(const LinkList<Dim> &links);

// The part (0 .. parts - 1) of each owned particle.
template <int Dim>
std::vector<int> bisect(std::span<const Vec<Dim>> position, std::span<const double> weight,
                        int parts);

struct PartStats {
    Index particles = 0; // owned
    Index halo = 0;      // distinct particles of other parts that its particles link to
    LinkIndex links = 0; // links of its particles
    LinkIndex cut = 0;   // of those, links whose partner another part owns
    int neighbours = 0;  // other parts that own some of its halo (the messages of an exchange)
    double weight = 0.0;
};

template <int Dim>
std::vector<PartStats> part_stats(const Particles<Dim> &particles, const LinkList<Dim> &links,
                                  std::span<const int> part, int parts);

// The table `ehmsph check --ranks N` prints: particles, halo, links, links cut and neighbours
// per part,
// and the weight imbalance (largest part over the mean).
template <int Dim>
std::string decomposition_report(const Particles<Dim> &particles, const LinkList<Dim> &links,
                                 int parts);

} // namespace ehm
