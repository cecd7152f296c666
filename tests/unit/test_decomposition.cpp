#include "ehm/geom/lattice.hpp"
#include "ehm/links/link_list.hpp"
#include "ehm/links/link_stencil.hpp"
#include "ehm/parallel/decomposition.hpp"
#include "ehm/parallel/halo.hpp"

#include <algorithm>
#include <gtest/gtest.h>
#include <stdexcept>

using namespace ehm;

namespace {

// A free-standing lattice of nx x ny (x nz) particles at unit spacing (no ghosts).
template <int Dim> Particles<Dim> lattice_of(const Vec<Dim> &sides) {
    Box<Dim> box;
    box.hi = sides;
    return fill_lattice(make_lattice(box, 1.0), {});
}

template <int Dim> std::span<const Vec<Dim>> owned(const Particles<Dim> &p) {
    return std::span<const Vec<Dim>>(p.position).first(p.owned);
}

} // namespace

// Every particle in exactly one part, every part non-empty, and the parts' weights within
// 3 % of the mean for any part count (RCB splits at the nearest prefix of weight).
TEST(Decomposition, BisectionCoversEveryParticleWithBalancedWeights) {
    const auto p = lattice_of<2>(Vec<2>(37, 23));
    const auto links = build_links(p, 3.015, {}, Box<2>{});
    const auto w = link_weights(links);
    for (int parts = 1; parts <= 9; ++parts) {
        const auto part = bisect<2>(owned(p), std::span<const double>(w), parts);
        const auto stats = part_stats(p, links, std::span<const int>(part), parts);
        Index total = 0;
        double largest = 0.0, sum = 0.0;
        for (const auto &s : stats) {
            EXPECT_GT(s.particles, 0) << parts << " parts";
            total += s.particles;
            largest = std::max(largest, s.weight);
            sum += s.weight;
        }
        EXPECT_EQ(total, p.owned);
        EXPECT_TRUE(
            std::all_of(part.begin(), part.end(), [&](int r) { return r >= 0 && r < parts; }));
        EXPECT_LT(largest / (sum / parts), 1.03) << parts << " parts";
        if (parts == 1)
            EXPECT_EQ(stats[0].halo, 0);
    }
}

// Two parts of a 20 x 10 lattice: the cut is across the long side at its middle (the
// weights are symmetric), and the halo of each side is exactly the three columns beyond the
// cut that a horizon of 3.015 spacings reaches. The links cut are counted here by brute force
// over all pairs of positions, independently of the link list.
TEST(Decomposition, HaloOfAStraightCutIsTheColumnsWithinTheHorizon) {
    const auto p = lattice_of<2>(Vec<2>(20, 10));
    const auto links = build_links(p, 3.015, {}, Box<2>{});
    const auto w = link_weights(links);
    const auto part = bisect<2>(owned(p), std::span<const double>(w), 2);
    for (Index i = 0; i < p.owned; ++i)
        EXPECT_EQ(part[i], p.position[i].x() < 10.0 ? 0 : 1) << i;
    const auto stats = part_stats(p, links, std::span<const int>(part), 2);
    LinkIndex crossing = 0;
    for (Index i = 0; i < p.owned; ++i)
        for (Index j = 0; j < p.owned; ++j)
            if (i != j && (p.position[i] - p.position[j]).norm() < 3.015 &&
                (p.position[i].x() < 10.0) != (p.position[j].x() < 10.0))
                ++crossing;
    for (int r = 0; r < 2; ++r) {
        EXPECT_EQ(stats[r].particles, 100);
        EXPECT_EQ(stats[r].halo, 3 * 10);
        EXPECT_EQ(stats[r].cut, crossing / 2); // each crossing pair once from each side
        EXPECT_EQ(stats[r].neighbours, 1);
    }
    // Four strips across the long side (a 40 x 5 lattice): the end strips exchange with one
    // neighbour, the middle ones with two.
    const auto q = lattice_of<2>(Vec<2>(40, 5));
    const auto strip_links = build_links(q, 3.015, {}, Box<2>{});
    const auto ws = link_weights(strip_links);
    const auto strips = bisect<2>(owned(q), std::span<const double>(ws), 4);
    const auto ss = part_stats(q, strip_links, std::span<const int>(strips), 4);
    std::vector<int> neighbours;
    for (const auto &s : ss)
        neighbours.push_back(s.neighbours);
    EXPECT_EQ(neighbours, (std::vector<int>{1, 2, 2, 1}));
}

// Four parts of a cube: the same partition from the same input (it is computed alike on
// every rank), and fewer than one part is refused.
TEST(Decomposition, IsAPureFunctionOfItsInput) {
    const auto p = lattice_of<3>(Vec<3>(9, 8, 7));
    const auto links = build_links(p, 3.015, {}, Box<3>{});
    const auto w = link_weights(links);
    const auto a = bisect<3>(owned(p), std::span<const double>(w), 4);
    const auto b = bisect<3>(owned(p), std::span<const double>(w), 4);
    EXPECT_EQ(a, b);
    EXPECT_EQ(std::count(a.begin(), a.end(), 0) + std::count(a.begin(), a.end(), 1) +
                  std::count(a.begin(), a.end(), 2) + std::count(a.begin(), a.end(), 3),
              p.owned);
    EXPECT_THROW(bisect<3>(owned(p), std::span<const double>(w), 0), std::invalid_argument);
    const auto report = decomposition_report(p, links, 4);
    EXPECT_NE(report.find("4 ranks"), std::string::npos);
}

