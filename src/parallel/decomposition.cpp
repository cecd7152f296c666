#include "ehm/parallel/decomposition.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <numeric>
#include <stdexcept>

namespace ehm {

template <int Dim> std::vector<double> link_weights(const LinkList<Dim> &links) {
    const auto n = static_cast<Index>(links.offset.size()) - 1;
    std::vector<double> w(static_cast<std::size_t>(std::max<Index>(n, 0)));
    for (Index i = 0; i < n; ++i)
        w[i] = 1.0 + static_cast<double>(links.offset[i + 1] - links.offset[i]);
    return w;
}

namespace {

template <int Dim> struct Bisection {
    std::span<const Vec<Dim>> x;
    std::span<const double> w;
    std::vector<int> &part;

    // Assigns parts first .. first + parts - 1 to the particles idx[begin, end).
    void split(std::vector<Index> &idx, std::size_t begin, std::size_t end, int first, int parts) {
        if (parts == 1 || end - begin == 0) {
            for (std::size_t t = begin; t < end; ++t)
                part[idx[t]] = first;
            return;
        }
        Vec<Dim> lo = x[idx[begin]], hi = lo;
        for (std::size_t t = begin; t < end; ++t) {
            lo = lo.cwiseMin(x[idx[t]]);
            hi = hi.cwiseMax(x[idx[t]]);
        }
        // Ties go to the highest axis: the lattice numbers particles x fastest, so a cut
        // across the last axis leaves each side's indices in long consecutive ranges (the
        // passes then stream, as a thread's static share of the index range does).
        int axis = Dim - 1;
        for (int d = Dim - 2; d >= 0; --d)
            if (hi[d] - lo[d] > hi[axis] - lo[axis])
                axis = d;
        std::sort(idx.begin() + begin, idx.begin() + end, [&](Index a, Index b) {
            return x[a][axis] < x[b][axis] || (x[a][axis] == x[b][axis] && a < b);
        });
        const int low = parts / 2;
        double total = 0.0;
        for (std::size_t t = begin; t < end; ++t)
            total += w[idx[t]];
        const double target = total * low / parts;
        // The prefix whose weight is nearest to the target (summed in this fixed order).
        std::size_t cut = begin;
        double sum = 0.0;
        while (cut < end && sum + w[idx[cut]] <= target)
            sum += w[idx[cut++]];
        if (cut < end && (sum + w[idx[cut]]) - target < target - sum)
            sum += w[idx[cut++]];
        // Both sides keep a particle while there are at least two.
        if (end - begin >= 2)
            cut = std::clamp(cut, begin + 1, end - 1);
        split(idx, begin, cut, first, low);
        split(idx, cut, end, first + low, parts - low);
    }
};

} // namespace

template <int Dim>
std::vector<int> bisect(std::span<const Vec<Dim>> position, std::span<const double> weight,
                        int parts) {
    if (parts < 1)
        throw std::invalid_argument(fmt::format("bisect: {} parts (at least 1)", parts));
    if (weight.size() != position.size())
        throw std::invalid_argument(
            fmt::format("bisect: {} weights for {} positions", weight.size(), position.size()));
    std::vector<int> part(position.size(), 0);
    std::vector<Index> idx(position.size());
    std::iota(idx.begin(), idx.end(), Index{0});
    Bisection<Dim>{position, weight, part}.split(idx, 0, idx.size(), 0, parts);
    return part;
}

template <int Dim>
std::vector<PartStats> part_stats(const Particles<Dim> &p, const LinkList<Dim> &links,
                                  std::span<const int> part, int parts) {
    std::vector<PartStats> stats(static_cast<std::size_t>(parts));
    std::vector<std::vector<Index>> members(static_cast<std::size_t>(parts));
    for (Index i = 0; i < p.owned; ++i)
        members[part[i]].push_back(i);
    std::vector<int> seen(static_cast<std::size_t>(p.owned), -1); // last part that counted it
    std::vector<int> met(static_cast<std::size_t>(parts), -1);    // last part that met it
    for (int r = 0; r < parts; ++r) {
        auto &s = stats[r];
        s.particles = static_cast<Index>(members[r].size());
        for (const Index i : members[r]) {
            s.weight += 1.0 + static_cast<double>(links.offset[i + 1] - links.offset[i]);
            for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
                const Index j = links.partner[k];
                const Index owner = p.source_of(j);
                ++s.links;
                if (part[owner] == r)
                    continue;
                ++s.cut;
                if (seen[owner] != r) {
                    seen[owner] = r;
                    ++s.halo;
                }
                if (met[part[owner]] != r) {
                    met[part[owner]] = r;
                    ++s.neighbours;
                }
            }
        }
    }
    return stats;
}

template <int Dim>
std::string decomposition_report(const Particles<Dim> &p, const LinkList<Dim> &links, int parts) {
    const auto weights = link_weights(links);
    const auto part = bisect<Dim>(std::span<const Vec<Dim>>(p.position).first(p.owned),
                                  std::span<const double>(weights), parts);
    const auto stats = part_stats(p, links, std::span<const int>(part), parts);
    double largest = 0.0, total = 0.0;
    for (const auto &s : stats)
        largest = std::max(largest, s.weight), total += s.weight;
    std::string out = fmt::format(
        "  decomposition      {} ranks, recursive coordinate bisection weighted by links "
        "(largest / mean weight {:.3f})\n",
        parts, total > 0.0 ? largest / (total / parts) : 1.0);
    out += "    rank  particles       halo        links    links cut  neighbours\n";
    for (int r = 0; r < parts; ++r)
        out +=
            fmt::format("    {:>4}  {:>9}  {:>9}  {:>11}  {:>11}  {:>10}\n", r, stats[r].particles,
                        stats[r].halo, stats[r].links, stats[r].cut, stats[r].neighbours);
    return out;
}

template std::vector<double> link_weights(const LinkList<2> &);
template std::vector<double> link_weights(const LinkList<3> &);
template std::vector<int> bisect<2>(std::span<const Vec<2>>, std::span<const double>, int);
template std::vector<int> bisect<3>(std::span<const Vec<3>>, std::span<const double>, int);
template std::vector<PartStats> part_stats(const Particles<2> &, const LinkList<2> &,
                                           std::span<const int>, int);
template std::vector<PartStats> part_stats(const Particles<3> &, const LinkList<3> &,
                                           std::span<const int>, int);
template std::string decomposition_report(const Particles<2> &, const LinkList<2> &, int);
template std::string decomposition_report(const Particles<3> &, const LinkList<3> &, int);

} // namespace ehm
