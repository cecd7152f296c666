#pragma once
// The particle set: reference positions and volumes, owned particles first and ghost
// particles after them. A ghost is a mirror image of an owned particle across one or more
// walls; its values are a fixed affine function of its source's (see boundary/ghosts.hpp),
// which is the same gather-then-copy shape an MPI halo exchange will have.
#include "ehm/core/types.hpp"

#include <array>
#include <vector>

namespace ehm {

struct GhostImage {
    Index source = 0;      // owned particle it mirrors
    std::uint8_t flip = 0; // bit d set: reflected across a wall normal to axis d
    double sign = 1.0;     // head_g = sign * head_source + offset
    double offset = 0.0;   // in head units (m); nonzero for fixed-pressure edges
};

template <int Dim> struct Particles {
    Index owned = 0;
    std::vector<Vec<Dim>> position; // reference configuration X
    std::vector<double> volume;
    std::vector<std::array<int, Dim>> cell; // lattice index of owned particles
    std::vector<GhostImage> ghost;          // one per ghost, ghost k is particle owned + k

    [[nodiscard]] Index size() const { return static_cast<Index>(position.size()); }
    [[nodiscard]] Index ghosts() const { return size() - owned; }
    // The owned particle whose values particle j carries: j itself, or a ghost's source.
    [[nodiscard]] Index source_of(Index j) const {
        return j < owned ? j : ghost[static_cast<std::size_t>(j - owned)].source;
    }
};

} // namespace ehm
