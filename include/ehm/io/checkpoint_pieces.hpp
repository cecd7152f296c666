#pragma once
// A distributed run's checkpoint: one piece per rank and a manifest, so that no rank writes
// the whole state and a run resumes on any rank count.
//
//   checkpoints/step_N.ckpt                the manifest, written by rank 0 after every piece
//   checkpoints/step_N.pieces/rank_R.ckpt  rank R's piece, written by rank R
//
// A piece holds the distributed sections' entries of its rank's particles (a particle's row,
// or its links for an array over links), each with the ranges of entries it covers
// ("<name>@ranges", pairs of first entry and count). The manifest holds every other section
// (scalars, texts, logs, curves: the same on every rank), each distributed section's length
// ("<name>@entries"), the number of pieces and each piece's CRC-32, so a piece of another
// run or step is recognised. Its reader (CheckpointReader) reads the pieces and gives every
// section whole; the ranges must cover each section exactly once.
#include "ehm/core/types.hpp"
#include "ehm/io/checkpoint.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace ehm::io {

// The rows of a kept array that one rank writes into its piece: its particles (ascending),
// out of `particles`, and for an array over links their offsets (the links of particle i are
// offsets[i] .. offsets[i + 1], offsets.size() = particles + 1). Entries after the last
// particle's (a mirror's ghosts) go with rank 0's piece. particles = 0: not distributed.
// An array of items that come and go (contact slots) gives its rank's items when it is
// saved instead (`items`, ascending; every item is some rank's, so there is no tail).
struct KeptRows {
    std::span<const Index> mine;
    Index particles = 0;
    std::span<const std::int64_t> offsets;
    std::function<std::vector<Index>()> items;

    [[nodiscard]] bool distributed() const { return particles > 0 || items; }
};

// A section of the whole checkpoint that goes into the pieces, `width` values per entry
// (the doubles of a matrix).
struct DistributedSection {
    std::string name;
    KeptRows rows;
    int width = 1;
};

// Rank `rank`'s piece of `whole` (rank 0's also takes the tails).
CheckpointWriter checkpoint_piece(const CheckpointWriter &whole,
                                  std::span<const DistributedSection> distributed, int rank);
// The manifest of `whole` whose pieces have these CRC-32s, in rank order.
CheckpointWriter checkpoint_manifest(const CheckpointWriter &whole,
                                     std::span<const DistributedSection> distributed,
                                     std::span<const std::uint32_t> piece_crcs);

// The folder of a manifest's pieces (step_N.pieces beside step_N.ckpt), and rank R's piece.
std::filesystem::path pieces_folder(const std::filesystem::path &manifest);
std::filesystem::path piece_path(const std::filesystem::path &manifest, int rank);

} // namespace ehm::io
