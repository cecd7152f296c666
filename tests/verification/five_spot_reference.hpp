#pragma once
// An independent steady solution of the five-spot patch-well problem: a cell-centred
// five-point finite-difference Laplace solve, no-flow walls (zero flux through the outer
// faces), wells as held cells (12 x 12 m squares at the corners at +p, one at the centre at
// -p). Shares no code with the SPH model; the steady pressure does not depend on kappa or S.
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>
#include <cmath>
#include <vector>

namespace ehm::reference {

struct FiveSpotField {
    int n = 0;                    // cells per side
    double h = 0;                 // cell size (m)
    std::vector<double> pressure; // n x n, index j * n + i

    // Bilinear interpolation at (x, y).
    [[nodiscard]] double at(double x, double y) const {
        const double fx = std::clamp(x / h - 0.5, 0.0, n - 1.0),
                     fy = std::clamp(y / h - 0.5, 0.0, n - 1.0);
        const int i = std::min(static_cast<int>(fx), n - 2),
                  j = std::min(static_cast<int>(fy), n - 2);
        const double a = fx - i, b = fy - j;
        auto p = [&](int ii, int jj) { return pressure[static_cast<std::size_t>(jj) * n + ii]; };
        return (1 - a) * (1 - b) * p(i, j) + a * (1 - b) * p(i + 1, j) + (1 - a) * b * p(i, j + 1) +
               a * b * p(i + 1, j + 1);
    }
};

inline FiveSpotField five_spot_steady(double side, double well, double p_in, double p_out, int n) {
    FiveSpotField f;
    f.n = n;
    f.h = side / n;
    const double c0 = 0.5 * side - 0.5 * well, c1 = 0.5 * side + 0.5 * well;
    auto held = [&](int i, int j, double &p) {
        const double x = (i + 0.5) * f.h, y = (j + 0.5) * f.h;
        // Closed squares, as the SPH model holds the particles whose centres lie in them.
        const double e = 1e-9 * f.h;
        const bool lo_x = x <= well + e, hi_x = x >= side - well - e, lo_y = y <= well + e,
                   hi_y = y >= side - well - e;
        if ((lo_x || hi_x) && (lo_y || hi_y))
            return p = p_in, true;
        if (x >= c0 - e && x <= c1 + e && y >= c0 - e && y <= c1 + e)
            return p = p_out, true;
        return false;
    };
    std::vector<int> unknown(static_cast<std::size_t>(n) * n, -1);
    std::vector<double> fixed_value(unknown.size(), 0.0);
    int m = 0;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            double p;
            if (held(i, j, p))
                fixed_value[j * n + i] = p;
            else
                unknown[j * n + i] = m++;
        }
    std::vector<Eigen::Triplet<double>> t;
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(m);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const int row = unknown[j * n + i];
            if (row < 0)
                continue;
            double diag = 0;
            const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
            for (int k = 0; k < 4; ++k) {
                const int ii = i + di[k], jj = j + dj[k];
                if (ii < 0 || jj < 0 || ii >= n || jj >= n)
                    continue; // no-flow wall
                diag += 1;
                const int col = unknown[jj * n + ii];
                if (col >= 0)
                    t.emplace_back(row, col, -1.0);
                else
                    rhs[row] += fixed_value[jj * n + ii];
            }
            t.emplace_back(row, row, diag);
        }
    Eigen::SparseMatrix<double> a(m, m);
    a.setFromTriplets(t.begin(), t.end());
    Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper,
                             Eigen::IncompleteCholesky<double>>
        cg;
    cg.setTolerance(1e-12);
    cg.compute(a);
    const Eigen::VectorXd x = cg.solve(rhs);
    f.pressure.resize(unknown.size());
    for (std::size_t k = 0; k < unknown.size(); ++k)
        f.pressure[k] = unknown[k] >= 0 ? x[unknown[k]] : fixed_value[k];
    return f;
}

} // namespace ehm::reference
