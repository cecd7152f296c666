#include "ehm/boundary/ghosts.hpp"

namespace ehm {

template <int Dim>
void add_mirror_ghosts(Particles<Dim> &p, const Box<Dim> &walls, const WallConditions<Dim> &cond,
                       double reach) {
    // Each axis: 0 = not reflected, 1 = across the low wall, 2 = across the high wall.
    int combos = 1;
    for (int d = 0; d < Dim; ++d)
        combos *= 3;
    const Index owned = p.owned;
    for (Index i = 0; i < owned; ++i) {
        const Vec<Dim> x = p.position[i];
        for (int c = 1; c < combos; ++c) {
            int code = c;
            Vec<Dim> g = x;
            GhostImage img;
            img.source = i;
            bool near = true;
            for (int d = 0; d < Dim && near; ++d, code /= 3) {
                const int side = code % 3;
                if (side == 0)
                    continue;
                const double wall = side == 1 ? walls.lo[d] : walls.hi[d];
                if (std::abs(x[d] - wall) >= reach)
                    near = false;
                g[d] = 2.0 * wall - x[d];
                img.flip |= static_cast<std::uint8_t>(1u << d);
                if (const auto &held = cond.head[d][side - 1]) {
                    // Compose H' = 2 H_b - H after the earlier reflections.
                    img.sign = -img.sign;
                    img.offset = 2.0 * *held - img.offset;
                }
            }
            if (!near)
                continue;
            p.position.push_back(g);
            p.volume.push_back(p.volume[i]);
            p.ghost.push_back(img);
        }
    }
}

template <int Dim> void update_ghost_heads(const Particles<Dim> &p, std::span<double> head) {
    const Index n = p.ghosts();
#pragma omp parallel for schedule(static)
    for (Index k = 0; k < n; ++k) {
        const auto &g = p.ghost[k];
        head[p.owned + k] = g.sign * head[g.source] + g.offset;
    }
}

template <int Dim> void update_ghost_vectors(const Particles<Dim> &p, std::span<Vec<Dim>> v) {
    const Index n = p.ghosts();
#pragma omp parallel for schedule(static)
    for (Index k = 0; k < n; ++k) {
        const auto &g = p.ghost[k];
        Vec<Dim> w = v[g.source];
        for (int d = 0; d < Dim; ++d)
            if (g.flip & (1u << d))
                w[d] = -w[d];
        v[p.owned + k] = g.sign * w;
    }
}

template <int Dim> void update_ghost_scalars(const Particles<Dim> &p, std::span<double> s) {
    const Index n = p.ghosts();
#pragma omp parallel for schedule(static)
    for (Index k = 0; k < n; ++k)
        s[p.owned + k] = s[p.ghost[k].source];
}

template void add_mirror_ghosts(Particles<2> &, const Box<2> &, const WallConditions<2> &, double);
template void update_ghost_heads(const Particles<2> &, std::span<double>);
template void update_ghost_vectors(const Particles<2> &, std::span<Vec<2>>);
template void update_ghost_scalars(const Particles<2> &, std::span<double>);
template void add_mirror_ghosts(Particles<3> &, const Box<3> &, const WallConditions<3> &, double);
template void update_ghost_heads(const Particles<3> &, std::span<double>);
template void update_ghost_vectors(const Particles<3> &, std::span<Vec<3>>);
template void update_ghost_scalars(const Particles<3> &, std::span<double>);

} // namespace ehm
