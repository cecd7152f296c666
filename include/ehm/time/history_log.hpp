#pragma once
// history.csv: "step,time_s" and then the columns the stages register, each a value read when
// the row is written (after every stage's history hook). Kept in memory and in checkpoints.
#include "ehm/io/csv_log.hpp"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace ehm {

class HistoryLog {
public:
    // Columns are added before open(); each is written with 9 significant digits.
    void add_column(std::string name, std::function<double()> value) {
        columns_.push_back({std::move(name), std::move(value)});
    }
    void open(const std::filesystem::path &path, bool throttled);
    void row(long step, double time);
    void flush() {
        if (log_)
            log_->flush();
    }
    [[nodiscard]] std::string text() const { return log_ ? log_->text() : std::string(); }
    void restore(std::string text) { log_->restore(std::move(text)); }

private:
    struct Column {
        std::string name;
        std::function<double()> value;
    };
    std::vector<Column> columns_;
    std::optional<CsvLog> log_;
    bool throttled_ = false;
};

} // namespace ehm
