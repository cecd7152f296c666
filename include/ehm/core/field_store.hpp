#pragma once
// The field store: the named per-particle arrays of a run, each with its flags, as SPHinXsys'
// registerVariable / addVariableToWrite / addVariableToRestart. Two kinds of entry:
//   - kept state (flag `kept`): an array, value or text a stage owns and the next step depends
//     on. The store refers to it in place (the stage's kernels keep their plain vectors), and
//     the checkpoint is written and read from this one list, in registration order.
//   - frame fields (flag `frame`): a per-particle quantity for output, computed on demand
//     once per frame from the stages' state and cached until the next frame. The VTU writer,
//     the maps, the line samples and the probes read them by name; the VTU writer writes
//     those whose output key (a name of `output.fields`) is requested.
// A new field is one registration: nothing else has to learn its name.
#include "ehm/core/types.hpp"
#include "ehm/io/checkpoint.hpp"
#include "ehm/io/checkpoint_pieces.hpp"

#include <deque>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace ehm {

enum FieldFlag : unsigned { kept = 1u, frame = 2u };

// A frame field: `components` doubles per particle (1 scalar, 3 vector with z = 0 in 2D,
// 9 tensor in row-major order), for `count` particles (owned, or owned and ghosts for fields
// that line samples read near walls).
struct FrameField {
    std::string key;  // the output.fields name that writes it ("stress"); "" = always written
    std::string name; // the array name in the frames ("stress_Pa")
    int components = 1;
    std::function<void(std::vector<double> &)> compute; // fills `values`
    std::vector<double> values;
    long stamp = -1; // the frame the values belong to

    // Component c of particle i.
    [[nodiscard]] double at(Index i, int c = 0) const {
        return values[static_cast<std::size_t>(i) * components + c];
    }
};

// Fills a frame field of `n` particles from value(i): a scalar, or a Dim-vector written as
// three components (z = 0 in 2D).
template <class F> void fill_scalars(std::vector<double> &v, Index n, F &&value) {
    v.resize(static_cast<std::size_t>(n));
    for (Index i = 0; i < n; ++i)
        v[i] = value(i);
}
template <int Dim, class F> void fill_vectors(std::vector<double> &v, Index n, F &&value) {
    v.assign(3 * static_cast<std::size_t>(n), 0.0);
    for (Index i = 0; i < n; ++i) {
        const Vec<Dim> x = value(i);
        for (int d = 0; d < Dim; ++d)
            v[3 * i + d] = x[d];
    }
}

class FieldStore {
public:
    // Kept state, referred to in place. Arrays must keep their length between save and
    // restore, except `keep_growing` ones (the curve of a run), which are read back whole.
    // `rows` of a distributed run: the entries this rank writes into its checkpoint piece
    // (checkpoint_pieces.hpp); without them the array goes whole into the manifest.
    template <class T>
    void keep(const std::string &name, std::vector<T> &values, io::KeptRows rows = {});
    template <class T>
    void keep_growing(const std::string &name, std::vector<T> &values, io::KeptRows rows = {});
    template <int R, int C>
    void keep(const std::string &name, std::vector<Eigen::Matrix<double, R, C>> &values,
              io::KeptRows rows = {});
    template <int R, int C>
    void keep(const std::string &name, std::span<Eigen::Matrix<double, R, C>> values,
              io::KeptRows rows = {});
    template <class T> void keep_value(const std::string &name, T &value);
    void keep_text(const std::string &name, std::function<std::string()> get,
                   std::function<void(std::string)> set);
    // Logs kept in memory (CsvLog: text() and restore()), under "<prefix>.<name>".
    template <class Log>
    void keep_logs(const std::string &prefix, const std::vector<std::string> &names,
                   std::vector<Log> &logs) {
        for (std::size_t k = 0; k < logs.size(); ++k)
            keep_text(
                prefix + "." + names[k], [&logs, k] { return logs[k].text(); },
                [&logs, k](std::string text) { logs[k].restore(std::move(text)); });
    }
    // State held inside another object (a solver's previous solution): its own save and
    // restore under `name`.
    void keep_custom(const std::string &name, std::function<void(io::CheckpointWriter &)> save,
                     std::function<void(const io::CheckpointReader &)> restore) {
        kept_.push_back({name, std::move(save), std::move(restore)});
    }

