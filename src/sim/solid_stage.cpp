#include "ehm/sim/solid_stage.hpp"

#include "ehm/mechanics/kinematics.hpp"
#include "ehm/time/ramp.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <fmt/format.h>

namespace ehm {
namespace {

void put_matrix(const Eigen::Matrix3d &m, double *out) {
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            out[3 * r + c] = m(r, c);
}

Eigen::Matrix3d get_matrix(const FrameField &f, Index i) {
    Eigen::Matrix3d m;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            m(r, c) = f.at(i, 3 * r + c);
    return m;
}

double von_mises(const Eigen::Matrix3d &s) {
    const Eigen::Matrix3d dev = s - s.trace() / 3.0 * Eigen::Matrix3d::Identity();
    return std::sqrt(1.5 * dev.cwiseProduct(dev).sum());
}

} // namespace

template <int Dim>
std::pair<double, double> mechanical_step(const Scenario &sc, const SolidModel<Dim> &solid) {
    double stable = solid.stable_step();
    if (sc.coupled() && sc.coupling.biot_source) {
        // The Biot source makes the pore water a spring on the skeleton's volume change: the
        // undrained P-wave modulus M_d + alpha^2 rho_w g / S sets the wave speed.
        const double md = solid.parameters().law.p_wave_modulus();
        const double a = sc.hydraulics.biot_coefficient;
        stable *= std::sqrt(md / (md + a * a * water_unit_weight / sc.hydraulics.specific_storage));
    }
    if (sc.mechanics.dt && *sc.mechanics.dt > stable)
        throw InputError(
            sc.mechanics.dt_place,
            fmt::format("key 'mechanics.dt': {:.4g} s is above the stable step {:.4g} s{}",
                        *sc.mechanics.dt, stable,
                        sc.coupled() && sc.coupling.biot_source
                            ? " (of the undrained skeleton: coupling.biot_source)"
                            : ""));
    return {sc.mechanics.dt.value_or(0.5 * stable), stable};
}

CurveSummary summarise_curve(const std::vector<double> &strain, const std::vector<double> &stress) {
    CurveSummary c;
    std::size_t peak = 0;
    for (std::size_t k = 0; k < stress.size(); ++k)
        if (stress[k] > c.peak_stress)
            c.peak_stress = stress[k], c.peak_strain = strain[k], peak = k;
    if (stress.empty())
        return c;
    if (const std::size_t after = stress.size() - 1 - peak; after > 0) {
        const std::size_t tail = std::max<std::size_t>(1, after / 10);
        double sum = 0.0;
        for (std::size_t k = stress.size() - tail; k < stress.size(); ++k)
            sum += stress[k];
        c.residual_stress = sum / static_cast<double>(tail);
    }
    // The loading branch only (up to the peak), above the start's transients and any offset
    // (a wet sample's push before the platens move, the impact wave of a sudden start).
    auto in_band = [&](std::size_t k) {
        return k <= peak && stress[k] >= 0.2 * c.peak_stress && stress[k] <= 0.5 * c.peak_stress;
    };
    double n = 0, mx = 0, my = 0;
    for (std::size_t k = 0; k < stress.size(); ++k)
        if (in_band(k))
            ++n, mx += strain[k], my += stress[k];
    if (n < 2)
        return c;
    mx /= n, my /= n;
    double sxy = 0, sxx = 0;
    for (std::size_t k = 0; k < stress.size(); ++k)
        if (in_band(k))
            sxy += (strain[k] - mx) * (stress[k] - my), sxx += (strain[k] - mx) * (strain[k] - mx);
    c.modulus = sxx > 0 ? sxy / sxx : 0.0;
    return c;
}

template <int Dim>
SolidStage<Dim>::SolidStage(const Scenario &sc, SolidSetup<Dim> &setup, FieldStore &store,
                            double dt, double stable)
    : sc_(sc), setup_(setup), solid_(*setup.solid), store_(store), dt_(dt), stable_(stable),
      work_(setup.particles.owned, 0.0), power_before_(setup.particles.owned, 0.0) {
    constexpr int up = Dim - 1;
    for (Index i = 0; i < setup.particles.owned; ++i) {
        if (setup.kind[i] == SolidKind::TopPlaten)
            top_.push_back(i);
        if (setup.kind[i] == SolidKind::BottomPlaten)
            bottom_.push_back(i);
        if (setup.kind[i] == SolidKind::TopPlaten || setup.kind[i] == SolidKind::BottomPlaten)
            platens_.push_back(i);
    }
    for (int d = 0; d < Dim; ++d)
        if (d != up)
            width_ *= setup.sample.size()[d];
    separation0_ = mean_up(top_) - mean_up(bottom_);
    height_ = setup.sample.size()[up];
    if (!top_.empty()) {
        // The middle half, as a laboratory's gauges away from the ends (one horizon inside
        // each end still reads 7 % low on the 16 x 32 mm block: the platens' end zone is
        // several rows deep).
        const double y1 = setup.sample.lo[up] + 0.25 * height_,
                     y2 = setup.sample.lo[up] + 0.75 * height_;
        for (Index i = 0; i < setup.particles.owned; ++i) {
            if (setup.kind[i] != SolidKind::Rock)
                continue;
            const double y = setup.particles.position[i][up];
            if (std::abs(y - y1) <= 0.5 * sc.spacing * (1 + 1e-9))
                gauge_low_.push_back(i);
            if (std::abs(y - y2) <= 0.5 * sc.spacing * (1 + 1e-9))
                gauge_high_.push_back(i);
        }
        gauge0_ = mean_up(gauge_high_) - mean_up(gauge_low_);
    }
    double volume = 0.0;
    for (Index i = 0; i < setup.particles.owned; ++i)
        volume += setup.particles.volume[i];
    const double modulus = solid_.parameters().law.p_wave_modulus();
    energy_floor_ = 0.5 * modulus * floor_strain * floor_strain * volume;
}

template <int Dim> double SolidStage<Dim>::mean_up(const std::vector<Index> &set) const {
    double sum = 0.0;
    for (Index i : set)
        sum += solid_.position()[i][Dim - 1];
    return set.empty() ? 0.0 : sum / static_cast<double>(set.size());
}

// Compression positive, as the nominal strain: the change of the gauge rows' mean separation
// over its reference value (a pair of rows in the same layer of each band: exact for a uniform
// strain).
template <int Dim> double SolidStage<Dim>::gauge_strain() const {
    if (gauge_low_.empty() || gauge_high_.empty() || gauge0_ <= 0.0)
        return 0.0;
    return (gauge0_ - (mean_up(gauge_high_) - mean_up(gauge_low_))) / gauge0_;
}

template <int Dim> std::pair<double, double> SolidStage<Dim>::nominal() const {
    constexpr int up = Dim - 1;
    double top = 0.0, bottom = 0.0;
    for (Index i : top_)
        top += setup_.particles.volume[i] * solid_.force()[i][up];
    for (Index i : bottom_)
        bottom += setup_.particles.volume[i] * solid_.force()[i][up];
    // Compression positive, the mean of the platens' forces (one platen: its own).
    const double platens = double(!top_.empty()) + double(!bottom_.empty());
    const double stress = top_.empty() ? 0.0 : (top - bottom) / (platens * width_);
    const double strain =
        top_.empty() ? 0.0 : (separation0_ - (mean_up(top_) - mean_up(bottom_))) / height_;
    return {strain, stress};
}

template <int Dim> void SolidStage<Dim>::distribute(Distribution &distribution) {
    distribution_ = &distribution;
    solid_.distribute(distribution);
}

template <int Dim> void SolidStage<Dim>::collect() {
    if (!distribution_)
        return;
    solid_.collect();
    distribution_->gather(work_, 1);
}

template <int Dim> std::pair<double, double> SolidStage<Dim>::nominal_now() {
    if (distribution_) {
        const auto n = static_cast<std::size_t>(setup_.particles.owned);
        const auto force = solid_.force_for_restore();
        const auto x = solid_.position();
        distribution_->gather_set(platens_, std::span<double>(force.data()->data(), Dim * n), Dim);
        distribution_->gather_set(platens_, std::span<double>(x.data()->data(), Dim * n), Dim);
    }
    return nominal();
}

// In particle order, whatever rank stepped each particle.
template <int Dim> double SolidStage<Dim>::external_work() const {
    double sum = 0.0;
    for (const double w : work_)
        sum += w;
    return sum;
}

template <int Dim> void SolidStage<Dim>::register_fields(Registry &registry) {
    auto &f = registry.fields;
    // A distributed run's checkpoint pieces take each rank's particles (and their links).
    const auto rows = kept_rows(distribution_);
    const auto link_rows = kept_rows(distribution_, setup_.links.offset);
    f.keep("external_work_per_particle", work_, rows);
    f.keep_value("initial_kinetic_energy", kinetic0_);
    f.keep_growing("curve_strain", curve_strain_);
    f.keep_growing("curve_stress", curve_stress_);
    f.keep_growing("curve_gauge_strain", curve_gauge_);
    f.keep<Dim, 1>("position", solid_.position(), rows);
    f.keep<Dim, 1>("velocity", solid_.velocity(), rows);
    f.keep<Dim, 1>("force", solid_.force_for_restore(), rows);
    // F and the stresses of the last evaluation, which the coupling reads before the first
    // step (Eq 20 without the Biot source; the detached count of the summary): after breaks
    // they belong to the gradients before them, so they are restored, not evaluated again.
    f.keep<Dim, Dim>("deformation", solid_.deformation_for_restore(), rows);
    f.keep<Dim, Dim>("cauchy", solid_.cauchy_for_restore(), rows);
    f.keep("link_factor", setup_.links.factor, link_rows);
    register_frame_fields(f);
    auto &h = registry.history;
    if (auto *contact = setup_.contact.get()) {
        f.keep("contact_slot", contact->slot(), link_rows);
        // The slots of this rank's links (they come with breaks), in its piece too.
        io::KeptRows slot_rows;
        if (rows.distributed())
            slot_rows.items = [contact] { return contact->own_slots(); };
        f.keep_growing("contact_slots", contact->slots(), slot_rows);
        f.keep_growing("contact_dissipated_per_slot", contact->dissipated_for_restore(), slot_rows);
        f.keep_growing("contact_stored_per_slot", contact->stored_for_restore(), slot_rows);
        f.keep_growing("contact_state_per_slot", contact->state_for_restore(), slot_rows);
        h.add_column("contact_energy_J", [contact] { return contact->stored_energy(); });
        h.add_column("contact_dissipated_J", [contact] { return contact->dissipated(); });
        h.add_column("closed_contacts", [contact] { return double(contact->closed()); });
        h.add_column("sliding_contacts", [contact] { return double(contact->sliding()); });
    }
    h.add_column("strain", [this] { return strain_; });
    h.add_column("stress_Pa", [this] { return stress_; });
    h.add_column("kinetic_energy_J", [this] { return solid_.kinetic_energy(); });
    h.add_column("strain_energy_J", [this] { return solid_.strain_energy(); });
    h.add_column("external_work_J", [this] { return external_work(); });
    if (!top_.empty())
        h.add_column("gauge_strain", [this] { return gauge_strain_; });
}

template <int Dim> void SolidStage<Dim>::start() {
    if (sc_.platens.ramp > 0.0)
        solid_.set_prescribed_scale(0.0);
    solid_.evaluate_forces();
    kinetic0_ = solid_.kinetic_energy();
}

template <int Dim> void SolidStage<Dim>::restored() {
    solid_.links_restored();
}

// External work: the platens' and the loads' (pore water, tractions), by the trapezoid of the
// powers the two kicks use.
template <int Dim> void SolidStage<Dim>::begin_step(StepWindow &w) {
    solid_.for_own([&](Index i) { power_before_[i] = solid_.external_power(i); });
    if (sc_.platens.ramp > 0.0) // the velocity at the middle of the step
        solid_.set_prescribed_scale(cosine_ramp(w.middle, sc_.platens.ramp));
}

template <int Dim> void SolidStage<Dim>::drift(StepWindow &) {
    solid_.for_own([&](Index i) { power_before_[i] += solid_.load_power(i); });
    solid_.kick_drift(dt_);
}

template <int Dim> void SolidStage<Dim>::kick(StepWindow &) {
    solid_.kick(dt_);
    solid_.for_own([&](Index i) {
        work_[i] +=
            0.5 * dt_ * (power_before_[i] + solid_.external_power(i) + solid_.load_power(i));
    });
}

template <int Dim> void SolidStage<Dim>::links_changed(const StepWindow &, const LinkBreaks &b) {
    solid_.links_changed(b.touched);
}

template <int Dim> void SolidStage<Dim>::guard(GuardFailure &failure) const {
    const double diagonal = setup_.sample.size().norm();
    // No particle of a solid outruns the P-wave: a particle speed v behind a wave front carries
    // a stress rho c_p v, so v = c_p would need a stress of the P-wave modulus itself (GPa),
    // far above any strength. A faster particle is a runaway the energy check may not see yet
    // (a few particles flung off beside work of kJ).
    const double cp = std::sqrt(solid_.parameters().law.p_wave_modulus() / sc_.material.density);
    for (Index i = 0; i < setup_.particles.owned; ++i) {
        std::string what;
        if (!solid_.position()[i].allFinite())
            what = "position is not finite";
        else if (!solid_.velocity()[i].allFinite())
            what = "velocity is not finite";
        else if ((solid_.position()[i] - setup_.particles.position[i]).norm() > 10.0 * diagonal)
            what = fmt::format("displacement exceeds 10 sample diagonals ({:.3g} m)",
                               10.0 * diagonal);
        else if (const double v = solid_.velocity()[i].norm(); v > cp)
            what = fmt::format("speed {:.3g} m/s exceeds the P-wave speed {:.4g} m/s", v, cp);
        if (!what.empty()) {
            failure = {"solid", i, what};
            return;
        }
    }
    // Energy balance: the kinetic energy never exceeds the work of every load (platens, edge
    // tractions, the pore water's push and the seepage force, the body force) plus the initial
    // kinetic energy. The floor stands for a sample that nothing has loaded yet (flaw water
    // still seeping in), whose round-off motion is no runaway.
    const double kinetic = solid_.kinetic_energy();
    const double put_in = std::abs(external_work()) + kinetic0_ + energy_floor_;
    if (kinetic > 1e3 * put_in)
        failure = {"solid", -1,
                   fmt::format("kinetic energy {:.3g} J exceeds 1000 times the work put in "
                               "({:.3g} J, with the {:.3g} J floor of a {:g} strain)",
                               kinetic, put_in, energy_floor_, floor_strain)};
}

template <int Dim> void SolidStage<Dim>::history(long, double) {
    std::tie(strain_, stress_) = nominal();
    curve_strain_.push_back(strain_);
    curve_stress_.push_back(stress_);
    gauge_strain_ = gauge_strain();
    curve_gauge_.push_back(gauge_strain_);
}

template <int Dim> void SolidStage<Dim>::summary(nlohmann::json &j) const {
    const auto &law = solid_.parameters().law;
    const double cp = std::sqrt(law.p_wave_modulus() / sc_.material.density);
    j["rock_particles"] = setup_.rock_particles;
    j["platen_particles"] = setup_.particles.owned - setup_.rock_particles;
    j["links"] = setup_.links.size();
    j["cut_links"] = setup_.cut_links;
    j["mechanics"] = {
        {"dt_s", dt_},
        {"stable_dt_s", stable_},
        {"stable_dt_in_dx_over_cp", stable_ * cp / sc_.spacing},
        {"plane", Dim == 3 ? "3d" : (sc_.mechanics.plane_stress ? "stress" : "strain")}};
    const auto curve = summarise_curve(curve_strain_, curve_stress_);
    j["peak_stress_Pa"] = curve.peak_stress;
    j["peak_strain"] = curve.peak_strain;
    j["elastic_modulus_Pa"] = curve.modulus;
    j["residual_stress_Pa"] = curve.residual_stress ? nlohmann::json(*curve.residual_stress)
                                                    : nlohmann::json(nullptr);
    // The same band of the same points, against the gauge's strain.
    j["gauge_modulus_Pa"] = has_platens() ? nlohmann::json(summarise_curve(curve_gauge_, curve_stress_).modulus)
                                          : nlohmann::json(nullptr);
    j["external_work_J"] = external_work();
    if (const auto *contact = setup_.contact.get())
        j["contact"] = {{"stiffness_kappa", contact->parameters().kappa},
                        {"shear_ratio", contact->parameters().shear_ratio},
                        {"friction", contact->parameters().friction},
                        {"platen_links", setup_.platen_cuts.size() / 2},
                        {"platen_friction", contact->parameters().platen_friction},
                        {"stable_dt_s", contact->stable_step(sc_.material.density)},
                        {"closed", contact->closed()},
                        {"sliding", contact->sliding()},
                        {"dissipated_J", contact->dissipated()}};
}

// The full 3 x 3 effective stress: in 2D plane strain sigma_zz = lambda tr(e), plane stress 0.
template <int Dim> void SolidStage<Dim>::effective_stress(std::vector<double> &v) const {
    const Index n = setup_.particles.owned;
    const auto &law = solid_.parameters().law;
    v.assign(9 * static_cast<std::size_t>(n), 0.0);
    for (Index i = 0; i < n; ++i) {
        const auto &f = solid_.deformation()[i];
        Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
        s.topLeftCorner<Dim, Dim>() = solid_.cauchy()[i];
        if (Dim == 2 && !sc_.mechanics.plane_stress && f.determinant() > 0)
            s(2, 2) = law.lambda * almansi<Dim>(f).trace();
        put_matrix(s, v.data() + 9 * i);
    }
}

// The skeleton's stress is the effective stress; the total stress of Eq 13 subtracts alpha p
// (coupled runs).
template <int Dim> void SolidStage<Dim>::total_stress(std::vector<double> &v) {
    if (!store_.has_field("pressure_Pa")) { // dry: the same values, without a second array
        effective_stress(v);
        return;
    }
    const auto &effective = store_.field("effective_stress_Pa");
    v = effective.values;
    const auto &pore = store_.field("pressure_Pa");
    const double biot = sc_.hydraulics.biot_coefficient;
    for (Index i = 0; i < setup_.particles.owned; ++i) {
        Eigen::Matrix3d s = get_matrix(effective, i);
        s -= biot * pore.at(i) * Eigen::Matrix3d::Identity();
        put_matrix(s, v.data() + 9 * i);
    }
}

template <int Dim> void SolidStage<Dim>::register_frame_fields(FieldStore &store) {
    const Index n = setup_.particles.owned;
    auto vectors = [n](std::vector<double> &v, auto &&value) { fill_vectors<Dim>(v, n, value); };
    auto scalars = [n](std::vector<double> &v, auto &&value) { fill_scalars(v, n, value); };
    store.add_frame_field("displacement", "displacement_m", 3, [this, vectors](auto &v) {
        vectors(v, [&](Index i) {
            return Vec<Dim>(solid_.position()[i] - setup_.particles.position[i]);
        });
    });
    store.add_frame_field("velocity", "velocity_m_per_s", 3, [this, vectors](auto &v) {
        vectors(v, [&](Index i) { return Vec<Dim>(solid_.velocity()[i]); });
    });
    store.add_frame_field("stress", "stress_Pa", 9, [this](auto &v) { total_stress(v); });
    store.add_frame_field("effective_stress", "effective_stress_Pa", 9,
                          [this](auto &v) { effective_stress(v); });
    store.add_frame_field("strain", "almansi_strain", 9, [this, n](auto &v) {
        v.assign(9 * static_cast<std::size_t>(n), 0.0);
        for (Index i = 0; i < n; ++i) {
            Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
            if (solid_.deformation()[i].determinant() > 0)
                m.topLeftCorner<Dim, Dim>() = almansi<Dim>(solid_.deformation()[i]);
            put_matrix(m, v.data() + 9 * i);
        }
    });
    store.add_frame_field("max_principal_stress", "max_principal_stress_Pa", 1,
                          [this, scalars](auto &v) {
                              const auto &sig = store_.field("stress_Pa");
                              scalars(v, [&](Index i) {
                                  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(
                                             get_matrix(sig, i), Eigen::EigenvaluesOnly)
                                      .eigenvalues()[2];
                              });
                          });
    store.add_frame_field("von_mises", "von_mises_stress_Pa", 1, [this, scalars](auto &v) {
        const auto &sig = store_.field("stress_Pa");
        scalars(v, [&](Index i) { return von_mises(get_matrix(sig, i)); });
    });
    store.add_frame_field("damage", "damage", 1, [this, scalars](auto &v) {
        scalars(v, [&](Index i) { return setup_.damage[i]; });
    });
    store.add_frame_field("", "platen", 1, [this, scalars](auto &v) {
        scalars(v, [&](Index i) { return static_cast<double>(setup_.kind[i]); });
    });
}

template <int Dim> void SolidStage<Dim>::add_maps(FrameWriter<Dim> &writer) const {
    constexpr int up = Dim - 1;
    writer.add_map({"max_principal_stress", "max_principal_stress", "max principal stress (MPa)",
                    "max_principal_stress_Pa", 0, 1e-6});
    writer.add_map(
        {"von_mises", "von_mises", "von Mises stress (MPa)", "von_mises_stress_Pa", 0, 1e-6});
    writer.add_map({"stress", "stress_vertical", "vertical stress (MPa)", "stress_Pa",
                    3 * up + up, 1e-6});
    writer.add_map(
        {"displacement", "displacement", "displacement (mm)", "displacement_m", -1, 1e3});
}

template std::pair<double, double> mechanical_step(const Scenario &, const SolidModel<2> &);
template std::pair<double, double> mechanical_step(const Scenario &, const SolidModel<3> &);
template class SolidStage<2>;
template class SolidStage<3>;

} // namespace ehm
