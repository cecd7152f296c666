#include "ehm/sim/line_output.hpp"

#include <fmt/format.h>

namespace ehm {

template <int Dim>
LineOutput<Dim>::LineOutput(const Scenario &sc, const Particles<Dim> &particles, FieldStore &store,
                            const std::filesystem::path &out)
    : store_(store), steady_(sc.seepage.integration == Integration::Steady) {
    std::string header = "time_s,distance_m,x_m,y_m";
    if (Dim == 3)
        header += ",z_m";
    header += ",pressure_Pa,head_m,darcy_x_m_per_s,darcy_y_m_per_s";
    if (Dim == 3)
        header += ",darcy_z_m_per_s";
    header += ",damage,permeability_m_per_s";
    if (steady_) // the result and the initial state both have t = 0: the last column tells
        header += ",steady";
    for (const auto &line : sc.output.lines) {
        names_.push_back(line.name);
        samplers_.emplace_back(line, particles, sc.horizon * sc.spacing);
        logs_.emplace_back(out / "lines" / (line.name + ".csv"), header);
    }
}

template <int Dim> void LineOutput<Dim>::register_fields(Registry &registry) {
    registry.fields.keep_logs("line", names_, logs_);
}

template <int Dim> void LineOutput<Dim>::frame(long, double time) {
    if (samplers_.empty())
        return;
    const auto &head = store_.field("head_m");
    const auto &darcy = store_.field("darcy_velocity_m_per_s");
    const auto &damage = store_.field("damage");
    const auto &kappa = store_.field("permeability_m_per_s");
    for (std::size_t k = 0; k < samplers_.size(); ++k) {
        const auto &s = samplers_[k];
        std::string rows;
        for (int q = 0; q < s.points(); ++q) {
            const auto x = s.point(q);
            const double h = s.sample(q, head);
            rows += fmt::format("{:.9g},{:.9g}", time, s.distance(q));
            for (int d = 0; d < Dim; ++d)
                rows += fmt::format(",{:.9g}", x[d]);
            rows += fmt::format(",{:.9g},{:.9g}", water_unit_weight * h, h);
            for (int d = 0; d < Dim; ++d)
                rows += fmt::format(",{:.9g}", s.sample(q, darcy, d));
            rows += fmt::format(",{:.6g},{:.6g}", s.sample(q, damage), s.sample(q, kappa));
            if (steady_)
                rows += store_.steady_frame() ? ",1" : ",0";
            rows += '\n';
        }
        logs_[k].append(rows);
    }
}

template class LineOutput<2>;
template class LineOutput<3>;

} // namespace ehm
