#include "ehm/io/checkpoint.hpp"

#include "ehm/core/error.hpp"
#include "ehm/io/atomic_file.hpp"

#include <fmt/format.h>
#include <fstream>
#include <iterator>
#include <zlib.h>

namespace ehm::io {
namespace {

constexpr char magic[8] = {'E', 'H', 'M', 'S', 'P', 'H', 'C', 'K'};

template <class T> void put(std::string &out, T v) {
    out.append(reinterpret_cast<const char *>(&v), sizeof(T));
}

std::uint32_t crc32_of(const std::string &bytes) {
    uLong c = crc32(0L, Z_NULL, 0);
    std::size_t at = 0;
    while (at < bytes.size()) { // zlib takes uInt lengths
        const auto n = static_cast<uInt>(std::min<std::size_t>(bytes.size() - at, 1u << 30));
        c = crc32(c, reinterpret_cast<const Bytef *>(bytes.data() + at), n);
        at += n;
    }
    return static_cast<std::uint32_t>(c);
}

} // namespace

void CheckpointWriter::add_bytes(const std::string &name, std::size_t size, std::size_t count,
                                 const void *data) {
    sections_.push_back(
        {name, size, count, std::string(static_cast<const char *>(data), size * count)});
}

std::uint32_t CheckpointWriter::write(const std::filesystem::path &path, bool own) const {
    std::string body;
    for (const auto &s : sections_) {
        put<std::uint32_t>(body, static_cast<std::uint32_t>(s.name.size()));
        body += s.name;
        put<std::uint32_t>(body, static_cast<std::uint32_t>(s.size));
        put<std::uint64_t>(body, static_cast<std::uint64_t>(s.count));
        body += s.bytes;
    }
    const std::uint32_t sum = crc32_of(body);
    std::string header(magic, sizeof(magic));
    put<std::uint32_t>(header, checkpoint_version);
    put<std::uint32_t>(header, static_cast<std::uint32_t>(sections_.size()));
    put<std::uint32_t>(header, sum);
    const auto produce = [&](const ByteSink &sink) {
        sink(header);
        sink(body);
    };
    if (own)
        write_own_file_atomic(path, produce);
    else
        write_file_atomic(path, produce);
    return sum;
}

CheckpointReader::CheckpointReader(const std::filesystem::path &path) : path_(path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw RunError(fmt::format("cannot read checkpoint {}", path.string()));
    const std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    constexpr std::size_t header = sizeof(magic) + 3 * sizeof(std::uint32_t);
    if (all.size() < header || all.compare(0, sizeof(magic), magic, sizeof(magic)) != 0)
        throw RunError(fmt::format("{} is not an ehmsph checkpoint", path.string()));
    auto read_u32 = [&](std::size_t at) {
        std::uint32_t v;
        std::memcpy(&v, all.data() + at, sizeof v);
        return v;
    };
    const auto version = read_u32(sizeof(magic));
    if (version != checkpoint_version)
        throw RunError(fmt::format("checkpoint {} has format version {}, this program reads {}",
                                   path.string(), version, checkpoint_version));
    const auto count = read_u32(sizeof(magic) + 4);
    const auto expected = read_u32(sizeof(magic) + 8);
    const std::string body = all.substr(header);
    if (crc32_of(body) != expected)
        throw RunError(fmt::format("checkpoint {} is damaged (checksum mismatch)", path.string()));
    crc_ = expected;
    std::size_t at = 0;
    auto need = [&](std::size_t n) {
        if (n > body.size() - at)
            throw RunError(fmt::format("checkpoint {} is truncated", path.string()));
    };
    for (std::uint32_t s = 0; s < count; ++s) {
        need(4);
        std::uint32_t len;
        std::memcpy(&len, body.data() + at, 4);
        at += 4;
        need(len + 12);
        std::string name = body.substr(at, len);
        at += len;
        std::uint32_t size;
        std::uint64_t n;
        std::memcpy(&size, body.data() + at, 4);
        std::memcpy(&n, body.data() + at + 4, 8);
        at += 12;
        // size * n could overflow for a crafted file: compare by division instead.
        if (size == 0 || n > (body.size() - at) / size)
            throw RunError(fmt::format("checkpoint {} is truncated", path.string()));
        sections_[name] = Section{size, n, body.substr(at, size * n)};
        at += size * n;
    }
    merge_pieces();
}

const CheckpointReader::Section &CheckpointReader::section(const std::string &name,
                                                           std::size_t size) const {
    const auto it = sections_.find(name);
    if (it == sections_.end())
        fail(name, "is missing");
    if (it->second.size != size)
        fail(name, fmt::format("holds {}-byte values, expected {}", it->second.size, size));
    return it->second;
}

void CheckpointReader::fail(const std::string &name, const std::string &what) const {
    throw RunError(fmt::format("checkpoint {}: section '{}' {}", path_.string(), name, what));
}

} // namespace ehm::io
