#pragma once
// From a scenario to the solid model: the lattice of the sample, platen layers one horizon
// thick beyond its top and bottom (along y in 2D, z in 3D), dry flaws, links, the TLSPH
// solid with the platens' prescribed velocities and, with a [damage] table, the link fracture
// with each rock particle's strengths (Weibull-distributed when asked, Eq 28), and the contact
// of broken links.
#include "ehm/config/scenario.hpp"
#include "ehm/fracture/link_fracture.hpp"
#include "ehm/geom/lattice.hpp"
#include "ehm/links/link_list.hpp"
#include "ehm/mechanics/solid_model.hpp"

#include <memory>
#include <string>
#include <vector>

namespace ehm {

enum class SolidKind : std::uint8_t { Rock = 0, TopPlaten = 1, BottomPlaten = 2 };

template <int Dim> struct SolidSetup {
    Lattice<Dim> lattice; // the sample, extended by the platen layers
    Box<Dim> sample;      // the rock alone
    std::vector<Slot<Dim>> slots;
    Particles<Dim> particles;
    LinkList<Dim> links;
    std::vector<SolidKind> kind;
    std::vector<double> damage;
    std::unique_ptr<SolidModel<Dim>> solid;
    std::unique_ptr<LinkFracture<Dim>> fracture; // null: elastic, unbreakable
    // Contact of broken links and of links cut by closed flaws (damage.broken_links =
    // "contact", with [damage] or a closed flaw) and of the rock with contact platens
    // (loading.platens.interface = "contact"); null: none.
    std::unique_ptr<LinkContact<Dim>> contact;
    std::vector<LinkIndex> platen_cuts; // rock-platen links replaced by contacts
    std::vector<std::uint8_t> body;     // with contact platens: 0 rock, 1 platen; else empty
    double damage_length = 0.0;                  // links longer than this are not counted in D
    LinkIndex cut_links = 0;                     // cut by flaws
    int platen_layers = 0;                       // rows of each platen
    bool bottom_platen = false; // a bottom platen exists (the lattice starts below the sample)
    Index rock_particles = 0;
    std::vector<std::string> warnings;

    [[nodiscard]] static constexpr int up() { return Dim - 1; } // the loading axis
};

template <int Dim> std::unique_ptr<SolidSetup<Dim>> build_solid(const Scenario &sc);

} // namespace ehm
