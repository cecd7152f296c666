#include "ehm/seepage/seepage_model.hpp"

#include "ehm/boundary/ghosts.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <stdexcept>

namespace ehm {

double PermeabilityLaw::operator()(double damage) const {
    const double psi_d = std::clamp((damage - c1) / (c2 - c1), 0.0, 1.0); // Eq 6, guide: clamped
    return psi_d * damaged + (1.0 - psi_d) * intact;                      // Eq 7
}

template <int Dim>
SeepageModel<Dim>::SeepageModel(const Particles<Dim> &p, const LinkList<Dim> &links,
                                SeepageScheme scheme)
    : particles_(p), links_(links), scheme_(scheme), permeability_(p.size(), 0.0),
      storage_(p.owned, 1.0), fixed_(p.owned, 0), fixed_head_(p.owned, 0.0) {
    stencil_ = find_stencil(links, p.owned, std::span<const double>(p.volume));
    if (!stencil_.runs.empty())
        darcy_soa_.resize(static_cast<std::size_t>(Dim * p.owned));
    if (scheme != SeepageScheme::Brookshaw)
        return;
    std::vector<double> n(p.size(), 1.0);
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < p.owned; ++i) {
        double moment = 0.0;
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const double r = reference_vector(p, links, i, k).norm();
            moment += p.volume[links.partner[k]] * r * -links.kernel_slope(r);
        }
        n[i] = moment > 0 ? Dim / moment : 1.0;
    }
    update_ghost_scalars(p, std::span<double>(n));
    laplacian_weight_.resize(links.size());
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < p.owned; ++i)
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const Index j = links.partner[k];
            const double r = reference_vector(p, links, i, k).norm();
            laplacian_weight_[k] =
                2.0 * 0.5 * (n[i] + n[j]) * p.volume[j] * links.kernel_slope(r) / r;
        }
}

template <int Dim> void SeepageModel<Dim>::set_permeability(std::span<const double> k) {
    std::copy(k.begin(), k.begin() + particles_.owned, permeability_.begin());
    update_ghost_scalars(particles_, std::span<double>(permeability_));
}

template <int Dim> void SeepageModel<Dim>::set_storage(std::span<const double> s) {
    std::copy(s.begin(), s.begin() + particles_.owned, storage_.begin());
}

template <int Dim> void SeepageModel<Dim>::hold(Index i, double head) {
    fixed_[i] = 1;
    fixed_head_[i] = head;
}

template <int Dim> void SeepageModel<Dim>::hold_at_crossing(LinkIndex k, double fraction) {
    if (scheme_ != SeepageScheme::Brookshaw)
        throw std::logic_error("hold_at_crossing: the Brookshaw scheme only");
    if (!(fraction > 0.0 && fraction <= 1.0))
        throw std::logic_error("hold_at_crossing: fraction outside (0, 1]");
    // w (H_i - H_j*) with H_j* = H_i + (H_j - H_i) / s is (w / s) (H_i - H_j).
    laplacian_weight_[k] /= fraction;
}

template <int Dim>
void SeepageModel<Dim>::refresh_ghost_heads(std::span<double> head, bool homogeneous) const {
    const auto &p = particles_;
    const Index n = p.ghosts();
#pragma omp parallel for schedule(static)
    for (Index k = 0; k < n; ++k) {
        const auto &g = p.ghost[k];
        head[p.owned + k] = g.sign * head[g.source] + (homogeneous ? 0.0 : g.offset);
    }
}

namespace {
using Block = StencilBlock;
} // namespace

