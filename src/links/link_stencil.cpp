#include "ehm/links/link_stencil.hpp"

#include <unordered_map>

namespace ehm {

template <int Dim> Index LinkStencil<Dim>::on_stencil() const {
    Index n = 0;
    for (const auto &r : runs)
        n += r.last - r.first;
    return n;
}

template <int Dim> void LinkStencil<Dim>::make_runs() {
    runs.clear();
    others.clear();
    const auto owned = static_cast<Index>(member.size());
    for (Index i = 0; i < owned;) {
        Index j = i;
        while (j < owned && member[j])
            ++j;
        if (j - i >= min_run) {
            runs.push_back({i, j});
        } else {
            for (Index k = i; k < j; ++k)
                others.push_back(k);
        }
        if (j < owned && (foreign.empty() || !foreign[j]))
            others.push_back(j);
        i = j + 1;
    }
}

template <int Dim> void LinkStencil<Dim>::keep_only(std::span<const Index> kept) {
    std::vector<std::uint8_t> keep(member.size(), 0);
    for (const Index i : kept)
        keep[i] = 1;
    if (foreign.empty())
        foreign.assign(member.size(), 0);
    for (std::size_t i = 0; i < member.size(); ++i)
        if (!keep[i])
            foreign[i] = 1, member[i] = 0;
    make_runs();
}

namespace {

// The particle's pattern: link count, row and partner offsets, hashed; 0 when a partner is a
// ghost (never on a stencil).
template <int Dim>
std::uint64_t pattern_key(const LinkList<Dim> &links, Index owned, std::span<const LinkIndex> shift,
                          Index i) {
    const LinkIndex k0 = links.offset[i], k1 = links.offset[i + 1];
    std::uint64_t h = 1469598103934665603ull;
    const auto mix = [&](std::uint64_t v) { h = (h ^ v) * 1099511628211ull; };
    mix(static_cast<std::uint64_t>(k1 - k0));
    mix(static_cast<std::uint64_t>(shift[i] + k0)); // where its row starts
    for (LinkIndex k = k0; k < k1; ++k) {
        if (links.partner[k] >= owned)
            return 0;
        mix(static_cast<std::uint64_t>(links.partner[k] - i));
    }
    return h == 0 ? 1 : h;
}

template <int Dim>
bool on_pattern(const LinkList<Dim> &links, std::span<const LinkIndex> shift, Index i, Index model,
                Index owned, std::span<const double> volume, double v0) {
    const LinkIndex n = links.offset[model + 1] - links.offset[model];
    if (links.offset[i + 1] - links.offset[i] != n ||
        shift[i] + links.offset[i] != shift[model] + links.offset[model])
        return false;
    for (LinkIndex s = 0; s < n; ++s) {
        const Index j = links.partner[links.offset[i] + s];
        if (j >= owned || j - i != links.partner[links.offset[model] + s] - model ||
            volume[j] != v0)
            return false;
    }
    return true;
}

// Members whose partners are members too.
template <int Dim>
std::vector<std::uint8_t> with_member_partners(const LinkList<Dim> &links,
                                               const std::vector<std::uint8_t> &member) {
    const auto owned = static_cast<Index>(member.size());
    std::vector<std::uint8_t> inner(member.size(), 0);
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < owned; ++i) {
        bool all = member[i] != 0;
        for (LinkIndex k = links.offset[i]; all && k < links.offset[i + 1]; ++k)
            all = member[links.partner[k]] != 0; // members have owned partners only
        inner[i] = all;
    }
    return inner;
}

} // namespace

template <int Dim>
LinkStencil<Dim> find_stencil(const LinkList<Dim> &links, Index owned,
                              std::span<const double> volume, std::span<const LinkIndex> shift,
                              bool partners_too, Index min_run) {
    LinkStencil<Dim> st;
    st.min_run = min_run;
    st.member.assign(static_cast<std::size_t>(owned), 0);
    if (!shift.empty() && owned > 0) {
        std::vector<std::uint64_t> key(static_cast<std::size_t>(owned));
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < owned; ++i)
            key[i] = pattern_key(links, owned, shift, i);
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
            st.model = model;
            st.volume = volume[links.partner[links.offset[model]]];
            for (LinkIndex k = links.offset[model]; k < links.offset[model + 1]; ++k)
                st.delta.push_back(links.partner[k] - model);
#pragma omp parallel for schedule(static)
            for (Index i = 0; i < owned; ++i)
                st.member[i] = key[i] == key[model] &&
                               on_pattern(links, shift, i, model, owned, volume, st.volume);
            if (partners_too)
                st.member = with_member_partners(links, st.member);
        }
    }
    st.make_runs();
    return st;
}

template <int Dim>
LinkStencil<Dim> find_stencil(const LinkList<Dim> &links, Index owned,
                              std::span<const double> volume, Index min_run) {
    auto st = find_stencil(links, owned, volume, std::span<const LinkIndex>(links.grad.shift),
                           false, min_run);
    if (st.model >= 0)
        for (LinkIndex k = links.offset[st.model]; k < links.offset[st.model + 1]; ++k)
            st.grad.push_back(links.grad(st.model, k));
    return st;
}

template <int Dim>
void leave_stencil(LinkStencil<Dim> &st, const LinkList<Dim> &links, std::span<const Index> touched,
                   bool partners_too) {
    bool changed = false;
    for (const Index i : touched) {
        changed |= st.member[i] != 0;
        st.member[i] = 0;
        if (!partners_too)
            continue;
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const Index j = links.partner[k];
            if (j < static_cast<Index>(st.member.size())) {
                changed |= st.member[j] != 0;
                st.member[j] = 0;
            }
        }
    }
    if (changed)
        st.make_runs();
}

template struct LinkStencil<2>;
template struct LinkStencil<3>;
template LinkStencil<2> find_stencil(const LinkList<2> &, Index, std::span<const double>,
                                     std::span<const LinkIndex>, bool, Index);
template LinkStencil<3> find_stencil(const LinkList<3> &, Index, std::span<const double>,
                                     std::span<const LinkIndex>, bool, Index);
template LinkStencil<2> find_stencil(const LinkList<2> &, Index, std::span<const double>, Index);
template LinkStencil<3> find_stencil(const LinkList<3> &, Index, std::span<const double>, Index);
template void leave_stencil(LinkStencil<2> &, const LinkList<2> &, std::span<const Index>, bool);
template void leave_stencil(LinkStencil<3> &, const LinkList<3> &, std::span<const Index>, bool);

} // namespace ehm