// The halo plans of all ranks fit together: a rank receives exactly the owners of its
// particles' partners that other ranks own (no more, no fewer), from their owners, and what
// rank q sends to rank r is what r receives from q, in the same order; its interior (the
// particles with every partner its own) and border split its particles, and its halo is
// every receive.
TEST(Decomposition, HaloPlansReceiveExactlyThePartnersAndMatchEachOthersSends) {
    const auto p = lattice_of<2>(Vec<2>(29, 17));
    const auto links = build_links(p, 3.015, {}, Box<2>{});
    const auto w = link_weights(links);
    for (int ranks = 2; ranks <= 5; ++ranks) {
        const auto part = bisect<2>(owned(p), std::span<const double>(w), ranks);
        std::vector<HaloPlan> plans;
        for (int r = 0; r < ranks; ++r)
            plans.push_back(make_halo_plan(p, links, part, r, ranks));
        for (int r = 0; r < ranks; ++r) {
            const auto &plan = plans[r];
            std::vector<std::vector<Index>> wanted(ranks);
            for (const Index i : plan.mine())
                for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k)
                    if (part[links.partner[k]] != r)
                        wanted[part[links.partner[k]]].push_back(links.partner[k]);
            for (auto &v : wanted) {
                std::sort(v.begin(), v.end());
                v.erase(std::unique(v.begin(), v.end()), v.end());
            }
            for (int q = 0; q < ranks; ++q) {
                const auto it =
                    std::find_if(plan.neighbours.begin(), plan.neighbours.end(),
                                 [&](const HaloPlan::Neighbour &n) { return n.rank == q; });
                const std::vector<Index> none;
                const auto &receive = it == plan.neighbours.end() ? none : it->receive;
                EXPECT_EQ(receive, wanted[q]) << "rank " << r << " from " << q;
                const auto &theirs = plans[q].neighbours;
                const auto back = std::find_if(theirs.begin(), theirs.end(),
                                               [&](const auto &n) { return n.rank == r; });
                const auto &sent = back == theirs.end() ? none : back->send;
                EXPECT_EQ(sent, receive) << "rank " << q << " to " << r;
            }
            EXPECT_TRUE(std::is_sorted(plan.mine().begin(), plan.mine().end()));
            // Interior: every partner this rank's; border: the others; halo: every receive.
            std::vector<Index> interior, border, halo;
            for (const Index i : plan.mine()) {
                bool inside = true;
                for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k)
                    inside = inside && part[links.partner[k]] == r;
                (inside ? interior : border).push_back(i);
            }
            for (const auto &v : wanted)
                halo.insert(halo.end(), v.begin(), v.end());
            std::sort(halo.begin(), halo.end());
            EXPECT_EQ(plan.interior, interior) << "rank " << r;
            EXPECT_EQ(plan.border, border) << "rank " << r;
            EXPECT_EQ(plan.halo, halo) << "rank " << r;
            EXPECT_FALSE(plan.border.empty());
            if (ranks == 2) // halves of 29 x 17 are wider than two horizons
                EXPECT_FALSE(plan.interior.empty());
        }
    }
}

// A rank's pass in two halves (the seepage's overlap): the stencil of its part split by
// keep_only sweeps exactly the plan's interior in one half and its border in the other, each
// particle once, and a run holds only particles on the pattern.
TEST(Decomposition, StencilHalvesSweepTheInteriorAndTheBorderOnce) {
    const auto p = lattice_of<2>(Vec<2>(41, 29));
    auto links = build_links(p, 3.015, {}, Box<2>{});
    correct_gradients(p, links);
    const auto w = link_weights(links);
    const auto whole = find_stencil(links, p.owned, std::span<const double>(p.volume));
    ASSERT_FALSE(whole.runs.empty());
    const auto swept = [](const LinkStencil<2> &st) {
        std::vector<Index> v(st.others.begin(), st.others.end());
        for (const auto &r : st.runs)
            for (Index i = r.first; i < r.last; ++i)
                v.push_back(i);
        std::sort(v.begin(), v.end());
        return v;
    };
    for (int ranks = 2; ranks <= 4; ++ranks) {
        const auto part = bisect<2>(owned(p), std::span<const double>(w), ranks);
        for (int r = 0; r < ranks; ++r) {
            const auto plan = make_halo_plan(p, links, part, r, ranks);
            auto mine = whole;
            mine.keep_only(plan.mine());
            auto interior = mine, border = mine;
            interior.keep_only(plan.interior);
            border.keep_only(plan.border);
            EXPECT_EQ(swept(interior), plan.interior) << ranks << " ranks, rank " << r;
            EXPECT_EQ(swept(border), plan.border) << ranks << " ranks, rank " << r;
            EXPECT_GT(interior.on_stencil(), 0) << ranks << " ranks, rank " << r;
            for (const auto *st : {&interior, &border})
                for (const auto &run : st->runs)
                    for (Index i = run.first; i < run.last; ++i)
                        EXPECT_TRUE(whole.member[i]) << "particle " << i;
        }
    }
}

// One rank: exchanges and gathers leave the values as they are, the reductions return their
// input.
TEST(Decomposition, OneRankDistributionChangesNothing) {
    const auto p = lattice_of<2>(Vec<2>(9, 7));
    const auto links = build_links(p, 3.015, {}, Box<2>{});
    Distribution d(Communicator{}, make_halo_plan(p, links, std::vector<int>(p.owned, 0), 0, 1));
    std::vector<double> v(2 * p.owned);
    for (std::size_t k = 0; k < v.size(); ++k)
        v[k] = 0.5 * static_cast<double>(k);
    const auto before = v;
    d.exchange(v, 2);
    d.gather(v, 2);
    EXPECT_EQ(v, before);
    EXPECT_EQ(d.comm().max(2.5), 2.5);
    EXPECT_EQ(d.comm().size(), 1);
    EXPECT_TRUE(d.plan().neighbours.empty());
}
