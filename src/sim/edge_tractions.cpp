#include "ehm/sim/edge_tractions.hpp"

#include "ehm/time/ramp.hpp"

#include <cmath>
#include <fmt/format.h>

namespace ehm {

template <int Dim>
EdgeTractions<Dim>::EdgeTractions(const Scenario &sc, const SolidSetup<Dim> &solid)
    : sc_(sc), setup_(solid) {
    const auto &p = solid.particles;
    const double face = std::pow(sc.spacing, Dim - 1);
    for (std::size_t k = 0; k < sc.tractions.size(); ++k) {
        const auto &t = sc.tractions[k];
        const int axis = edge_axis(t.edge, Dim);
        const bool high = edge_is_high(t.edge);
        const double edge = high ? solid.sample.hi[axis] : solid.sample.lo[axis];
        Vec<Dim> inward = Vec<Dim>::Zero();
        inward[axis] = high ? -1.0 : 1.0;
        std::vector<Index> row;
        std::vector<Vec<Dim>> unit;
        for (Index i = 0; i < p.owned; ++i)
            if (solid.kind[i] == SolidKind::Rock &&
                std::abs(p.position[i][axis] - edge) < 0.5 * sc.spacing * (1.0 + 1e-9)) {
                row.push_back(i);
                unit.push_back(face / p.volume[i] * inward);
            }
        if (row.empty())
            throw InputError(t.place, fmt::format("loading.tractions.{}: no rock particle on the "
                                                  "{} edge",
                                                  k, edge_name(t.edge)));
        loaded_.push_back(std::move(row));
        unit_.push_back(std::move(unit));
        inward_.push_back(inward);
    }
    load_.assign(p.owned, Vec<Dim>::Zero());
    detached_.assign(p.owned, 0);
    links_changed(*solid.solid); // a flaw can leave a loaded particle detached from the start
}

// Without contact a detached particle has nothing left to pass the load on, and would fly
// off; with contact it still presses on its neighbours, so the load stays (a confined sample
// stays confined after it fails).
template <int Dim> void EdgeTractions<Dim>::links_changed(const SolidModel<Dim> &solid) {
    if (solid.contact() && solid.contact()->parameters().cracks)
        return;
    for (const auto &row : loaded_)
        for (Index i : row)
            if (!detached_[i] && solid.detached(i))
                detached_[i] = 1, steady_ = false;
}

template <int Dim> void EdgeTractions<Dim>::apply(double t, SolidModel<Dim> &solid) {
    if (loaded_.empty() || steady_)
        return;
    bool rising = false;
    std::fill(load_.begin(), load_.end(), Vec<Dim>::Zero());
    for (std::size_t k = 0; k < loaded_.size(); ++k) {
        const auto &tr = sc_.tractions[k];
        const double scale = cosine_ramp(t, tr.ramp);
        rising = rising || t < tr.ramp;
        for (std::size_t q = 0; q < loaded_[k].size(); ++q)
            if (!detached_[loaded_[k][q]])
                load_[loaded_[k][q]] += (tr.pressure * scale) * unit_[k][q];
    }
    solid.set_edge_load(load_);
    steady_ = !rising;
}

template <int Dim>
double EdgeTractions<Dim>::displacement(std::size_t k, const SolidModel<Dim> &solid) const {
    // The row's mean displacement: work-conjugate to the pressure, which loads every particle
    // of the row alike (the load's work is p times the area times this).
    const auto &p = setup_.particles;
    double sum = 0.0;
    for (Index i : loaded_[k])
        sum += inward_[k].dot(solid.position()[i] - p.position[i]);
    return sum / double(loaded_[k].size());
}

template <int Dim> Vec<Dim> EdgeTractions<Dim>::total_per_pascal(std::size_t k) const {
    Vec<Dim> total = Vec<Dim>::Zero();
    for (std::size_t q = 0; q < loaded_[k].size(); ++q)
        total += setup_.particles.volume[loaded_[k][q]] * unit_[k][q];
    return total;
}

template <int Dim> std::vector<std::string> EdgeTractions<Dim>::column_names() const {
    std::vector<std::string> names;
    for (const auto &t : sc_.tractions)
        names.push_back(fmt::format("{}_displacement_m", edge_name(t.edge)));
    return names;
}

template class EdgeTractions<2>;
template class EdgeTractions<3>;

} // namespace ehm
