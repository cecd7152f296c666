// Writes the independent finite-volume five-spot pressure along the diagonal y = x (CSV:
// distance_m,x_m,y_m,pressure_Pa, every 0.5 m), steady or at a time from the dry start, for
// docs/validation.md.
// Usage: five_spot_fd SPACING_m OUT.csv [TIME_s DIFFUSIVITY_m2/s DT_MAX_s]
#include "../five_spot_reference.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

int main(int argc, char **argv) {
    if (argc != 3 && argc != 6) {
        std::fprintf(stderr, "usage: %s SPACING_m OUT.csv [TIME_s DIFFUSIVITY_m2/s DT_MAX_s]\n",
                     argv[0]);
        return 2;
    }
    const double spacing = std::atof(argv[1]);
    ehm::reference::FiveSpotProblem pr;
    ehm::reference::FiveSpotField f;
    if (argc == 3) {
        f = ehm::reference::five_spot_steady(pr, spacing);
    } else {
        pr.diffusivity = std::atof(argv[4]);
        f = ehm::reference::five_spot_transient(pr, spacing, std::atof(argv[3]), std::atof(argv[5]));
    }
    FILE *out = std::fopen(argv[2], "w");
    if (!out)
        return 1;
    std::fprintf(out, "distance_m,x_m,y_m,pressure_Pa\n");
    for (int k = 0; k <= 800; ++k) {
        const double x = 0.5 * k;
        std::fprintf(out, "%.6f,%.6f,%.6f,%.9g\n", std::sqrt(2.0) * x, x, x, f.at(x, x));
    }
    std::fclose(out);
    return 0;
}
