// VTK XML output for ParaView. The binary payload goes into one raw appended block: it is compact,
// exact (no decimal round trip) and needs no base64 or zlib. Every array in the block is
// preceded by a UInt64 byte count, as header_type="UInt64" requires.
#include "ehm/io/vtu_writer.hpp"

#include "ehm/io/atomic_file.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <fmt/format.h>

namespace ehm::io {

namespace {

// Appends the bytes of trivially copyable values in little-endian order, whatever the host.
template <typename T> void append_le(std::string &out, const T *values, std::size_t count) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::size_t bytes = count * sizeof(T);
    const std::size_t start = out.size();
    out.resize(start + bytes);
    if (bytes == 0)
        return;
    std::memcpy(out.data() + start, values, bytes);
    if constexpr (std::endian::native == std::endian::big && sizeof(T) > 1) {
        for (std::size_t k = 0; k < count; ++k) {
            char *p = out.data() + start + k * sizeof(T);
            for (std::size_t a = 0, b = sizeof(T) - 1; a < b; ++a, --b)
                std::swap(p[a], p[b]);
        }
    }
}

template <typename T> void append_le(std::string &out, T value) {
    append_le(out, &value, 1);
}

// Attribute values come from user-chosen names and file names, so they must not break the XML.
std::string xml_escape(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (char c : text) {
        switch (c) {
        case '&':
            out += "&amp;";
            break;
        case '<':
            out += "&lt;";
            break;
        case '>':
            out += "&gt;";
            break;
        case '"':
            out += "&quot;";
            break;
        case '\'':
            out += "&apos;";
            break;
        default:
            out += c;
        }
    }
    return out;
}

// Plans the appended block while the XML header is written, so each DataArray's offset is the
// position its bytes will have; the bytes are then streamed from the arrays themselves (in
// pieces of a few hundred kilobytes), not copied into one block.
class AppendedBlock {
public:
    template <typename T> std::uint64_t add(const T *values, std::size_t count) {
        return add_generated<T>(count, [values](std::size_t k) { return values[k]; });
    }
    // An array whose k-th value is value_of(k).
    template <typename T, class ValueOf>
    std::uint64_t add_generated(std::size_t count, ValueOf value_of) {
        const std::uint64_t offset = size_;
        size_ += sizeof(std::uint64_t) + count * sizeof(T);
        parts_.push_back([count, value_of](const ByteSink &sink) {
            std::string piece;
            append_le(piece, static_cast<std::uint64_t>(count * sizeof(T)));
            sink(piece);
            constexpr std::size_t chunk = (1u << 18) / sizeof(T);
            std::vector<T> values;
            for (std::size_t first = 0; first < count; first += chunk) {
                const std::size_t n = std::min(chunk, count - first);
                values.resize(n);
                for (std::size_t k = 0; k < n; ++k)
                    values[k] = value_of(first + k);
                piece.clear();
                append_le(piece, values.data(), n);
                sink(piece);
            }
        });
        return offset;
    }
    void write(const ByteSink &sink) const {
        for (const auto &part : parts_)
            part(sink);
    }

private:
    std::uint64_t size_ = 0;
    std::vector<std::function<void(const ByteSink &)>> parts_;
};

void data_array(std::string &xml, std::string_view type, std::string_view name, int components,
                std::uint64_t offset) {
    xml += fmt::format("        <DataArray type=\"{}\" Name=\"{}\"", type, xml_escape(name));
    if (components > 0)
        xml += fmt::format(" NumberOfComponents=\"{}\"", components);
    xml += fmt::format(" format=\"appended\" offset=\"{}\"/>\n", offset);
}

} // namespace

void write_vtu(const std::filesystem::path &path, std::span<const std::array<double, 3>> points,
               std::span<const PointArray> arrays) {
    // std::array<double, 3> has no padding, so the point list is already the flat xyz array.
    static_assert(sizeof(std::array<double, 3>) == 3 * sizeof(double));
    write_vtu(
        path,
        std::span<const double>(reinterpret_cast<const double *>(points.data()), 3 * points.size()),
        3, arrays);
}

namespace {

// The .vtu of write_vtu, with "particle_id" when `particle_ids` is not empty (a piece), written
// by every rank when `own` (a piece) and by the writing rank only otherwise.
void write_grid(const std::filesystem::path &path, std::span<const double> coordinates,
                int dimension, std::span<const PointArray> arrays,
                std::span<const std::int64_t> particle_ids, bool own) {
    if (dimension < 1 || dimension > 3 || coordinates.size() % dimension != 0)
        throw std::invalid_argument(
            fmt::format("write_vtu: {} coordinates are not points of dimension {}",
                        coordinates.size(), dimension));
    const std::size_t n = coordinates.size() / static_cast<std::size_t>(dimension);
    for (const PointArray &a : arrays) {
        if (a.components < 1 || a.values.size() != n * static_cast<std::size_t>(a.components)) {
            throw std::invalid_argument(fmt::format(
                "write_vtu: array '{}' has {} values, expected {} points x {} components", a.name,
                a.values.size(), n, a.components));
        }
    }

    AppendedBlock block;
    std::string xml;
    xml += "<?xml version=\"1.0\"?>\n";
    xml += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
           "header_type=\"UInt64\">\n";
    xml += "  <UnstructuredGrid>\n";
    xml += fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, n);

