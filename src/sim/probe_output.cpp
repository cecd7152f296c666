#include "ehm/sim/probe_output.hpp"

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

namespace ehm {

template <int Dim>
ProbeOutput<Dim>::ProbeOutput(const Scenario &sc, const Particles<Dim> &particles,
                              FieldStore &store, const std::filesystem::path &out, bool coupled)
    : store_(store), coupled_(coupled), biot_(sc.hydraulics.biot_coefficient) {
    const std::string header =
        std::string(Dim == 2 ? "time_s,sxx_Pa,syy_Pa,sxy_Pa,szz_Pa,s1_Pa,s2_Pa,s3_Pa"
                             : "time_s,sxx_Pa,syy_Pa,szz_Pa,sxy_Pa,syz_Pa,sxz_Pa,s1_Pa,s2_Pa,"
                               "s3_Pa") +
        (coupled ? ",pressure_Pa,s1_effective_Pa" : "");
    for (const auto &pr : sc.output.probes) {
        names_.push_back(pr.name);
        samplers_.emplace_back(LineSpec{pr.name, pr.at, pr.at, 1}, particles,
                               sc.horizon * sc.spacing);
        logs_.emplace_back(out / "probes" / (pr.name + ".csv"), header);
    }
}

template <int Dim> void ProbeOutput<Dim>::register_fields(Registry &registry) {
    registry.fields.keep_logs("probe", names_, logs_);
}

template <int Dim> void ProbeOutput<Dim>::frame(long, double time) {
    if (samplers_.empty())
        return;
    const auto &sig = store_.field("stress_Pa");
    for (std::size_t k = 0; k < samplers_.size(); ++k) {
        Eigen::Matrix3d m;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
                m(r, c) = samplers_[k].sample(0, sig, 3 * r + c);
        const auto ev =
            Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m, Eigen::EigenvaluesOnly).eigenvalues();
        std::string row =
            Dim == 2
                ? fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}", time,
                              m(0, 0), m(1, 1), m(0, 1), m(2, 2), ev[2], ev[1], ev[0])
                : fmt::format(
                      "{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}",
                      time, m(0, 0), m(1, 1), m(2, 2), m(0, 1), m(1, 2), m(0, 2), ev[2], ev[1],
                      ev[0]);
        if (coupled_) {
            const double p = samplers_[k].sample(0, store_.field("pressure_Pa"));
            row += fmt::format(",{:.9g},{:.9g}", p, ev[2] + biot_ * p);
        }
        logs_[k].append(row + "\n");
    }
}

template class ProbeOutput<2>;
template class ProbeOutput<3>;

} // namespace ehm
