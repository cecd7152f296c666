#include "ehm/parallel/halo.hpp"

#include "ehm/parallel/decomposition.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <stdexcept>

namespace ehm {

template <int Dim>
HaloPlan make_halo_plan(const Particles<Dim> &p, const LinkList<Dim> &links, std::vector<int> part,
                        int rank, int ranks) {
    if (static_cast<Index>(part.size()) != p.owned)
        throw std::invalid_argument(
            fmt::format("make_halo_plan: {} parts for {} particles", part.size(), p.owned));
    HaloPlan plan;
    plan.rank = rank;
    plan.ranks = ranks;
    plan.part = std::move(part);
    plan.members.resize(static_cast<std::size_t>(ranks));
    for (Index i = 0; i < p.owned; ++i)
        plan.members[plan.part[i]].push_back(i);
    // reads[q]: q's particles this rank reads; read_by[q]: this rank's particles q reads.
    std::vector<std::vector<Index>> reads(ranks), read_by(ranks);
    for (Index i = 0; i < p.owned; ++i) {
        const int a = plan.part[i];
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const Index j = links.partner[k];
            const Index owner = p.source_of(j);
            const int b = plan.part[owner];
            if (a == b)
                continue;
            if (a == rank)
                reads[b].push_back(owner);
            else if (b == rank)
                read_by[a].push_back(owner);
        }
    }
    for (int q = 0; q < ranks; ++q) {
        for (auto *list : {&reads[q], &read_by[q]}) {
            std::sort(list->begin(), list->end());
            list->erase(std::unique(list->begin(), list->end()), list->end());
        }
        plan.halo.insert(plan.halo.end(), reads[q].begin(), reads[q].end());
        if (!reads[q].empty() || !read_by[q].empty())
            plan.neighbours.push_back({q, std::move(read_by[q]), std::move(reads[q])});
    }
    std::sort(plan.halo.begin(), plan.halo.end());
    for (const Index i : plan.members[rank]) {
        bool inside = true;
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1] && inside; ++k)
            inside = plan.part[p.source_of(links.partner[k])] == rank;
        (inside ? plan.interior : plan.border).push_back(i);
    }
    return plan;
}

Distribution::Distribution(Communicator comm, HaloPlan plan) : comm_(comm), plan_(std::move(plan)) {
    if (plan_.ranks != comm_.size() || plan_.rank != comm_.rank())
        throw std::logic_error(fmt::format("Distribution: a plan of rank {} of {} on rank {} of {}",
                                           plan_.rank, plan_.ranks, comm_.rank(), comm_.size()));
}

Distribution::Channel &Distribution::channel(int width, int slot) {
    for (auto &c : channels_)
        if (c.width == width && c.slot == slot)
            return c;
    // The buffers are made once per width and slot; the persistent requests are bound to
    // them, with a tag of their own (two exchanges of one width may be in flight together).
    if (width <= 0 || width >= 64 || slot < 0)
        throw std::logic_error(
            fmt::format("Distribution: no channel of width {} and slot {}", width, slot));
    auto &c = channels_.emplace_back();
    c.width = width;
    c.slot = slot;
    const int tag = width + 64 * slot;
    for (const auto &n : plan_.neighbours) {
        c.send.emplace_back(n.send.size() * width);
        c.receive.emplace_back(n.receive.size() * width);
    }
    for (std::size_t q = 0; q < plan_.neighbours.size(); ++q) {
        const int other = plan_.neighbours[q].rank;
        if (!c.receive[q].empty())
            c.messages.receive(other, c.receive[q], tag);
        if (!c.send[q].empty())
            c.messages.send(other, c.send[q], tag);
    }
    return c;
}

void Distribution::exchange(std::span<double> values, int width) {
    begin_exchange(values, width);
    end_exchange(values, width);
}

void Distribution::begin_exchange(std::span<const double> values, int width, int slot) {
    if (!comm_.distributed())
        return;
    auto &c = channel(width, slot);
    const auto w = static_cast<std::size_t>(width);
    for (std::size_t q = 0; q < plan_.neighbours.size(); ++q) {
        const auto &list = plan_.neighbours[q].send;
        for (std::size_t t = 0; t < list.size(); ++t)
            for (std::size_t d = 0; d < w; ++d)
                c.send[q][t * w + d] = values[static_cast<std::size_t>(list[t]) * w + d];
    }
    if (c.started)
        throw std::logic_error(
            fmt::format("Distribution: exchange of width {} slot {} begun twice", width, slot));
    c.messages.start();
    c.started = true;
}