    xml += "      <PointData>\n";
    for (const PointArray &a : arrays) {
        data_array(xml, "Float64", a.name, a.components,
                   block.add(a.values.data(), a.values.size()));
    }
    if (!particle_ids.empty())
        data_array(xml, "Int64", "particle_id", 0,
                   block.add(particle_ids.data(), particle_ids.size()));
    xml += "      </PointData>\n";

    xml += "      <Points>\n";
    const double *xyz = coordinates.data();
    const auto dim = static_cast<std::size_t>(dimension);
    data_array(xml, "Float64", "Points", 3,
               block.add_generated<double>(3 * n, [xyz, dim](std::size_t k) {
                   const std::size_t d = k % 3;
                   return d < dim ? xyz[(k / 3) * dim + d] : 0.0;
               }));
    xml += "      </Points>\n";

    // One VTK_VERTEX per particle, so ParaView draws the points without a Glyph filter.
    xml += "      <Cells>\n";
    data_array(xml, "Int64", "connectivity", 0,
               block.add_generated<std::int64_t>(
                   n, [](std::size_t k) { return static_cast<std::int64_t>(k); }));
    data_array(xml, "Int64", "offsets", 0, block.add_generated<std::int64_t>(n, [](std::size_t k) {
        return static_cast<std::int64_t>(k + 1);
    }));
    data_array(xml, "UInt8", "types", 0,
               block.add_generated<std::uint8_t>(n, [](std::size_t) { return std::uint8_t{1}; }));
    xml += "      </Cells>\n";

    xml += "    </Piece>\n";
    xml += "  </UnstructuredGrid>\n";
    xml += "  <AppendedData encoding=\"raw\">\n   _";
    const auto produce = [&](const ByteSink &sink) {
        sink(xml);
        block.write(sink);
        sink("\n  </AppendedData>\n</VTKFile>\n");
    };
    if (own)
        write_own_file_atomic(path, produce);
    else
        write_file_atomic(path, produce);
}

} // namespace

void write_vtu(const std::filesystem::path &path, std::span<const double> coordinates,
               int dimension, std::span<const PointArray> arrays) {
    write_grid(path, coordinates, dimension, arrays, {}, false);
}

void write_vtu_piece(const std::filesystem::path &path, std::span<const double> coordinates,
                     int dimension, std::span<const PointArray> arrays,
                     std::span<const std::int64_t> particle_ids) {
    const auto n = coordinates.size() / static_cast<std::size_t>(std::max(dimension, 1));
    if (particle_ids.size() != n)
        throw std::invalid_argument(
            fmt::format("write_vtu_piece: {} particle ids for {} points", particle_ids.size(), n));
    write_grid(path, coordinates, dimension, arrays, particle_ids, true);
}

void write_pvtu(const std::filesystem::path &path, std::span<const PointArray> arrays,
                std::span<const std::string> sources) {
    std::string xml;
    xml += "<?xml version=\"1.0\"?>\n";
    xml += "<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
           "header_type=\"UInt64\">\n";
    xml += "  <PUnstructuredGrid GhostLevel=\"0\">\n";
    xml += "    <PPointData>\n";
    for (const PointArray &a : arrays)
        xml += fmt::format("      <PDataArray type=\"Float64\" Name=\"{}\" "
                           "NumberOfComponents=\"{}\"/>\n",
                           xml_escape(a.name), a.components);
    xml += "      <PDataArray type=\"Int64\" Name=\"particle_id\"/>\n";
    xml += "    </PPointData>\n";
    xml += "    <PPoints>\n";
    xml += "      <PDataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\"/>\n";
    xml += "    </PPoints>\n";
    for (const std::string &source : sources)
        xml += fmt::format("    <Piece Source=\"{}\"/>\n", xml_escape(source));
    xml += "  </PUnstructuredGrid>\n";
    xml += "</VTKFile>\n";
    write_file_atomic(path, xml);
}

void write_pvd(const std::filesystem::path &path, std::span<const PvdEntry> entries) {
    std::string xml;
    xml += "<?xml version=\"1.0\"?>\n";
    xml += "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
    xml += "  <Collection>\n";
    for (const PvdEntry &e : entries) {
        // The steady result shares the initial state's time: a name (ParaView's block name)
        // and a comment tell it apart; readers ignore both.
        if (e.steady)
            xml += "    <!-- the steady state (seepage.integration = \"steady\") -->\n";
        // "{}" prints the shortest decimal that reads back to the same double.
        xml += fmt::format("    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"{}/>\n",
                           e.time, xml_escape(e.file), e.steady ? " name=\"steady\"" : "");
    }
    xml += "  </Collection>\n";
    xml += "</VTKFile>\n";
    write_file_atomic(path, xml);
}

} // namespace ehm::io
