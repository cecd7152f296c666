#include "ehm/io/csv_log.hpp"

#include <fmt/format.h>
#include <sstream>

namespace ehm {

std::string FrameList::text() const {
    std::string out;
    for (const auto &e : entries_)
        out += fmt::format("{:.17g} {}{}\n", e.time, e.file, e.steady ? " steady" : "");
    return out;
}

void FrameList::restore(const std::string &text) {
    entries_.clear();
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
        std::istringstream in(line);
        double time = 0.0;
        std::string file, mark;
        if (in >> time >> file)
            entries_.push_back({time, file, (in >> mark) && mark == "steady"});
    }
    io::write_pvd(pvd_, entries_);
}

} // namespace ehm
