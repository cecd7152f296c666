#include "ehm/links/link_stencil.hpp"

#include <unordered_map>

namespace ehm {

template <int Dim> Index LinkStencil<Dim>::on_stencil() const {
    Index n = 0;
    for (const auto &r : runs)
        n += r.last - r.first;
    return n;
}

namespace {

// The particle's pattern: link count, gradient row and partner offsets, hashed; 0 when a
// partner is a ghost (never on a stencil).
template <int Dim> std::uint64_t pattern_key(const LinkList<Dim> &links, Index owned, Index i) {
    const LinkIndex k0 = links.offset[i], k1 = links.offset[i + 1];
    std::uint64_t h = 1469598103934665603ull;
    const auto mix = [&](std::uint64_t v) { h = (h ^ v) * 1099511628211ull; };
    mix(static_cast<std::uint64_t>(k1 - k0));
    mix(static_cast<std::uint64_t>(links.grad.shift[i] + k0)); // where its row starts
    for (LinkIndex k = k0; k < k1; ++k) {
        if (links.partner[k] >= owned)
            return 0;
        mix(static_cast<std::uint64_t>(links.partner[k] - i));
    }
    return h == 0 ? 1 : h;
}

template <int Dim>
bool on_pattern(const LinkList<Dim> &links, Index i, Index model, Index owned,
                std::span<const double> volume, double v0) {
    const LinkIndex n = links.offset[model + 1] - links.offset[model];
    if (links.offset[i + 1] - links.offset[i] != n ||
        links.grad.row(i) + links.offset[i] != links.grad.row(model) + links.offset[model])
        return false;
    for (LinkIndex s = 0; s < n; ++s) {
        const Index j = links.partner[links.offset[i] + s];
        if (j >= owned || j - i != links.partner[links.offset[model] + s] - model ||
            volume[j] != v0)
            return false;
    }
    return true;
}

} // namespace

template <int Dim>
LinkStencil<Dim> find_stencil(const LinkList<Dim> &links, Index owned,
                              std::span<const double> volume, Index min_run) {
    LinkStencil<Dim> st;
    std::vector<std::uint8_t> regular(static_cast<std::size_t>(owned), 0);
    if (!links.grad.empty() && owned > 0) {
        std::vector<std::uint64_t> key(static_cast<std::size_t>(owned));
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < owned; ++i)
            key[i] = pattern_key(links, owned, i);
        // The most common key; ties go to the one met first (the same on every thread count).
        std::unordered_map<std::uint64_t, std::pair<Index, Index>> seen; // key -> (count, first)
        Index model = -1, best = 0;
        for (Index i = 0; i < owned; ++i) {
            if (key[i] == 0)
                continue;
            auto &e = seen.try_emplace(key[i], 0, i).first->second;
            if (++e.first > best || (e.first == best && e.second < model)) {
                best = e.first;
                model = e.second;
            }
        }
        if (model >= 0) {
            st.volume = volume[links.partner[links.offset[model]]];
            for (LinkIndex k = links.offset[model]; k < links.offset[model + 1]; ++k) {
                st.delta.push_back(links.partner[k] - model);
                st.grad.push_back(links.grad(model, k));
            }
#pragma omp parallel for schedule(static)
            for (Index i = 0; i < owned; ++i)
                regular[i] =
                    key[i] == key[model] && on_pattern(links, i, model, owned, volume, st.volume);
        }
    }
    for (Index i = 0; i < owned;) {
        Index j = i;
        while (j < owned && regular[j])
            ++j;
        if (j - i >= min_run) {
            st.runs.push_back({i, j});
        } else {
            for (Index k = i; k < j; ++k)
                st.others.push_back(k);
        }
        if (j < owned)
            st.others.push_back(j);
        i = j + 1;
    }
    return st;
}

template struct LinkStencil<2>;
template struct LinkStencil<3>;
template LinkStencil<2> find_stencil(const LinkList<2> &, Index, std::span<const double>, Index);
template LinkStencil<3> find_stencil(const LinkList<3> &, Index, std::span<const double>, Index);

} // namespace ehm
