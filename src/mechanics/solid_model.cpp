#include "ehm/mechanics/solid_model.hpp"

#include "ehm/mechanics/internal_force.hpp"
#include "ehm/mechanics/kinematics.hpp"
#include "ehm/parallel/halo.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace ehm {

template <int Dim>
SolidModel<Dim>::SolidModel(const Particles<Dim> &p, const LinkList<Dim> &links,
                            SolidParameters params)
    : particles_(p), links_(links), params_(params), row_alone_(p.owned, 0),
      x_(p.position.begin(), p.position.begin() + p.owned), v_(p.owned, Vec<Dim>::Zero()),
      force_(p.owned, Vec<Dim>::Zero()), f_(p.owned, Mat<Dim>::Identity()),
      sigma_(p.owned, Mat<Dim>::Zero()), piola_(p.owned, Mat<Dim>::Zero()),
      cofactor_(p.owned, Mat<Dim>::Identity()), held_(p.owned, 0),
      held_value_(p.owned, Vec<Dim>::Zero()) {
    mechanical_rows(p, links, row_inputs(), rows_);
    runs_ = solid_runs(p, links, rows_);
}

template <int Dim> MechanicalRowInputs SolidModel<Dim>::row_inputs() const {
    MechanicalRowInputs in;
    in.spacing = params_.lattice_spacing;
    in.hourglass = {params_.hourglass, params_.young, params_.kernel_at_zero};
    return in;
}

template <int Dim> bool SolidModel<Dim>::detached(Index i) const {
    const MechanicalLink<Dim> *row = rows_.row(i);
    for (LinkIndex k = links_.offset[i]; k < links_.offset[i + 1]; ++k)
        if (links_.factor[k] != 0.0 && !row[k].gradient.isZero(0.0))
            return false;
    return true;
}

template <int Dim> Index SolidModel<Dim>::links_changed(std::span<const Index> touched) {
    if (!runs_.empty())
        leave_stencil(runs_.stencil, links_, touched, true);
    return renew_mechanical_rows(particles_, links_, row_inputs(), touched, rows_, row_alone_);
}

template <int Dim> void SolidModel<Dim>::links_restored() {
    mechanical_rows(particles_, links_, row_inputs(), rows_);
    std::fill(row_alone_.begin(), row_alone_.end(), std::uint8_t{0});
    runs_ = solid_runs(particles_, links_, rows_);
    keep_own_runs();
}

template <int Dim> void SolidModel<Dim>::keep_own_runs() {
    if (distribution_ && !runs_.empty())
        runs_.stencil.keep_only(distribution_->plan().mine());
}

template <int Dim> void SolidModel<Dim>::distribute(Distribution &distribution) {
    if (distribution_ == &distribution) // already (before the stable step)
        return;
    distribution_ = &distribution;
    const auto &plan = distribution.plan();
    own_.assign(plan.mine().begin(), plan.mine().end());
    reads_ = own_;
    for (const auto &n : plan.neighbours)
        reads_.insert(reads_.end(), n.receive.begin(), n.receive.end());
    std::sort(reads_.begin(), reads_.end());
    keep_own_runs();
    if (contact_)
        contact_->distribute(distribution);
}

template <int Dim> void SolidModel<Dim>::collect() {
    if (!distribution_)
        return;
    const auto vectors = [&](std::vector<Vec<Dim>> &v) {
        distribution_->gather(std::span<double>(v.data()->data(), Dim * v.size()), Dim);
    };
    const auto matrices = [&](std::vector<Mat<Dim>> &m) {
        distribution_->gather(std::span<double>(m.data()->data(), Dim * Dim * m.size()), Dim * Dim);
    };
    vectors(x_);
    vectors(v_);
    vectors(force_);
    matrices(f_);
    matrices(sigma_);
    if (contact_)
        contact_->collect();
}

template <int Dim>
void SolidModel<Dim>::prescribe(Index i, std::uint8_t mask, const Vec<Dim> &value) {
    held_[i] = mask;
    held_value_[i] = value;
    for (int d = 0; d < Dim; ++d)
        if (mask & (1u << d))
            v_[i][d] = value[d];
}

template <int Dim>
void SolidModel<Dim>::stress_of(const Mat<Dim> &f, Mat<Dim> &sigma, Mat<Dim> &piola,
                                Mat<Dim> &cofactor) const {
    // A particle without a gradient (all links broken) carries no stress.
    const double j = f.determinant();
    if (j <= 0.0) {
        sigma.setZero();
        piola.setZero();
        cofactor.setZero();
        return;
    }
    const Mat<Dim> f_inv = f.inverse();
    const Mat<Dim> e = f_inv.transpose() * green_lagrange<Dim>(f) * f_inv; // Eq 12
    sigma = params_.law.cauchy<Dim>(e, 0.0); // Eq 13 (p = 0 until coupling)
    cofactor = j * f_inv.transpose();
    piola = sigma * cofactor; // Eq 14: J sigma F^-T
}