template <int Dim>
void SeepageModel<Dim>::darcy_pass(std::span<const double> head, std::span<Vec<Dim>> darcy,
                                   const LinkStencil<Dim> &st) const {
    const auto &L = links_;
    const auto &V = particles_.volume;
    const auto &kappa = permeability_;
    const Index owned = particles_.owned;
    double *soa = darcy_soa_.data();
    const auto one = [&](Index i) {
        const Vec<Dim> *grad = L.grad.row(i);
        Vec<Dim> v = Vec<Dim>::Zero();
        for (LinkIndex k = L.offset[i]; k < L.offset[i + 1]; ++k) {
            const Index j = L.partner[k];
            const double kappa_ij = 0.5 * (kappa[i] + kappa[j]);  // Eq 8, inside the sum (guide)
            v += kappa_ij * V[j] * (head[i] - head[j]) * grad[k]; // Eq 4 first line
        }
        darcy[i] = v;
        if (soa)
            for (int c = 0; c < Dim; ++c)
                soa[c * owned + i] = v[c];
    };
    // The runs: the same terms summed in the same order as `one` (link_stencil.hpp).
    const auto block = [&](Index a) {
        const Block ki = Block::Map(kappa.data() + a), hi = Block::Map(head.data() + a);
        Block v[Dim];
        for (int c = 0; c < Dim; ++c)
            v[c].setZero();
        for (Index s = 0; s < st.size(); ++s) {
            const Index d = st.delta[s];
            const Block w = 0.5 * (ki + Block::Map(kappa.data() + a + d)) * st.volume *
                            (hi - Block::Map(head.data() + a + d));
            for (int c = 0; c < Dim; ++c)
                v[c] += w * st.grad[s][c];
        }
        for (int c = 0; c < Dim; ++c) {
            Block::Map(soa + c * owned + a) = v[c];
            for (Index b = 0; b < stencil_block; ++b)
                darcy[a + b][c] = v[c][b];
        }
    };
    sweep_stencil(st, block, one);
}

template <int Dim>
void SeepageModel<Dim>::halo_velocities_as_runs(std::span<const Vec<Dim>> darcy) const {
    if (darcy_soa_.empty())
        return;
    const Index owned = particles_.owned;
    for (const Index j : distribution_->plan().halo)
        for (int c = 0; c < Dim; ++c)
            darcy_soa_[c * owned + j] = darcy[j][c];
}

template <int Dim>
void SeepageModel<Dim>::darcy_velocity(std::span<double> head, std::span<Vec<Dim>> darcy) const {
    if (distribution_)
        distribution_->exchange(head.first(particles_.owned), 1);
    refresh_ghost_heads(head, false);
    darcy_pass(head, darcy, stencil_);
    if (distribution_)
        distribution_->gather(std::span<double>(darcy.data()->data(), Dim * particles_.owned), Dim);
    update_ghost_vectors(particles_, darcy);
}

template <int Dim> void SeepageModel<Dim>::refresh_heads(std::span<double> head) const {
    if (distribution_)
        distribution_->exchange(head.first(particles_.owned), 1);
    refresh_ghost_heads(head, false);
}

template <int Dim> void SeepageModel<Dim>::distribute(Distribution &distribution) {
    distribution_ = &distribution;
    const auto &plan = distribution.plan();
    // The stencil's runs and the particles off it: this rank's particles only; and the same
    // split into the particles that read no halo value (a mirror ghost counts as its source)
    // and the rest.
    stencil_.keep_only(plan.mine());
    interior_stencil_ = stencil_;
    interior_stencil_.keep_only(plan.interior);
    border_stencil_ = stencil_;
    border_stencil_.keep_only(plan.border);
}

template <int Dim>
double SeepageModel<Dim>::brookshaw_rate(std::span<const double> head, Index i) const {
    const auto &L = links_;
    const auto &kappa = permeability_;
    const auto &weight = laplacian_weight_;
    double sum = 0.0;
    for (LinkIndex k = L.offset[i]; k < L.offset[i + 1]; ++k) {
        const Index j = L.partner[k];
        sum += 0.5 * (kappa[i] + kappa[j]) * weight[k] * (head[i] - head[j]);
    }
    return fixed_[i] ? 0.0 : sum / storage_[i];
}

