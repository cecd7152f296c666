#pragma once
// Helpers for the end-to-end tests: a quiet run into a fresh temporary folder, and CSV columns.
#include "ehm/sim/driver.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ehm::testing {

inline std::filesystem::path run_quietly(const Scenario &sc, nlohmann::json *summary = nullptr) {
    const auto out = std::filesystem::temp_directory_path() / ("ehm-test-" + sc.name);
    std::filesystem::remove_all(out);
    RunOptions opt;
    opt.out = out;
    opt.quiet = true;
    const auto s = run_scenario(sc, opt);
    if (summary)
        *summary = s;
    return out;
}

// A whole file as bytes (for byte-identical comparisons of run outputs).
inline std::string slurp(const std::filesystem::path &p) {
    std::ifstream in(p, std::ios::binary);
    if (!in)
        throw std::runtime_error("cannot read " + p.string());
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The column of a CSV file named in its header line, as numbers.
inline std::vector<double> csv_column(const std::filesystem::path &path, const std::string &name) {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    std::vector<std::string> header;
    std::stringstream hs(line);
    for (std::string cell; std::getline(hs, cell, ',');)
        header.push_back(cell);
    const auto k = std::find(header.begin(), header.end(), name) - header.begin();
    if (k == static_cast<long>(header.size()))
        throw std::runtime_error("no column " + name + " in " + path.string());
    std::vector<double> out;
    while (std::getline(in, line)) {
        std::stringstream ss(line);
        std::string cell;
        for (long c = 0; c <= k; ++c)
            std::getline(ss, cell, ',');
        out.push_back(std::stod(cell));
    }
    return out;
}

} // namespace ehm::testing