template <int Dim>
LinkForceInputs<Dim> SolidModel<Dim>::elastic_inputs(std::span<const Mat<Dim>> piola,
                                                     std::span<const Mat<Dim>> deformation,
                                                     std::span<const Vec<Dim>> x) const {
    LinkForceInputs<Dim> in;
    in.rows = &rows_;
    in.runs = runs_.empty() ? nullptr : &runs_;
    in.piola = piola;
    if (params_.hourglass != 0.0) {
        in.hourglass = true;
        in.deformation = deformation;
        in.position = x;
    }
    return in;
}

template <int Dim> void SolidModel<Dim>::evaluate_forces(double dt) {
    const Index n = particles_.owned;
    if (distribution_) {
        // The halo's positions and velocities (the drift moved them there) are in flight
        // while F is made for the particles that read none of them, then F of the rest; the
        // halo's F while the own particles' stresses are made. Every value is the arithmetic
        // of one rank's run, in whichever order the particles come.
        auto &d = *distribution_;
        const auto &plan = d.plan();
        const std::span<double> x(x_.data()->data(), Dim * n), v(v_.data()->data(), Dim * n),
            f(f_.data()->data(), Dim * Dim * n);
        const auto gradient = [&](std::span<const Index> list) {
            if (!list.empty()) // (an empty list would mean every particle)
                deformation_gradient(particles_, links_, rows_, std::span<const Vec<Dim>>(x_),
                                     std::span<Mat<Dim>>(f_), list);
        };
        const auto stresses = [&](std::span<const Index> list) {
            const auto m = static_cast<std::ptrdiff_t>(list.size());
#pragma omp parallel for schedule(static)
            for (std::ptrdiff_t t = 0; t < m; ++t) {
                const Index i = list[t];
                stress_of(f_[i], sigma_[i], piola_[i], cofactor_[i]);
            }
        };
        d.begin_exchange(x, Dim, 0);
        d.begin_exchange(v, Dim, 1);
        gradient(plan.interior);
        d.end_exchange(x, Dim, 0);
        gradient(plan.border);
        d.begin_exchange(f, Dim * Dim);
        stresses(own_);
        d.end_exchange(v, Dim, 1);
        d.end_exchange(f, Dim * Dim);
        stresses(plan.halo);
    } else {
        deformation_gradient(particles_, links_, rows_, std::span<const Vec<Dim>>(x_),
                             std::span<Mat<Dim>>(f_));
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < n; ++i)
            stress_of(f_[i], sigma_[i], piola_[i], cofactor_[i]);
    }
    LinkForceInputs<Dim> in = elastic_inputs(piola_, f_, x_);
    in.own = own_;
    in.reads = reads_;
    if (params_.viscosity.alpha != 0.0 || params_.viscosity.beta != 0.0) {
        in.viscosity = &params_.viscosity;
        in.cofactor = cofactor_;
        in.position = x_;
        in.velocity = v_;
    }
    link_forces(particles_, links_, in, std::span<Vec<Dim>>(force_));
    if (contact_)
        contact_->add_forces(x_, v_, dt, std::span<Vec<Dim>>(force_));
}

template <int Dim> void SolidModel<Dim>::apply_prescribed() {
    const Index n = particles_.owned;
    // Every particle, not only this rank's: it costs little, and a prescribed value is the
    // same everywhere.
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i)
        if (held_[i])
            for (int d = 0; d < Dim; ++d)
                if (held_[i] & (1u << d))
                    v_[i][d] = held_scale_ * held_value_[i][d];
}

// Kick-drift-kick; damping is applied implicitly in each half kick, v <- (v + dt/2 a) / (1 + c
// dt/2).
template <int Dim> void SolidModel<Dim>::kick(double dt) {
    const double inv_rho = 1.0 / params_.density;
    const double c = params_.damping;
    const bool loaded = !load_.empty(), edge_loaded = !edge_load_.empty();
    for_own([&](Index i) {
        const Vec<Dim> a = force_[i] + body_ + (loaded ? load_[i] : Vec<Dim>::Zero()) +
                           (edge_loaded ? edge_load_[i] : Vec<Dim>::Zero());
        v_[i] = (v_[i] + 0.5 * dt * inv_rho * a) / (1.0 + 0.5 * c * dt);
    });
    apply_prescribed();
}

template <int Dim> void SolidModel<Dim>::kick_drift(double dt) {
    kick(dt);
    for_own([&](Index i) { x_[i] += dt * v_[i]; });
    evaluate_forces(dt);
}

template <int Dim> void SolidModel<Dim>::step(double dt) {
    kick_drift(dt);
    kick(dt);
}