template <int Dim>
void SeepageModel<Dim>::divergence_pass(std::span<const Vec<Dim>> darcy, std::span<double> rate,
                                        const LinkStencil<Dim> &st) const {
    const auto &L = links_;
    const auto &V = particles_.volume;
    const Index owned = particles_.owned;
    const double *soa = darcy_soa_.data();
    const auto one = [&](Index i) {
        const Vec<Dim> *grad = L.grad.row(i);
        double sum = 0.0;
        for (LinkIndex k = L.offset[i]; k < L.offset[i + 1]; ++k) {
            const Index j = L.partner[k];
            sum += V[j] * (darcy[i] - darcy[j]).dot(grad[k]); // Eq 4 second line
        }
        rate[i] = fixed_[i] ? 0.0 : sum / storage_[i];
    };
    const auto block = [&](Index a) {
        Block vi[Dim];
        for (int c = 0; c < Dim; ++c)
            vi[c] = Block::Map(soa + c * owned + a);
        Block sum = Block::Zero();
        for (Index s = 0; s < st.size(); ++s) {
            const double *vj = soa + a + st.delta[s];
            const Vec<Dim> g = st.grad[s];
            // (v_i - v_j) . g, summed as Eigen's dot sums it.
            Block dot = (vi[0] - Block::Map(vj)) * g[0];
            for (int c = 1; c < Dim; ++c)
                dot += (vi[c] - Block::Map(vj + c * owned)) * g[c];
            sum += st.volume * dot;
        }
        for (Index b = 0; b < stencil_block; ++b)
            rate[a + b] = fixed_[a + b] ? 0.0 : sum[b] / storage_[a + b];
    };
    sweep_stencil(st, block, one);
}

template <int Dim>
void SeepageModel<Dim>::head_rate(std::span<double> head, std::span<Vec<Dim>> darcy,
                                  std::span<double> rate, bool homogeneous) const {
    if (distribution_) {
        distributed_head_rate(head, darcy, rate, homogeneous);
        return;
    }
    refresh_ghost_heads(head, homogeneous);
    if (scheme_ == SeepageScheme::Paper) {
        darcy_pass(head, darcy, stencil_);
        update_ghost_vectors(particles_, darcy);
        divergence_pass(darcy, rate, stencil_);
        return;
    }
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < particles_.owned; ++i)
        rate[i] = brookshaw_rate(head, i);
}

template <int Dim>
void SeepageModel<Dim>::distributed_head_rate(std::span<double> head, std::span<Vec<Dim>> darcy,
                                              std::span<double> rate, bool homogeneous) const {
    // Each pass in two halves: the particles that read no halo value while the halo's values
    // are in flight, the rest after they arrived. The mirror ghosts are refreshed before the
    // first half (those of this rank's sources are right then, the only ones it reads) and
    // again after the halo arrived. Every rate is the arithmetic of one rank's run.
    auto &d = *distribution_;
    const auto &plan = d.plan();
    const std::span<double> own_heads = head.first(particles_.owned);
    d.begin_exchange(own_heads, 1);
    refresh_ghost_heads(head, homogeneous);
    if (scheme_ == SeepageScheme::Paper) {
        darcy_pass(head, darcy, interior_stencil_);
        d.end_exchange(own_heads, 1);
        refresh_ghost_heads(head, homogeneous);
        darcy_pass(head, darcy, border_stencil_);
        // The divergence reads the halo's velocities, as arrays and as runs.
        const std::span<double> own_darcy(darcy.data()->data(), Dim * particles_.owned);
        d.begin_exchange(own_darcy, Dim);
        update_ghost_vectors(particles_, darcy);
        divergence_pass(darcy, rate, interior_stencil_);
        d.end_exchange(own_darcy, Dim);
        halo_velocities_as_runs(darcy);
        update_ghost_vectors(particles_, darcy);
        divergence_pass(darcy, rate, border_stencil_);
        return;
    }
    const auto sweep = [&](std::span<const Index> list) {
        const auto n = static_cast<std::ptrdiff_t>(list.size());
#pragma omp parallel for schedule(static)
        for (std::ptrdiff_t t = 0; t < n; ++t)
            rate[list[t]] = brookshaw_rate(head, list[t]);
    };
    sweep(plan.interior);
    d.end_exchange(own_heads, 1);
    refresh_ghost_heads(head, homogeneous);
    sweep(plan.border);
}

template class SeepageModel<2>;
template class SeepageModel<3>;

} // namespace ehm
