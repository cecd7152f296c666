// Writes the independent finite-difference steady five-spot pressure along the diagonal
// y = x (CSV: distance_m,x_m,y_m,pressure_Pa), for docs/validation.md.
// Usage: five_spot_fd CELLS_PER_SIDE OUT.csv
#include "../five_spot_reference.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

int main(int argc, char **argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: %s CELLS_PER_SIDE OUT.csv\n", argv[0]);
        return 2;
    }
    const int n = std::atoi(argv[1]);
    const auto f = ehm::reference::five_spot_steady(400, 12, 8e6, -8e6, n);
    FILE *out = std::fopen(argv[2], "w");
    if (!out)
        return 1;
    std::fprintf(out, "distance_m,x_m,y_m,pressure_Pa\n");
    for (int k = 0; k <= 400; ++k) {
        const double x = k;
        std::fprintf(out, "%.6f,%.6f,%.6f,%.9g\n", std::sqrt(2.0) * x, x, x, f.at(x, x));
    }
    std::fclose(out);
    return 0;
}
