#pragma once
// Cubic B-spline kernel (Monaghan) with support radius delta = 2h. The paper's influence
// radius delta (section 2.2, "3.015 dx") is the support radius.
#include <cmath>
#include <numbers>

namespace ehm {

template <int Dim> class CubicSpline {
public:
    explicit CubicSpline(double support_radius)
        : h_(0.5 * support_radius), sigma_(Dim == 2 ? 10.0 / (7.0 * std::numbers::pi * h_ * h_)
                                                    : 1.0 / (std::numbers::pi * h_ * h_ * h_)) {}

    [[nodiscard]] double value(double r) const {
        const double q = r / h_;
        if (q >= 2.0)
            return 0.0;
        if (q >= 1.0)
            return sigma_ * 0.25 * std::pow(2.0 - q, 3);
        return sigma_ * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
    }
    // dW/dr
    [[nodiscard]] double derivative(double r) const {
        const double q = r / h_;
        if (q >= 2.0)
            return 0.0;
        if (q >= 1.0)
            return -sigma_ * 0.75 * (2.0 - q) * (2.0 - q) / h_;
        return sigma_ * (-3.0 * q + 2.25 * q * q) / h_;
    }
    [[nodiscard]] double support() const { return 2.0 * h_; }

private:
    double h_;
    double sigma_;
};

} // namespace ehm
