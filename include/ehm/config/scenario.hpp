#pragma once
// A validated scenario in SI units. Independent of the dimension: points carry three
// coordinates, of which the first `dimension` are used.
#include "ehm/core/error.hpp"
#include "ehm/seepage/linear_solver_choice.hpp"
#include "ehm/seepage/seepage_scheme.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <toml++/toml.h>
#include <vector>

namespace ehm {

using Point3 = std::array<double, 3>;

enum class Edge { Left, Right, Bottom, Top, Front, Back };
// Axis and side of an edge: left/right = x, bottom/top = y in 2D; in 3D front/back = y and
// bottom/top = z, so that "top" is always the loading direction.
int edge_axis(Edge e, int dimension);
bool edge_is_high(Edge e);
const char *edge_name(Edge e);

struct PressureBoundary {
    bool is_edge = false;
    Edge edge = Edge::Left;
    Point3 box_lo{}, box_hi{};
    double pressure = 0.0;
    SourcePlace place;
};

struct FlawSpec {
    bool circle = false; // a circular hole of `radius` instead of a slot
    double radius = 0.0;
    Point3 center{};
    double length = 0.0;
    double width{}; // defaults: the schema's (read_scenario)
    double angle{};
    std::optional<double> depth;          // 3D: extent along y
    std::optional<double> water_pressure; // a reservoir slot when set
    double water_ramp = 0.0;              // s; the pressure rises smoothly over this time
    SourcePlace place;
};

struct ProbeSpec {
    std::string name;
    Point3 at{};
};

struct LineSpec {
    std::string name;
    Point3 from{}, to{};
    int points{}; // default: the schema's (read_scenario)
};

enum class Integration { Explicit, Implicit, Steady };

// A member whose key has a default in the schema (schema_keys.cpp) has none here ({}):
// read_scenario sets it from the scenario or that default, so each default is written once
// and scenario.resolved.toml echoes what runs. Members of a section the scenario does not have
// ([hydraulics], [material] and the solid's tables) are left at {} and are not used.
struct Scenario {
    std::string source; // file the scenario came from
    // The document as read, overrides applied, before defaults: loading it again gives this
    // scenario (kept in checkpoints, so that a folder alone can be resumed).
    std::string document;
    std::string name;
    int dimension{};
    unsigned long seed{};

    Point3 box_lo{}, box_hi{};
    double spacing = 0.0;
    SourcePlace spacing_place;
    double horizon{}; // in spacings

    struct Hydraulics {
        double permeability = 0.0;     // kappa_s, m/s
        double specific_storage = 0.0; // S, 1/m (resolved from "auto")
        double rock_compressibility{}, water_compressibility{}, porosity{};
        double initial_pressure{};
        double aperture{}, viscosity{};
        double c1{}, c2{}; // damage_thresholds
        double biot_coefficient{};     // alpha of Eq 13 (coupled runs)
        // Eqs 20-22: kappa_t(D) exp(a sigma'_m / H'); a = 0 (the default) leaves it alone.
        double stress_permeability_a = 0.0, stress_permeability_modulus = 0.0;
        SourcePlace stress_permeability_place; // where Eq 20 was asked for
        std::vector<PressureBoundary> boundaries;
    } hydraulics;

    std::vector<FlawSpec> flaws;

    bool has_hydraulics = false; // [hydraulics]: the seepage model runs
    bool has_material = false;   // [material]: the solid model runs
    // Both: the hydro-mechanical coupling (coupling/hydro_coupling.hpp).
    [[nodiscard]] bool coupled() const { return has_hydraulics && has_material; }

    struct Coupling {
        bool osmotic_force{}; // Eq 16 on the skeleton
        bool biot_source{};   // -alpha d(tr e)/dt / S in the seepage (full Biot)
        // Flaw water: true = a traction on the flaw faces (the complete Biot condition);
        // false = "pore_pressure", only through the rock's pore pressure (paper Eqs 13-16, 27).
        bool flaw_traction{};
    } coupling;

