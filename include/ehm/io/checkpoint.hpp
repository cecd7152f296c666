#pragma once
// The checkpoint file: a versioned binary container of named sections (arrays of plain values
// or text), with a CRC-32 of everything after the header so that a torn or damaged file is
// recognised and skipped. Little-endian, as written by the x86-64 and ARM64 machines the
// project runs on.
//
//   "EHMSPHCK" (8 bytes) | format version u32 | section count u32 | CRC-32 of the rest u32
//   per section: name length u32, name, element size u32, element count u64, bytes
//
// A distributed run's checkpoint is a manifest and one piece per rank (checkpoint_pieces.hpp);
// the reader of a manifest reads its pieces too and gives the sections whole, so whoever
// restores a run sees one checkpoint whatever the rank count that wrote it.
#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace ehm::io {

inline constexpr std::uint32_t checkpoint_version = 1;

class CheckpointWriter {
public:
    template <class T> void add(const std::string &name, std::span<const T> values) {
        static_assert(std::is_trivially_copyable_v<T>);
        add_bytes(name, sizeof(T), values.size(), values.data());
    }
    template <class T> void add_value(const std::string &name, const T &value) {
        add<T>(name, std::span<const T>(&value, 1));
    }
    // Fixed-size Eigen vectors and matrices (not trivially copyable by the trait): stored as
    // doubles, each in Eigen's (column-major) order.
    template <int R, int C>
    void add_matrices(const std::string &name, std::span<const Eigen::Matrix<double, R, C>> m) {
        std::vector<double> flat(m.size() * R * C);
        for (std::size_t i = 0; i < m.size(); ++i)
            Eigen::Map<Eigen::Matrix<double, R, C>>(flat.data() + i * R * C) = m[i];
        add<double>(name, flat);
    }
    template <int D>
    void add_vectors(const std::string &name, std::span<const Eigen::Matrix<double, D, 1>> v) {
        add_matrices<D, 1>(name, v);
    }
    void add_text(const std::string &name, const std::string &text) {
        add_bytes(name, 1, text.size(), text.data());
    }
    // `count` values of `size` bytes each.
    void add_bytes(const std::string &name, std::size_t size, std::size_t count, const void *data);

    // Written atomically (temporary name, then rename) by rank 0 (io::writes_output), or by
    // this process whatever the rank with `own`; returns the CRC-32 written in its header.
    std::uint32_t write(const std::filesystem::path &path, bool own = false) const;

    struct Section {
        std::string name;
        std::size_t size = 0, count = 0;
        std::string bytes;
    };
    [[nodiscard]] const std::vector<Section> &sections() const { return sections_; }

private:
    std::vector<Section> sections_;
};

class CheckpointReader {
public:
    // Reads and verifies the file, and a manifest's pieces; throws RunError naming the file
    // and what is wrong.
    explicit CheckpointReader(const std::filesystem::path &path);

    // The CRC-32 of the file's sections (its header's).
    [[nodiscard]] std::uint32_t crc() const { return crc_; }
    // The pieces a manifest was read from (0 for a checkpoint in one file).
    [[nodiscard]] int pieces() const { return pieces_; }

    [[nodiscard]] bool has(const std::string &name) const { return sections_.count(name) != 0; }
    template <class T> [[nodiscard]] std::vector<T> get(const std::string &name) const {
        static_assert(std::is_trivially_copyable_v<T>);
        const auto &s = section(name, sizeof(T));
        std::vector<T> out(s.count);
        if (s.count)
            std::memcpy(out.data(), s.bytes.data(), s.count * sizeof(T));
        return out;
    }
    template <class T> [[nodiscard]] T value(const std::string &name) const {
        const auto v = get<T>(name);
        if (v.size() != 1)
            fail(name, "is not a single value");
        return v[0];
    }
    // Copies a section into an existing array of the same length.
    template <class T> void fill(const std::string &name, std::span<T> into) const {
        const auto v = get<T>(name);
        if (v.size() != into.size())
            fail(name, "has " + std::to_string(v.size()) + " values, the run has " +
                           std::to_string(into.size()));
        std::copy(v.begin(), v.end(), into.begin());
    }
    template <int R, int C>
    void fill_matrices(const std::string &name, std::span<Eigen::Matrix<double, R, C>> into) const {
        const auto flat = get<double>(name);
        if (flat.size() != into.size() * R * C)
            fail(name, "has " + std::to_string(flat.size() / (R * C)) + " entries, the run has " +
                           std::to_string(into.size()));
        for (std::size_t i = 0; i < into.size(); ++i)
            into[i] = Eigen::Map<const Eigen::Matrix<double, R, C>>(flat.data() + i * R * C);
    }
    template <int D>
    void fill_vectors(const std::string &name, std::span<Eigen::Matrix<double, D, 1>> into) const {
        fill_matrices<D, 1>(name, into);
    }
    [[nodiscard]] std::string text(const std::string &name) const {
        const auto &s = section(name, 1);
        return s.bytes;
    }

private:
    struct Section {
        std::size_t size = 0, count = 0;
        std::string bytes;
    };
    [[nodiscard]] const Section &section(const std::string &name, std::size_t size) const;
    [[noreturn]] void fail(const std::string &name, const std::string &what) const;
    // Reads the pieces a manifest lists and puts each distributed section together
    // (checkpoint_pieces.cpp).
    void merge_pieces();
    std::filesystem::path path_;
    std::map<std::string, Section> sections_;
    std::uint32_t crc_ = 0;
    int pieces_ = 0;
};

} // namespace ehm::io
