#pragma once
// An independent solution of the five-spot patch-well problem (paper 2.2) in the continuum
// geometry: square wells held on their whole closed squares, faces included (12 m squares
// at the corners at +p, one at the centre at -p), no-flow outer walls. Vertex-centred finite
// volumes on a square grid whose lines pass through every well face (the spacing must divide
// half a well width), solved on one quarter of the sample (the problem is symmetric about
// x = L/2 and y = L/2, which are no-flow lines). Steady: the Laplace equation; transient:
// S dp/dt = kappa lap p from p = 0 with the wells held from t = 0, by BDF2 (first step
// backward Euler). Shares no code with the SPH model; the steady pressure does not depend
// on kappa or S, the transient on their ratio only.
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

namespace ehm::reference {

struct FiveSpotProblem {
    double side = 400.0;      // m
    double well = 12.0;       // well square side (m)
    double p_in = 8e6;        // corner wells (Pa)
    double p_out = -8e6;      // centre well (Pa)
    double diffusivity = 0.0; // kappa / S (m^2/s), transient only
};

struct FiveSpotField {
    double side = 0;              // m
    int n = 0;                    // grid intervals per quarter side
    double h = 0;                 // spacing (m)
    std::vector<double> pressure; // (n + 1)^2 quarter nodes, index j * (n + 1) + i

    // Bilinear interpolation at (x, y) anywhere in the sample (folded into the quarter).
    [[nodiscard]] double at(double x, double y) const {
        const double half = 0.5 * side;
        x = std::clamp(x > half ? side - x : x, 0.0, half);
        y = std::clamp(y > half ? side - y : y, 0.0, half);
        const double fx = x / h, fy = y / h;
        const int i = std::min(static_cast<int>(fx), n - 1), j = std::min(static_cast<int>(fy), n - 1);
        const double a = fx - i, b = fy - j;
        auto p = [&](int ii, int jj) { return pressure[static_cast<std::size_t>(jj) * (n + 1) + ii]; };
        return (1 - a) * (1 - b) * p(i, j) + a * (1 - b) * p(i + 1, j) + (1 - a) * b * p(i, j + 1) +
               a * b * p(i + 1, j + 1);
    }
};

namespace detail {

// The quarter grid: conductances (dual-face length / h) of the grid edges, node areas, the
// held nodes and their values.
struct QuarterGrid {
    int n = 0, nodes = 0, unknowns = 0;
    double h = 0;
    std::vector<int> unknown;     // node -> row, -1 when held
    std::vector<double> held;     // node -> held value
    std::vector<double> area;     // node -> dual-cell area (m^2)
    Eigen::SparseMatrix<double> a_ff; // free-free part of the conductance matrix
    Eigen::VectorXd b_fd;             // -A_fd p_d: the held nodes' push on the free rows
    Eigen::VectorXd mass;             // free rows' areas