    void save(io::CheckpointWriter &w) const;
    // Fills every kept entry; throws RunError naming a missing or mismatched section.
    void restore(const io::CheckpointReader &r) const;
    [[nodiscard]] std::vector<std::string> kept_names() const;
    // The kept arrays registered with rows (a distributed run's checkpoint pieces).
    [[nodiscard]] std::span<const io::DistributedSection> distributed() const {
        return distributed_;
    }

    // Frame fields.
    void add_frame_field(std::string key, std::string name, int components,
                         std::function<void(std::vector<double> &)> compute);
    // Starts a new frame: every field is computed again when next read. `steady` marks the
    // result of a steady solve (seepage.integration = "steady"), which has the initial state's
    // time and step; the output stages write the mark (lines/*.csv, fields.pvd).
    void next_frame(bool steady = false) {
        ++frame_;
        steady_frame_ = steady;
    }
    [[nodiscard]] bool steady_frame() const { return steady_frame_; }
    // The state changed outside a frame (a read between frames): every field is computed
    // again when next read, in the same frame.
    void invalidate() { ++frame_; }
    // The values of this frame, computed on the first read. Throws RunError for an unknown name.
    const FrameField &field(std::string_view name);
    [[nodiscard]] bool has_field(std::string_view name) const;
    // The fields written under an output key, in registration order.
    [[nodiscard]] std::vector<std::string> fields_of(std::string_view key) const;
    // Every frame field's array name, in registration order.
    [[nodiscard]] std::vector<std::string> field_names() const;

private:
    struct Kept {
        std::string name;
        std::function<void(io::CheckpointWriter &)> save;
        std::function<void(const io::CheckpointReader &)> restore;
    };
    void mark_distributed(const std::string &name, io::KeptRows rows, int width) {
        if (rows.distributed())
            distributed_.push_back({name, rows, width});
    }

    std::vector<Kept> kept_;
    std::vector<io::DistributedSection> distributed_;
    std::deque<FrameField> fields_; // stable addresses
    long frame_ = 0;
    bool steady_frame_ = false;
};

// ---- templates ----

template <class T>
void FieldStore::keep(const std::string &name, std::vector<T> &values, io::KeptRows rows) {
    mark_distributed(name, rows, 1);
    kept_.push_back({name,
                     [&values, name](io::CheckpointWriter &w) {
                         w.add<T>(name, std::span<const T>(values));
                     },
                     [&values, name](const io::CheckpointReader &r) {
                         r.fill<T>(name, std::span<T>(values));
                     }});
}

template <class T>
void FieldStore::keep_growing(const std::string &name, std::vector<T> &values, io::KeptRows rows) {
    mark_distributed(name, rows, 1);
    kept_.push_back({name,
                     [&values, name](io::CheckpointWriter &w) {
                         w.add<T>(name, std::span<const T>(values));
                     },
                     [&values, name](const io::CheckpointReader &r) { values = r.get<T>(name); }});
}

template <int R, int C>
void FieldStore::keep(const std::string &name, std::vector<Eigen::Matrix<double, R, C>> &values,
                      io::KeptRows rows) {
    using M = Eigen::Matrix<double, R, C>;
    mark_distributed(name, rows, R * C);
    // The vector, not a span of it: it may be resized between registration and use.
    kept_.push_back({name,
                     [&values, name](io::CheckpointWriter &w) {
                         w.add_matrices<R, C>(name, std::span<const M>(values));
                     },
                     [&values, name](const io::CheckpointReader &r) {
                         r.fill_matrices<R, C>(name, std::span<M>(values));
                     }});
}

template <int R, int C>
void FieldStore::keep(const std::string &name, std::span<Eigen::Matrix<double, R, C>> values,
                      io::KeptRows rows) {
    using M = Eigen::Matrix<double, R, C>;
    mark_distributed(name, rows, R * C);
    kept_.push_back({name,
                     [values, name](io::CheckpointWriter &w) {
                         w.add_matrices<R, C>(name, std::span<const M>(values));
                     },
                     [values, name](const io::CheckpointReader &r) {
                         r.fill_matrices<R, C>(name, values);
                     }});
}

template <class T> void FieldStore::keep_value(const std::string &name, T &value) {
    kept_.push_back({name, [&value, name](io::CheckpointWriter &w) { w.add_value<T>(name, value); },
                     [&value, name](const io::CheckpointReader &r) {
                         value = r.value<T>(name);
                     }});
}

} // namespace ehm
