#include "ehm/io/checkpoint_pieces.hpp"

#include "ehm/core/error.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <map>

namespace ehm::io {
namespace {

constexpr const char *ranges_suffix = "@ranges";
constexpr const char *entries_suffix = "@entries";

bool ends_with(const std::string &s, const std::string &tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The entries [first, first + count) of a section that a rank's piece holds, adjacent
// ranges joined.
std::vector<std::uint64_t> ranges_of(const DistributedSection &d, std::size_t entries, bool tail) {
    const auto &r = d.rows;
    const auto w = static_cast<std::uint64_t>(d.width);
    std::vector<std::uint64_t> out;
    if (entries == 0) // an array the run does not use (no Biot source: no volumes seen)
        return out;
    auto add = [&](std::uint64_t first, std::uint64_t count) {
        if (count == 0)
            return;
        if (!out.empty() && out[out.size() - 2] + out.back() == first)
            out.back() += count;
        else
            out.insert(out.end(), {first, count});
    };
    if (r.items) {
        for (const Index q : r.items()) {
            if (std::uint64_t(q + 1) * w > entries)
                throw RunError(fmt::format("checkpoint: section '{}' has {} values, item {} "
                                           "needs {}",
                                           d.name, entries, q, std::uint64_t(q + 1) * w));
            add(std::uint64_t(q) * w, w);
        }
        return out;
    }
    for (const Index i : r.mine) {
        const auto a = r.offsets.empty() ? std::uint64_t(i) : std::uint64_t(r.offsets[i]);
        const auto b = r.offsets.empty() ? std::uint64_t(i + 1) : std::uint64_t(r.offsets[i + 1]);
        add(a * w, (b - a) * w);
    }
    const auto rows_end =
        w * (r.offsets.empty() ? std::uint64_t(r.particles) : std::uint64_t(r.offsets.back()));
    if (rows_end > entries)
        throw RunError(fmt::format("checkpoint: section '{}' has {} values, its rows need {}",
                                   d.name, entries, rows_end));
    if (tail)
        add(rows_end, entries - rows_end);
    return out;
}

const DistributedSection *find(std::span<const DistributedSection> distributed,
                               const std::string &name) {
    for (const auto &d : distributed)
        if (d.name == name)
            return &d;
    return nullptr;
}

} // namespace

CheckpointWriter checkpoint_piece(const CheckpointWriter &whole,
                                  std::span<const DistributedSection> distributed, int rank) {
    CheckpointWriter piece;
    for (const auto &s : whole.sections()) {
        const auto *d = find(distributed, s.name);
        if (!d)
            continue;
        const auto ranges = ranges_of(*d, s.count, rank == 0);
        std::string bytes;
        for (std::size_t k = 0; k < ranges.size(); k += 2)
            bytes.append(s.bytes, ranges[k] * s.size, ranges[k + 1] * s.size);
        piece.add_bytes(s.name, s.size, bytes.size() / s.size, bytes.data());
        piece.add<std::uint64_t>(s.name + ranges_suffix, ranges);
    }
    return piece;
}

CheckpointWriter checkpoint_manifest(const CheckpointWriter &whole,
                                     std::span<const DistributedSection> distributed,
                                     std::span<const std::uint32_t> piece_crcs) {
    CheckpointWriter manifest;
    for (const auto &s : whole.sections()) {
        if (find(distributed, s.name))
            manifest.add_value<std::uint64_t>(s.name + entries_suffix, s.count);
        else
            manifest.add_bytes(s.name, s.size, s.count, s.bytes.data());
    }
    manifest.add_value<std::uint32_t>("pieces", static_cast<std::uint32_t>(piece_crcs.size()));
    manifest.add<std::uint32_t>("piece_crc", piece_crcs);
    return manifest;
}

std::filesystem::path pieces_folder(const std::filesystem::path &manifest) {
    auto folder = manifest;
    return folder.replace_extension(".pieces");
}

std::filesystem::path piece_path(const std::filesystem::path &manifest, int rank) {
    return pieces_folder(manifest) / fmt::format("rank_{:04d}.ckpt", rank);
}

void CheckpointReader::merge_pieces() {
    if (!has("pieces"))
        return;
    const auto count = value<std::uint32_t>("pieces");
    const auto crcs = get<std::uint32_t>("piece_crc");
    if (crcs.size() != count || count == 0)
        fail("piece_crc", fmt::format("lists {} pieces, the manifest says {}", crcs.size(), count));
    struct Whole {
        Section section;
        std::vector<char> covered;
        bool seen = false; // in a piece: its value size is known
    };
    std::map<std::string, Whole> merged;
    for (const auto &[name, s] : sections_)
        if (ends_with(name, entries_suffix))
            merged[name.substr(0, name.size() - std::string(entries_suffix).size())];
    for (std::uint32_t r = 0; r < count; ++r) {
        const auto path = piece_path(path_, static_cast<int>(r));
        const auto piece = [&] {
            try {
                return CheckpointReader(path);
            } catch (const RunError &e) { // missing or damaged: say whose piece it is
                throw RunError(fmt::format("{}, a piece of {}", e.what(), path_.string()));
            }
        }();
        if (piece.crc() != crcs[r])
            throw RunError(fmt::format("checkpoint {}: its piece {} belongs to another "
                                       "checkpoint (checksum {:08x}, the manifest's {:08x})",
                                       path_.string(), path.string(), piece.crc(), crcs[r]));
        for (const auto &[name, s] : piece.sections_) {
            if (ends_with(name, ranges_suffix))
                continue;
            const auto it = merged.find(name);
            if (it == merged.end())
                piece.fail(name, "is not a distributed section of its manifest");
            auto &whole = it->second;
            const auto entries = value<std::uint64_t>(name + entries_suffix);
            if (!whole.seen) {
                whole.seen = true;
                whole.section.size = s.size;
                whole.section.count = entries;
                whole.section.bytes.assign(entries * s.size, '\0');
                whole.covered.assign(entries, 0);
            }
            if (whole.section.size != s.size)
                piece.fail(name, fmt::format("holds {}-byte values, another piece {}", s.size,
                                             whole.section.size));
            const auto ranges = piece.get<std::uint64_t>(name + ranges_suffix);
            std::uint64_t at = 0;
            for (std::size_t k = 0; k + 1 < ranges.size(); k += 2) {
                const auto first = ranges[k], n = ranges[k + 1];
                if (first > entries || n > entries - first || n > s.count - at)
                    piece.fail(name, "has a range outside the section");
                for (auto e = first; e < first + n; ++e) {
                    if (whole.covered[e])
                        piece.fail(name, fmt::format("repeats entry {}", e));
                    whole.covered[e] = 1;
                }
                whole.section.bytes.replace(first * s.size, n * s.size, s.bytes, at * s.size,
                                            n * s.size);
                at += n;
            }
            if (ranges.size() % 2 != 0 || at != s.count)
                piece.fail(name, "has values its ranges do not place");
        }
    }
    for (auto &[name, whole] : merged) {
        const auto entries = value<std::uint64_t>(name + entries_suffix);
        if (!whole.seen || std::count(whole.covered.begin(), whole.covered.end(), 1) !=
                               static_cast<std::ptrdiff_t>(entries))
            fail(name, fmt::format("is not covered by the {} pieces", count));
        sections_[name] = std::move(whole.section);
    }
    pieces_ = static_cast<int>(count);
}

} // namespace ehm::io