    QuarterGrid(const FiveSpotProblem &pr, double spacing) {
        const double half = 0.5 * pr.side;
        n = static_cast<int>(std::lround(half / spacing));
        h = half / n;
        const double e = 1e-9 * h;
        if (std::abs(std::remainder(0.5 * pr.well, h)) > e)
            throw std::invalid_argument("five-spot reference: the spacing must divide half a well");
        const int m = n + 1;
        nodes = m * m;
        unknown.assign(nodes, -1);
        held.assign(nodes, 0.0);
        area.assign(nodes, 0.0);
        for (int j = 0; j < m; ++j)
            for (int i = 0; i < m; ++i) {
                const double x = i * h, y = j * h;
                const int node = j * m + i;
                area[node] = h * h * ((i == 0 || i == n) ? 0.5 : 1.0) * ((j == 0 || j == n) ? 0.5 : 1.0);
                if (x <= pr.well + e && y <= pr.well + e)
                    held[node] = pr.p_in;
                else if (x >= half - 0.5 * pr.well - e && y >= half - 0.5 * pr.well - e)
                    held[node] = pr.p_out;
                else
                    unknown[node] = unknowns++;
            }
        std::vector<Eigen::Triplet<double>> t;
        b_fd = Eigen::VectorXd::Zero(unknowns);
        mass.resize(unknowns);
        auto edge = [&](int a, int b, double c) { // conductance c between nodes a and b
            for (const auto &[self, other] : {std::pair{a, b}, std::pair{b, a}}) {
                const int row = unknown[self], col = unknown[other];
                if (row < 0)
                    continue;
                t.emplace_back(row, row, c);
                if (col >= 0)
                    t.emplace_back(row, col, -c);
                else
                    b_fd[row] += c * held[other];
            }
        };
        for (int j = 0; j < m; ++j)
            for (int i = 0; i < m; ++i) {
                const int node = j * m + i;
                if (unknown[node] >= 0)
                    mass[unknown[node]] = area[node];
                if (i < n) // dual face of the x-edge: half as long on the y walls
                    edge(node, node + 1, (j == 0 || j == n) ? 0.5 : 1.0);
                if (j < n)
                    edge(node, node + m, (i == 0 || i == n) ? 0.5 : 1.0);
            }
        a_ff.resize(unknowns, unknowns);
        a_ff.setFromTriplets(t.begin(), t.end());
    }

    [[nodiscard]] FiveSpotField field(const FiveSpotProblem &pr, const Eigen::VectorXd &x) const {
        FiveSpotField f;
        f.side = pr.side;
        f.n = n;
        f.h = h;
        f.pressure.resize(nodes);
        for (int k = 0; k < nodes; ++k)
            f.pressure[k] = unknown[k] >= 0 ? x[unknown[k]] : held[k];
        return f;
    }
};

// Sparse Cholesky (fill-reducing ordering): exact to round-off, and one factorisation
// serves every time step.
using Solver = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>;

inline void factor(Solver &solver, const Eigen::SparseMatrix<double> &a) {
    solver.compute(a);
    if (solver.info() != Eigen::Success)
        throw std::runtime_error("five-spot reference: factorisation failed");
}

} // namespace detail

inline FiveSpotField five_spot_steady(const FiveSpotProblem &pr, double spacing) {
    const detail::QuarterGrid g(pr, spacing);
    detail::Solver solver;
    detail::factor(solver, g.a_ff);
    return g.field(pr, solver.solve(g.b_fd));
}

// p at t_end from p = 0, steps of at most dt_max (the last one shortened to land on t_end).
inline FiveSpotField five_spot_transient(const FiveSpotProblem &pr, double spacing, double t_end,
                                         double dt_max) {
    const detail::QuarterGrid g(pr, spacing);
    const int steps = std::max(2, static_cast<int>(std::ceil(t_end / dt_max)));
    const double dt = t_end / steps;
    // area dp/dt = D (b_fd - A_ff p): BE first, then BDF2 (3 p1 - 4 p0 + p_-1) / (2 dt).
    Eigen::VectorXd older = Eigen::VectorXd::Zero(g.unknowns), now = older;
    for (int s = 0; s < 2; ++s) {
        const double c = s == 0 ? 1.0 : 1.5;
        Eigen::SparseMatrix<double> sys = pr.diffusivity * g.a_ff;
        for (int r = 0; r < g.unknowns; ++r)
            sys.coeffRef(r, r) += c * g.mass[r] / dt;
        detail::Solver solver;
        detail::factor(solver, sys);
        for (int k = s; k < (s == 0 ? 1 : steps); ++k) {
            Eigen::VectorXd rhs = pr.diffusivity * g.b_fd;
            if (s == 0)
                rhs += g.mass.cwiseProduct(now) / dt;
            else
                rhs += g.mass.cwiseProduct(2.0 * now - 0.5 * older) / dt;
            Eigen::VectorXd next = solver.solve(rhs);
            older = now;
            now = next;
        }
    }
    return g.field(pr, now);
}

} // namespace ehm::reference