void Distribution::end_exchange(std::span<double> values, int width, int slot) {
    if (!comm_.distributed())
        return;
    auto &c = channel(width, slot);
    if (!c.started)
        throw std::logic_error(fmt::format("Distribution: exchange of width {} slot {} ended "
                                           "without a begin",
                                           width, slot));
    const auto w = static_cast<std::size_t>(width);
    c.messages.wait();
    c.started = false;
    for (std::size_t q = 0; q < plan_.neighbours.size(); ++q) {
        const auto &list = plan_.neighbours[q].receive;
        for (std::size_t t = 0; t < list.size(); ++t)
            for (std::size_t d = 0; d < w; ++d)
                values[static_cast<std::size_t>(list[t]) * w + d] = c.receive[q][t * w + d];
    }
}

void Distribution::gather(std::span<double> values, int width) const {
    if (!comm_.distributed())
        return;
    const auto w = static_cast<std::size_t>(width);
    std::vector<int> counts(plan_.ranks);
    std::size_t total = 0;
    for (int r = 0; r < plan_.ranks; ++r) {
        counts[r] = static_cast<int>(plan_.members[r].size() * w);
        total += counts[r];
    }
    const auto mine = plan_.mine();
    auto &packed = scratch_.packed, &all = scratch_.all;
    packed.resize(mine.size() * w);
    all.resize(total);
    for (std::size_t t = 0; t < mine.size(); ++t)
        for (std::size_t d = 0; d < w; ++d)
            packed[t * w + d] = values[static_cast<std::size_t>(mine[t]) * w + d];
    comm_.allgatherv(packed, all, counts);
    std::size_t at = 0;
    for (int r = 0; r < plan_.ranks; ++r)
        for (const Index i : plan_.members[r])
            for (std::size_t d = 0; d < w; ++d)
                values[static_cast<std::size_t>(i) * w + d] = all[at++];
}

void Distribution::gather_items(std::span<const int> owner, std::span<double> values,
                                int width) const {
    if (!comm_.distributed())
        return;
    const auto w = static_cast<std::size_t>(width);
    std::vector<int> counts(plan_.ranks, 0);
    auto &packed = scratch_.packed, &all = scratch_.all;
    packed.clear();
    for (std::size_t q = 0; q < owner.size(); ++q) {
        counts[owner[q]] += width;
        if (owner[q] == plan_.rank)
            packed.insert(packed.end(), values.begin() + q * w, values.begin() + (q + 1) * w);
    }
    std::vector<std::size_t> at(plan_.ranks, 0); // where each rank's items start in `all`
    for (int r = 1; r < plan_.ranks; ++r)
        at[r] = at[r - 1] + counts[r - 1];
    all.resize(at.back() + counts.back());
    comm_.allgatherv(packed, all, counts);
    for (std::size_t q = 0; q < owner.size(); ++q) { // each rank's items came in item order
        std::copy_n(all.begin() + at[owner[q]], w, values.begin() + q * w);
        at[owner[q]] += w;
    }
}

void Distribution::gather_set(std::span<const Index> set, std::span<double> values,
                              int width) const {
    if (!comm_.distributed())
        return;
    const auto w = static_cast<std::size_t>(width);
    std::vector<int> owner(set.size());
    std::vector<double> packed(set.size() * w); // gather_items uses the scratch buffers
    for (std::size_t q = 0; q < set.size(); ++q) {
        owner[q] = plan_.part[set[q]];
        std::copy_n(values.begin() + set[q] * w, w, packed.begin() + q * w);
    }
    gather_items(owner, packed, width);
    for (std::size_t q = 0; q < set.size(); ++q)
        std::copy_n(packed.begin() + q * w, w, values.begin() + set[q] * w);
}

template <int Dim>
std::unique_ptr<Distribution> distribute_by_links(const Communicator &comm,
                                                  const Particles<Dim> &particles,
                                                  const LinkList<Dim> &links) {
    const auto weights = link_weights(links);
    auto part = bisect<Dim>(std::span<const Vec<Dim>>(particles.position).first(particles.owned),
                            std::span<const double>(weights), comm.size());
    return std::make_unique<Distribution>(
        comm, make_halo_plan(particles, links, std::move(part), comm.rank(), comm.size()));
}

template std::unique_ptr<Distribution>
distribute_by_links(const Communicator &, const Particles<2> &, const LinkList<2> &);
template std::unique_ptr<Distribution>
distribute_by_links(const Communicator &, const Particles<3> &, const LinkList<3> &);
template HaloPlan make_halo_plan(const Particles<2> &, const LinkList<2> &, std::vector<int>, int,
                                 int);
template HaloPlan make_halo_plan(const Particles<3> &, const LinkList<3> &, std::vector<int>, int,
                                 int);

} // namespace ehm