    struct Material {
        double density = 0.0, young = 0.0, poisson = 0.0;
        std::optional<double> tensile_strength, cohesion; // means, Pa
        double friction_angle{};                          // rad
        std::optional<double> weibull_shape;              // omega; unset = homogeneous
        unsigned long weibull_seed{};
    } material;

    struct Damage {
        bool enabled = false; // a [damage] table exists
        bool nearest{};       // mechanical links limited to the nearest ring
        bool tension{}, shear{};
        double tip_radius{}; // spacings
        long initiation_links{};
        bool contact{};                         // broken_links = "contact"
        std::optional<double> contact_friction; // rad; unset = material.friction_angle
        std::optional<double> contact_modulus;  // Pa; unset = "auto" (the P-wave modulus)
        double contact_shear_ratio{};           // k_t / k_n
    } damage;

    struct Mechanics {
        bool plane_stress{};
        double alpha{}, beta{};
        double hourglass{};
        double damping{};
        std::optional<double> dt;
        SourcePlace dt_place;
    } mechanics;

    struct Support {
        Point3 lo{}, hi{};
        std::uint8_t mask = 0; // bit d: velocity component d held at zero
        SourcePlace place;
    };
    std::vector<Support> supports;
    // A normal pressure on a sample edge (positive inward), rising over `ramp` when > 0.
    struct Traction {
        Edge edge = Edge::Top;
        double pressure = 0.0;
        double ramp = 0.0;
        SourcePlace place, edge_place;
    };
    std::vector<Traction> tractions;
    Point3 initial_velocity{};
    Point3 body_force{};

    struct Platens {
        std::optional<double> top, bottom; // velocity along the loading axis; unset = no platen
        bool lateral_fixed{};
        double ramp{}; // s; the velocities rise smoothly from 0 over this time
        // "contact": the rock's end rows are free surfaces pressed by the platen through
        // contacts (compression only); "bonded": platen and rock share links.
        bool contact{};
        double friction_angle{}; // rad; of the platen contacts
        [[nodiscard]] bool any() const { return top.has_value() || bottom.has_value(); }
    } platens;

    struct Seepage {
        SeepageScheme scheme{};
        Integration integration{};
        SourcePlace integration_place;
        std::optional<double> dt;
        SourcePlace dt_place;
        double dt_growth{};
        std::optional<double> dt_max;
        double tolerance{};
        LinearSolver linear_solver{};
        SourcePlace linear_solver_place;
        PetscPreconditioner preconditioner{};
    } seepage;

    std::optional<double> end_time;
    std::optional<long> steps;

    struct Output {
        std::vector<double> times;
        std::optional<long> every_steps;
        std::optional<double> every_time;
        std::vector<std::string> fields;
        bool images{};
        std::vector<LineSpec> lines;
        std::vector<ProbeSpec> probes;
        long checkpoint_every = 0; // steps; 0 = no checkpoints
        long checkpoint_keep{};
    } output;

    toml::table resolved;               // every value after defaults and overrides, in SI
    std::vector<std::string> overrides; // the --set assignments, in order
};

// toml++ does not keep the source of a copied node, so an error about a --set value has an
// empty place: this names the --set it came from (the one whose key the message names).
InputError locate_override_error(const InputError &e, const std::string &source,
                                 const std::vector<std::string> &overrides);

// Validates the document against the schema and the cross-key rules (regions inside the
// sample, thresholds ordered, ...). Throws InputError with the place of the offending key.
Scenario read_scenario(const toml::table &doc, const std::string &source);

// Loads FILE, applies the overrides, and reads it.
Scenario load_scenario(const std::string &path, const std::vector<std::string> &overrides);
// The same for a scenario given as text; `source_name` stands for the file in messages.
Scenario load_scenario_text(const std::string &text, const std::string &source_name,
                            const std::vector<std::string> &overrides);

// Damaged-domain permeability kappa_d = rho_w g b0^2 / (12 eta) (Eq 5, guide: eta dynamic).
double damaged_permeability(const Scenario::Hydraulics &h);

} // namespace ehm
