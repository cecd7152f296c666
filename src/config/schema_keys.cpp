// The declaration of every scenario key. Keep this the only list: docs/scenario.md is
// generated from it (`ehmsph schema`), and a test checks the two agree.
#include "ehm/config/schema.hpp"

namespace ehm {
namespace {

using K = KeyKind;
using R = Range;

constexpr KeySpec keys[] = {
    {"name", K::String, "", "", "Scenario name; the default output folder is out/<name>.", true},
    {"dimension", K::Integer, "", "2", "2 or 3.", false, R::Positive, "2|3"},
    {"seed", K::Integer, "", "1", "Seed of the scenario's random generator.", false,
     R::NonNegative},

    {"domain", K::Table, "", "", "The sample: a box filled with a square (cubic) lattice.", true},
    {"domain.box", K::Box, "m", "", "Lower and upper corners of the sample.", true},
    {"domain.spacing", K::Quantity, "m", "",
     "Lattice spacing dx; particle centres at lo + (i + 1/2) dx.", true, R::Positive},
    {"domain.horizon", K::Number, "", "3.015", "Kernel support radius delta, in spacings (> 1).",
     false, R::Positive},

    {"hydraulics", K::Table, "", "",
     "Pore water and its flow through the links (paper section 2). With [material] too, the run "
     "is hydro-mechanically coupled (paper section 3.3)."},
    {"hydraulics.permeability", K::QuantityAuto, "m/s", "",
     "Intact (storage-domain) permeability kappa_s; \"auto\" = Eq 5 from flaw_density and "
     "aperture.",
     true, R::NonNegative},
    {"hydraulics.flaw_density", K::Quantity, "1/m", "0",
     "lambda of Eq 5: natural fractures per unit length, used when permeability = \"auto\".", false,
     R::NonNegative},
    {"hydraulics.specific_storage", K::QuantityAuto, "1/m", "\"auto\"",
     "S; \"auto\" = rho_w g (alpha + n beta) (Eq 1).", false, R::Positive},
    {"hydraulics.rock_compressibility", K::Quantity, "1/Pa", "2.1e-10",
     "alpha in S = rho_w g (alpha + n beta).", false, R::NonNegative},
    {"hydraulics.water_compressibility", K::Quantity, "1/Pa", "4.76e-10",
     "beta in S = rho_w g (alpha + n beta).", false, R::NonNegative},
    {"hydraulics.porosity", K::Number, "", "0.05", "n, the porosity.", false, R::Fraction},
    {"hydraulics.initial_pressure", K::Quantity, "Pa", "0",
     "Pore pressure everywhere at t = 0 (reservoirs excepted).", false},
    {"hydraulics.aperture", K::Quantity, "m", "2.5e-5",
     "b0, the crack aperture giving the damaged-domain permeability kappa_d = rho_w g b0^2 / (12 "
     "eta) (Eq 5).",
     false, R::NonNegative},
    {"hydraulics.viscosity", K::Quantity, "Pa*s", "1e-3", "eta, dynamic viscosity of water.", false,
     R::Positive},
    {"hydraulics.damage_thresholds", K::NumberList, "", "[0.0, 0.5]",
     "c1, c2 of Eq 6: psi_d = (D - c1)/(c2 - c1), clamped to [0, 1].", false},
    {"hydraulics.biot_coefficient", K::Number, "", "1.0",
     "alpha of Eq 13: the share of the pore pressure in the total stress (coupled runs).", false,
     R::Fraction},
    {"hydraulics.stress_permeability", K::Table, "", "",
     "Eqs 20-22 (coupled runs): the permeability follows the skeleton's mean effective "
     "stress, kappa_t(D) exp(a sigma'_m / H'), tension positive (compression closes the "
     "pores)."},
    {"hydraulics.stress_permeability.a", K::Number, "", "",
     "a of Eq 20 (0 disables the stress dependence).", true},
    {"hydraulics.stress_permeability.biot_modulus", K::Quantity, "Pa", "", "H' of Eq 20.", true,
     R::Positive},
    {"hydraulics.boundaries", K::TableArray, "", "",
     "Fixed-pressure boundaries; edges not listed are no-flow walls (mirror ghosts)."},
    {"hydraulics.boundaries[].where", K::Table, "", "",
     "Where: { box = [[..],[..]] } (particles inside are held) or { edge = \"left\" } (the edge "
     "line is held).",
     true},
    {"hydraulics.boundaries[].where.box", K::Box, "m", "",
     "Particles whose centres lie in this box are fixed-pressure reservoirs."},
    {"hydraulics.boundaries[].where.edge", K::String, "", "",
     "A sample edge held at the pressure (antisymmetric mirror ghosts).", false, R::Any,
     "left|right|bottom|top|front|back"},
    {"hydraulics.boundaries[].pressure", K::Quantity, "Pa", "", "The held pore pressure.", true},

    {"material", K::Table, "", "", "The rock skeleton (paper section 3, Tables 3-5)."},
    {"material.density", K::Quantity, "kg/m3", "", "rho0, reference density.", true, R::Positive},
    {"material.young_modulus", K::Quantity, "Pa", "", "E.", true, R::Positive},
    {"material.poisson_ratio", K::Number, "", "", "nu, in (-1, 0.5).", true},
    {"material.tensile_strength", K::Quantity, "Pa", "",
     "Mean tensile strength sigma_t of the links (paper 3.4); needed by the tension criterion.",
     false, R::Positive},
    {"material.cohesion", K::Quantity, "Pa", "",
     "Mean cohesion c of the Mohr-Coulomb criterion (Eq 25); needed by the shear criterion.", false,
     R::Positive},
    {"material.friction_angle", K::Quantity, "rad", "0.5235987755982988",
     "Internal friction angle phi of Eq 25 (default 30 deg; the paper's tables give none).", false,
     R::NonNegative},
    {"material.weibull", K::Table, "", "",
     "Weibull heterogeneity (Eq 28): each rock particle draws its tensile strength and cohesion; "
     "the values above are the means. Omit for a homogeneous sample."},
    {"material.weibull.shape", K::Number, "", "", "omega, the homogeneity index (paper: 10).", true,
     R::Positive},
    {"material.weibull.seed", K::Integer, "", "1",
     "Seed of the draw; the same seed gives the same sample on any thread count.", false,
     R::NonNegative},

    {"damage", K::Table, "", "",
     "Fracture by breaking links (paper 3.4). Without this table the solid never breaks."},
    {"damage.links", K::String, "", "\"all\"",
     "all: every link within the horizon carries force and can break; nearest: the mechanical "
     "links are the nearest ring only (|X_ij| < 1.5 dx; paper Fig 12), the seepage keeps all.",
     false, R::Any, "all|nearest"},
    {"damage.criteria", K::StringList, "", "[\"tension\", \"shear\"]",
     "Which criteria break links: maximum principal stress (tension), Mohr-Coulomb (shear).", false,
     R::Any, "tension|shear"},
    {"damage.broken_links", K::String, "", "\"contact\"",
     "What a broken rock-rock link (or one cut by a closed, zero-width flaw) does: contact = "
     "compression-only normal force and Coulomb friction while the pair is closed (PFC/GPD, "
     "docs/model.md); free = nothing (Eq 27 as written).",
     false, R::Any, "contact|free"},
    {"damage.contact", K::Table, "", "", "The contact of broken links (broken_links = contact)."},
    {"damage.contact.friction_angle", K::Quantity, "rad", "",
     "Residual friction angle phi_r of the contacts; default material.friction_angle.", false,
     R::NonNegative},
    {"damage.contact.stiffness", K::QuantityAuto, "Pa", "\"auto\"",
     "P-wave modulus that a fully broken, closed lattice carries; auto = the intact rock's.", false,
     R::Positive},
    {"damage.contact.shear_ratio", K::Number, "", "0.5",
     "Tangential over normal stiffness of a contact (0 < beta <= 1).", false, R::Positive},
    {"damage.tip_radius", K::Number, "", "4.0",
     "Crack analysis: radius, in spacings, of the zone around each flaw tip where initiation is "
     "detected.",
     false, R::Positive},
    {"damage.initiation_links", K::Integer, "", "5",
     "Crack analysis: broken links in a tip zone that count as crack initiation.", false,
     R::Positive},

    {"mechanics", K::Table, "", "", "Total-Lagrangian SPH of the skeleton."},
    {"mechanics.plane", K::String, "", "\"strain\"", "2D only: plane strain or plane stress.",
     false, R::Any, "strain|stress"},
    {"mechanics.artificial_viscosity", K::Table, "", "",
     "Monaghan viscosity, Eq 19 (alpha = beta = 0 disables it)."},
    {"mechanics.artificial_viscosity.alpha", K::Number, "", "1.0", "Linear coefficient.", false,
     R::NonNegative},
    {"mechanics.artificial_viscosity.beta", K::Number, "", "1.0", "Quadratic coefficient.", false,
     R::NonNegative},
    {"mechanics.hourglass", K::Number, "", "0.1",
     "Hourglass-control coefficient C (Ganzenmueller 2015); 0 disables it.", false, R::NonNegative},
    {"mechanics.damping", K::Quantity, "1/s", "0",
     "Mass-proportional damping for quasi-static loading.", false, R::NonNegative},
    {"mechanics.dt", K::Quantity, "s", "",
     "Mechanical step; default half the stable step; above the stable step is refused.", false,
     R::Positive},

    {"loading", K::Table, "", "", "Loads and supports of the skeleton."},
    {"loading.platens", K::Table, "", "",
     "Rigid particle layers (one horizon thick) beyond the top and bottom of the sample (along y "
     "in 2D, z in 3D); a face with a traction (loading.tractions) has none."},
    {"loading.platens.top", K::Quantity, "m/s", "",
     "Velocity of the top platen along the loading axis (negative = down); a platen with no "
     "velocity is held still.",
     false},
    {"loading.platens.bottom", K::Quantity, "m/s", "", "Velocity of the bottom platen.", false},
    {"loading.initial_velocity", K::Point, "m/s", "", "Initial velocity of every rock particle.",
     false},
    {"loading.body_force", K::Point, "N/m3", "",
     "Body force per unit volume on the rock, e.g. [0, -2.2e4] for gravity.", false},
    {"loading.fixed", K::TableArray, "", "",
     "Supports: particles whose centres lie in a box are held still."},
    {"loading.fixed[].box", K::Box, "m", "", "The region.", true},
    {"loading.fixed[].components", K::String, "", "\"all\"",
     "Which velocity components are held: all, x, y or z.", false, R::Any, "all|x|y|z"},
    {"loading.tractions", K::TableArray, "", "",
     "Normal tractions on sample edges: a total stress, spread over the outermost rock row "
     "(docs/model.md, Edge tractions)."},
    {"loading.tractions[].edge", K::String, "", "",
     "The loaded edge. On a loading face it takes the platen's place: the other platen alone "
     "holds the sample (a face given a platen velocity cannot be loaded too).",
     true, R::Any, "left|right|bottom|top|front|back"},
    {"loading.tractions[].pressure", K::QuantityRamp, "Pa", "",
     "Normal pressure on the edge, positive pushing inward (negative pulls); { value = \"1 "
     "MPa\", ramp = "
     "\"1e-4 s\" } raises it as (1 - cos(pi t / ramp)) / 2 over the ramp.",
     true},
    {"loading.platens.ramp", K::Quantity, "s", "0",
     "The platen velocities rise as (1 - cos(pi t / ramp)) / 2 over this time, so that the "
     "loading starts without an impact wave (0 = at full speed from the start, as in the paper).",
     false, R::NonNegative},
    {"loading.platens.lateral", K::String, "", "\"free\"",
     "free: platens slide sideways with the sample (frictionless); fixed: no lateral motion.",
     false, R::Any, "free|fixed"},
    {"loading.platens.interface", K::String, "", "\"bonded\"",
     "bonded: the platen rows share links with the rock (they can pull; the rows bonded to a "
     "platen are compliant, docs/validation.md); contact: the rock's end rows are free "
     "surfaces that the platen presses through compression-only contacts with Coulomb "
     "friction (platens that move apart are refused).",
     false, R::Any, "bonded|contact"},
    {"loading.platens.friction_angle", K::Quantity, "rad", "0",
     "Friction angle of the platen contacts (interface = \"contact\"); 0 = lubricated ends.", false,
     R::NonNegative},

    {"flaws", K::TableArray, "", "",
     "Pre-existing flaws: inclined slots (paper 2.3, 4.2) or circular holes."},
    {"flaws[].shape", K::String, "", "\"slot\"",
     "slot (length x width at an angle) or circle (radius; a cylinder along y in 3D).", false,
     R::Any, "slot|circle"},
    {"flaws[].radius", K::Quantity, "m", "", "Radius of a circular hole (shape = \"circle\").",
     false, R::Positive},
    {"flaws[].center", K::Point, "m", "", "Centre of the slot.", true},
    {"flaws[].length", K::Quantity, "m", "", "Length along the flaw plane (required for a slot).",
     false, R::Positive},
    {"flaws[].width", K::Quantity, "m", "0",
     "Opening; 0 = a cut line that only cuts the links crossing it.", false, R::NonNegative},
    {"flaws[].angle", K::Quantity, "rad", "0",
     "Inclination from the x axis, counter-clockwise (in the x-z plane in 3D).", false},
    {"flaws[].depth", K::Quantity, "m", "",
     "3D only: extent along y (default: through the sample).", false, R::Positive},
    {"flaws[].water_pressure", K::QuantityRamp, "Pa", "",
     "If given, the slot's particles are water reservoirs held at this pressure; otherwise the "
     "slot is empty. { value = \"2 MPa\", ramp = \"1e-4 s\" } raises it smoothly from 0, as "
     "(1 - cos(pi t / ramp)) / 2, over the ramp.",
     false},

    {"coupling", K::Table, "", "",
     "The hydro-mechanical coupling (a scenario with [hydraulics] and [material])."},
    {"coupling.osmotic_force", K::Boolean, "", "true",
     "Apply the seepage (osmotic) force of Eq 16 to the skeleton, besides the pore pressure's "
     "-alpha grad p (docs/model.md)."},
    {"coupling.biot_source", K::Boolean, "", "false",
     "Full Biot storage: the skeleton's volumetric strain rate enters the seepage as the "
     "source -alpha d(tr e)/dt / S (beyond the paper; consolidation, docs/model.md). The "
     "seepage then steps at least once per mechanical step; plane strain or 3D only."},
    {"coupling.flaw_water", K::String, "", "\"traction\"",
     "How the water in a flaw loads the rock: traction = its pressure on the flaw faces (the "
     "complete Biot condition); pore_pressure = only through the pore pressure that has seeped "
     "into the rock (paper Eqs 13, 14, 16, 27; no face load, docs/model.md).",
     false, R::Any, "traction|pore_pressure"},
    {"coupling.seepage_dt", K::Quantity, "s", "",
     "Seepage step of a coupled run. Explicit: default 0.9 x the stable step, shortened as "
     "cracks raise the permeability; implicit: required (any step is stable). Longer or "
     "shorter than mechanics.dt: the seepage subcycles."},
    {"seepage", K::Table, "", "", "The seepage solver."},
    {"seepage.scheme", K::String, "", "\"brookshaw\"",
     "brookshaw = single-pass Laplacian, monotone, held patches act at their faces (the "
     "default); paper = the paper's two-pass Eq 4/9 (gradient of Darcy velocity), whose "
     "odd-even modes overshoot beside held pressures (docs/model.md, Seepage schemes).",
     false, R::Any, "paper|brookshaw"},
    {"seepage.integration", K::String, "", "\"explicit\"",
     "explicit (forward Euler), implicit (backward Euler) or steady (one solve of the steady "
     "state).",
     false, R::Any, "explicit|implicit|steady"},
    {"seepage.dt", K::Quantity, "s", "",
     "Seepage step. Explicit: default 0.9 x the stable step, larger is refused. Implicit: "
     "required.",
     false, R::Positive},
    {"seepage.dt_growth", K::Number, "", "1.0",
     "Implicit only: each step is this factor longer than the last (>= 1), up to dt_max.", false,
     R::Positive},
    {"seepage.dt_max", K::Quantity, "s", "",
     "Implicit only: the longest step when dt_growth > 1 (default: no limit); not used by "
     "coupled runs.",
     false, R::Positive},
    {"seepage.tolerance", K::Number, "", "1e-10",
     "Implicit and steady: relative residual of the linear solve.", false, R::Positive},
    {"seepage.linear_solver", K::String, "", "\"auto\"",
     "Implicit and steady: builtin = conjugate gradients with block incomplete Cholesky "
     "(brookshaw) or BiCGSTAB with Jacobi (paper), one rank only; petsc = PETSc's conjugate "
     "gradients (brookshaw) or BiCGSTAB (paper) with the preconditioner of "
     "seepage.preconditioner, on one rank or more; auto = petsc on more than one rank, builtin on "
     "one. PETSC_OPTIONS in the "
     "environment reaches PETSc with the prefix seepage_ (-seepage_ksp_monitor).",
     false, R::Any, "auto|builtin|petsc"},
    {"seepage.preconditioner", K::String, "", "\"auto\"",
     "With PETSc: boomeramg (hypre's algebraic multigrid), jacobi, ilu (incomplete "
     "factorisation of each rank's block: ICC(0) under conjugate gradients for brookshaw, "
     "ILU(0) with a positive-definite shift, of the entries of at least 5 % of their row's "
     "largest, for paper), or auto = boomeramg for the symmetric form of scheme "
     "brookshaw, ilu for scheme paper (multigrid fails on the paper's two-pass operator, "
     "bench/README.md).",
     false, R::Any, "auto|boomeramg|jacobi|ilu"},

    {"time", K::Table, "", "", "Simulated time: give end_time or steps."},
    {"time.end_time", K::Quantity, "s", "", "Simulated time to reach.", false, R::Positive},
    {"time.steps", K::Integer, "", "", "Number of steps to take.", false, R::Positive},

    {"output", K::Table, "", "", "What the run writes to its output folder."},
    {"output.times", K::QuantityList, "s", "",
     "Output at these simulated times (steps are shortened to land on them)."},
    {"output.every", K::StepsOrTime, "", "",
     "Output every N steps (integer) or every interval of time (quantity)."},
    {"output.fields", K::StringList, "", "",
     "Fields in the VTU files and images. Default: pressure, darcy_velocity, damage (seepage); "
     "displacement, stress, max_principal_stress, von_mises (solid); displacement, stress, "
     "effective_stress, max_principal_stress, pressure, darcy_velocity, osmotic_force, damage "
     "(coupled). stress is the total stress of Eq 13, effective_stress the skeleton's.",
     false, R::Any,
     "pressure|head|darcy_velocity|damage|permeability|osmotic_force|displacement|velocity|stress|"
     "effective_stress|strain|max_principal_stress|von_mises"},
    {"output.images", K::Boolean, "", "true", "Write images/<field>_<step>.png colour maps."},
    {"output.lines", K::TableArray, "", "",
     "Sampling lines, written to lines/<name>.csv; a steady run adds a last column steady (0: "
     "the initial state, 1: the steady result, both at t = 0)."},
    {"output.lines[].name", K::String, "", "", "File name of the line.", true},
    {"output.lines[].from", K::Point, "m", "", "Start point.", true},
    {"output.lines[].to", K::Point, "m", "", "End point.", true},
    {"output.lines[].points", K::Integer, "", "101",
     "Number of sample points, ends included (>= 2).", false, R::Positive},
    {"output.checkpoint", K::Table, "", "",
     "Checkpoints in checkpoints/ for --resume (docs/reliability.md); the last step and an "
     "interrupted run always write one when this is given."},
    {"output.checkpoint.every", K::Integer, "", "", "Steps between checkpoints.", true,
     R::Positive},
    {"output.checkpoint.keep", K::Integer, "", "2", "How many of the newest to keep.", false,
     R::Positive},
    {"output.probes", K::TableArray, "", "",
     "Solid: stress histories at points, written to probes/<name>.csv."},
    {"output.probes[].name", K::String, "", "", "File name of the probe.", true},
    {"output.probes[].at", K::Point, "m", "", "Where the stress is sampled (kernel interpolation).",
     true},
};

} // namespace

std::span<const KeySpec> scenario_keys() {
    return keys;
}

} // namespace ehm