template <int Dim> double SolidModel<Dim>::stable_step(int iterations) const {
    // Linearised stiffness by evaluating the elastic force (with the hourglass term, without
    // viscosity, damping or contact) at a tiny displacement, in arrays of its own: a copy of the
    // model would hold every per-link array twice.
    const Index n = particles_.owned;
    std::vector<Vec<Dim>> u(n), x(n), force(n);
    std::vector<Mat<Dim>> f(n), sigma(n), piola(n), cofactor(n);
    LinkForceInputs<Dim> in = elastic_inputs(piola, f, x);
    for (Index i = 0; i < n; ++i)
        for (int d = 0; d < Dim; ++d) {
            const auto h = (static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull) ^
                           (0xBF58476D1CE4E5B9ull * (d + 1));
            u[i][d] = static_cast<double>((h >> 11) % 1000003) / 1000003.0 - 0.5;
        }
    // A distributed run's ranks each evaluate their own particles (the halo's F from its
    // owners), as a step does, and then every rank holds every u: the sums below add the same
    // numbers in the same order on any rank count, so the step is one rank's to the bit.
    in.own = own_;
    in.reads = reads_;
    const auto each = [](std::span<const Index> list, Index all, auto &&body) {
        const auto m = static_cast<std::ptrdiff_t>(list.empty() ? all : Index(list.size()));
#pragma omp parallel for schedule(static)
        for (std::ptrdiff_t t = 0; t < m; ++t)
            body(list.empty() ? Index(t) : list[t]);
    };
    double omega2 = 0.0;
    const double amplitude = 1e-9 * std::sqrt(particles_.volume[0]);
    for (int it = 0; it < iterations; ++it) {
        double norm = 0.0;
        for (const auto &ui : u)
            norm += ui.squaredNorm();
        norm = std::sqrt(norm);
        for (Index i = 0; i < n; ++i)
            x[i] = particles_.position[i] + amplitude * u[i] / norm;
        deformation_gradient(particles_, links_, rows_, std::span<const Vec<Dim>>(x),
                             std::span<Mat<Dim>>(f), std::span<const Index>(own_));
        if (distribution_)
            distribution_->exchange(std::span<double>(f.data()->data(), Dim * Dim * n), Dim * Dim);
        each(reads_, n, [&](Index i) { stress_of(f[i], sigma[i], piola[i], cofactor[i]); });
        link_forces(particles_, links_, in, std::span<Vec<Dim>>(force));
        each(own_, n, [&](Index i) { u[i] = -force[i] / (params_.density * amplitude); });
        if (distribution_)
            distribution_->gather(std::span<double>(u.data()->data(), Dim * n), Dim);
        double out = 0.0;
        for (Index i = 0; i < n; ++i)
            out += u[i].squaredNorm();
        omega2 = std::sqrt(out);
    }
    if (omega2 <= 0)
        return std::numeric_limits<double>::infinity();
    // Velocity Verlet of a damped oscillator is stable for dt <= (2/omega)(sqrt(1 + z^2) - z).
    // z from mass damping is c / (2 omega); from the linear artificial viscosity, whose stress
    // at the highest mode is about alpha c h omega / c_p^2 of the elastic one and acts only
    // on approaching pairs (half of each cycle), z = alpha c h omega / (4 c_p^2) (heuristic,
    // checked on examples/elastic_block.toml: the estimate 4.3e-7 s; 5.0e-7 s ran, 5.6e-7 s
    // diverged).
    const double omega = std::sqrt(omega2);
    const double cp2 = params_.law.p_wave_modulus() / params_.density;
    const auto &av = params_.viscosity;
    const double z = params_.damping / (2.0 * omega) +
                     av.alpha * av.sound_speed * av.smoothing * omega / (4.0 * cp2);
    const double dt = 2.0 / omega * (std::sqrt(1.0 + z * z) - z);
    return contact_ ? std::min(dt, contact_->stable_step(params_.density)) : dt;
}

template <int Dim> double SolidModel<Dim>::kinetic_energy() const {
    double e = 0.0;
    for (Index i = 0; i < particles_.owned; ++i)
        e += 0.5 * params_.density * particles_.volume[i] * v_[i].squaredNorm();
    return e;
}

template <int Dim> double SolidModel<Dim>::strain_energy() const {
    double e = 0.0;
    for (Index i = 0; i < particles_.owned; ++i) {
        if (f_[i].determinant() <= 0.0)
            continue;
        e += 0.5 * particles_.volume[i] * (sigma_[i].cwiseProduct(almansi<Dim>(f_[i]))).sum();
    }
    return e;
}

template <int Dim> double SolidModel<Dim>::external_power(Index i) const {
    double power = 0.0;
    for (int d = 0; d < Dim; ++d)
        if (held_[i] & (1u << d))
            power -= particles_.volume[i] * force_[i][d] * v_[i][d];
    return power;
}

template <int Dim> double SolidModel<Dim>::load_power(Index i) const {
    Vec<Dim> load = body_;
    if (!load_.empty())
        load += load_[i];
    if (!edge_load_.empty())
        load += edge_load_[i];
    double power = 0.0;
    for (int d = 0; d < Dim; ++d)
        if (!(held_[i] & (1u << d)))
            power += particles_.volume[i] * load[d] * v_[i][d];
    return power;
}

template class SolidModel<2>;
template class SolidModel<3>;

} // namespace ehm
