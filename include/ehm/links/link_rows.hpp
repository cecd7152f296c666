#pragma once
// Building LinkRows (link_list.hpp): every particle's row of per-link values is made, and
// rows equal bit for bit are stored once. A row is compared whole, by a hash of its bits and
// then exactly, so whether a particle shares depends on its own row alone: the same particle
// gets the same values whichever other particles a rank or thread holds.
//
// `make(i, out)` writes particle i's row (out[k - offset[i]] for its links k) and returns
// false when the particle is singular in the caller's sense (counted and returned). It runs
// in parallel over particles, up to three times per particle.
#include "ehm/links/link_list.hpp"

#include <cstdint>
#include <cstring>
#include <span>
#include <unordered_map>
#include <vector>

namespace ehm {

namespace rows_detail {

// T is doubles without padding (a vector, or a vector and a weight; the caller asserts its
// size): hashed and compared by its bytes, so equal means the same bits.
template <class T> std::uint64_t row_key(const T *row, LinkIndex n) {
    static_assert(sizeof(T) % sizeof(std::uint64_t) == 0, "rows are compared word by word");
    std::uint64_t h = 1469598103934665603ull ^ static_cast<std::uint64_t>(n);
    const auto *bytes = reinterpret_cast<const unsigned char *>(row);
    const std::size_t words = static_cast<std::size_t>(n) * sizeof(T) / sizeof(std::uint64_t);
    for (std::size_t w = 0; w < words; ++w) {
        std::uint64_t bits = 0;
        std::memcpy(&bits, bytes + w * sizeof bits, sizeof bits);
        h = (h ^ bits) * 1099511628211ull;
    }
    return h;
}

template <class T> bool rows_equal(const T *a, const T *b, LinkIndex n) {
    return std::memcmp(a, b, static_cast<std::size_t>(n) * sizeof(T)) == 0;
}

} // namespace rows_detail

template <class T, int Dim, class Make>
Index share_rows(const LinkList<Dim> &links, Index n, const Make &make, LinkRows<T> &rows) {
    const auto count = [&](Index i) { return links.offset[i + 1] - links.offset[i]; };
    // First pass: every particle's row, kept only as a key.
    std::vector<std::uint64_t> key(static_cast<std::size_t>(n));
    Index singular = 0;
#pragma omp parallel reduction(+ : singular)
    {
        std::vector<T> row;
#pragma omp for schedule(static)
        for (Index i = 0; i < n; ++i) {
            row.resize(static_cast<std::size_t>(count(i)));
            singular += make(i, row.data()) ? 0 : 1;
            key[i] = rows_detail::row_key(row.data(), count(i));
        }
    }
    // The first particle of each key stores its row in the pool; the others with the same key
    // share it when their rows are equal (a hash collision keeps a row of its own).
    std::vector<Index> owner(static_cast<std::size_t>(n));
    {
        std::unordered_map<std::uint64_t, Index> first;
        first.reserve(1024);
        for (Index i = 0; i < n; ++i)
            owner[i] = first.emplace(key[i], i).first->second;
    }
    key = {};
    rows.shift.assign(static_cast<std::size_t>(n), 0);
    rows.pool.clear();
    LinkIndex pool = 0;
    const auto allocate = [&](Index i) {
        rows.shift[i] = pool - links.offset[i];
        pool += count(i);
    };
    for (Index i = 0; i < n; ++i)
        if (owner[i] == i)
            allocate(i);
    rows.pool.resize(static_cast<std::size_t>(pool));
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i)
        if (owner[i] == i)
            make(i, rows.pool.data() + (rows.shift[i] + links.offset[i]));
    std::vector<std::uint8_t> own(static_cast<std::size_t>(n), 0);
#pragma omp parallel
    {
        std::vector<T> row;
#pragma omp for schedule(static)
        for (Index i = 0; i < n; ++i) {
            const Index o = owner[i];
            if (o == i)
                continue;
            row.resize(static_cast<std::size_t>(count(i)));
            make(i, row.data());
            if (count(o) == count(i) &&
                rows_detail::rows_equal(row.data(), rows.row(o) + links.offset[o], count(i)))
                rows.shift[i] = rows.shift[o] + links.offset[o] - links.offset[i];
            else
                own[i] = 1;
        }
    }
    for (Index i = 0; i < n; ++i)
        if (own[i])
            allocate(i);
    rows.pool.resize(static_cast<std::size_t>(pool));
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i)
        if (own[i])
            make(i, rows.pool.data() + (rows.shift[i] + links.offset[i]));
    rows.pool.shrink_to_fit();
    return singular;
}

// Makes the rows of the `touched` particles again (their links changed) without disturbing
// the others: a particle whose row may be shared (`alone[i]` = 0) gets a new row of its own at
// the end of the pool, and `alone[i]` = 1 from then on; a row already its own is rewritten in
// place. `touched` holds each particle once. Returns how many touched particles `make` calls
// singular. The pool grows by at most one row per particle over a run.
template <class T, int Dim, class Make>
Index renew_rows(const LinkList<Dim> &links, std::span<const Index> touched, const Make &make,
                 LinkRows<T> &rows, std::vector<std::uint8_t> &alone) {
    LinkIndex pool = static_cast<LinkIndex>(rows.pool.size());
    for (const Index i : touched)
        if (!alone[i]) {
            rows.shift[i] = pool - links.offset[i];
            pool += links.offset[i + 1] - links.offset[i];
            alone[i] = 1;
        }
    rows.pool.resize(static_cast<std::size_t>(pool));
    const auto m = static_cast<Index>(touched.size());
    Index singular = 0;
#pragma omp parallel for schedule(static) reduction(+ : singular)
    for (Index t = 0; t < m; ++t) {
        const Index i = touched[t];
        singular += make(i, rows.pool.data() + (rows.shift[i] + links.offset[i])) ? 0 : 1;
    }
    return singular;
}

} // namespace ehm
