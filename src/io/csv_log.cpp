#include "ehm/io/csv_log.hpp"

#include <fmt/format.h>
#include <sstream>

namespace ehm {

std::string FrameList::text() const {
    std::string out;
    for (const auto &e : entries_)
        out += fmt::format("{:.17g} {}\n", e.time, e.file);
    return out;
}

void FrameList::restore(const std::string &text) {
    entries_.clear();
    std::istringstream in(text);
    double time = 0.0;
    std::string file;
    while (in >> time >> file)
        entries_.push_back({time, file});
    io::write_pvd(pvd_, entries_);
}

} // namespace ehm
