#include "ehm/time/history_log.hpp"

#include <fmt/format.h>

namespace ehm {

void HistoryLog::open(const std::filesystem::path &path, bool throttled) {
    std::string header = "step,time_s";
    for (const auto &c : columns_)
        header += "," + c.name;
    log_.emplace(path, header);
    throttled_ = throttled;
}

void HistoryLog::row(long step, double time) {
    std::string row = fmt::format("{},{:.9g}", step, time);
    for (const auto &c : columns_)
        row += fmt::format(",{:.9g}", c.value());
    row += "\n";
    if (throttled_)
        log_->append_throttled(row);
    else
        log_->append(row);
}

} // namespace ehm
