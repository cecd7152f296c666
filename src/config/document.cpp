#include "ehm/config/document.hpp"

#include "ehm/core/error.hpp"

#include <fmt/format.h>
#include <fstream>
#include <sstream>

namespace ehm {
namespace {

// Finds the first non-ASCII byte outside comments; returns its offset or npos, and replaces every
// non-ASCII byte inside a comment by '?'. toml++ 3.3 reads some UTF-8 sequences past their end
// (upstream issue 295): outside strings, and, as the fuzzer found, inside strings after a
// line-ending backslash or a stray quote; and its whitespace table reaches an "unreachable"
// branch for some code points (U+2D6E..U+3168, U+FB36..U+FEFE) when a number or date scan runs
// into a comment glued to it (fuzz/findings). Scenario files are therefore ASCII except in
// comments, and toml++ sees comments only as ASCII.
std::size_t first_stray_byte(std::string &s) {
    enum class In { Code, Comment, Basic, Literal, MultiBasic, MultiLiteral } in = In::Code;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const char c = s[i];
        if (static_cast<unsigned char>(c) >= 0x80) {
            if (in != In::Comment)
                return i;
            s[i] = '?';
            continue;
        }
        const bool triple_dq = s.compare(i, 3, "\"\"\"") == 0;
        const bool triple_sq = s.compare(i, 3, "'''") == 0;
        switch (in) {
        case In::Code:
            if (c == '#')
                in = In::Comment;
            else if (triple_dq)
                in = In::MultiBasic, i += 2;
            else if (triple_sq)
                in = In::MultiLiteral, i += 2;
            else if (c == '"')
                in = In::Basic;
            else if (c == '\'')
                in = In::Literal;
            break;
        case In::Comment:
            if (c == '\n')
                in = In::Code;
            break;
        case In::Basic:
            if (c == '\\')
                ++i;
            else if (c == '"' || c == '\n')
                in = In::Code;
            break;
        case In::Literal:
            if (c == '\'' || c == '\n')
                in = In::Code;
            break;
        case In::MultiBasic:
            if (c == '\\')
                ++i;
            else if (triple_dq)
                in = In::Code, i += 2;
            break;
        case In::MultiLiteral:
            if (triple_sq)
                in = In::Code, i += 2;
            break;
        }
    }
    return std::string::npos;
}

} // namespace

toml::table parse_document(const std::string &original, const std::string &source_name) {
    std::string text = original;
    if (const auto at = first_stray_byte(text); at != std::string::npos) {
        int line = 1, col = 1;
        for (std::size_t i = 0; i < at; ++i) {
            if (text[i] == '\n')
                ++line, col = 1;
            else
                ++col;
        }
        throw InputError({source_name, line, col},
                         "non-ASCII character (scenario files are ASCII outside comments)");
    }
    try {
        return toml::parse(text, source_name);
    } catch (const toml::parse_error &e) {
        const auto &src = e.source();
        throw InputError(
            {source_name, static_cast<int>(src.begin.line), static_cast<int>(src.begin.column)},
            fmt::format("TOML syntax: {}", e.description()));
    }
}

toml::table load_document(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw InputError({path, 0, 0}, "cannot open the scenario file");
    std::ostringstream text;
    text << in.rdbuf();
    return parse_document(text.str(), path);
}

void apply_override(toml::table &doc, const std::string &assignment) {
    const std::string where = "--set " + assignment;
    const auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0)
        throw InputError({where, 1, 1}, "expected --set key.path=value");
    const std::string path = assignment.substr(0, eq);
    const std::string value = assignment.substr(eq + 1);

    // The value as TOML if it parses, else as a plain string ("2 MPa").
    toml::table holder;
    try {
        holder = toml::parse("v = " + value, where);
    } catch (const toml::parse_error &) {
        std::string quoted = "v = \"";
        for (char c : value) {
            if (c == '"' || c == '\\')
                quoted += '\\';
            if (static_cast<unsigned char>(c) < 0x20)
                continue;
            quoted += c;
        }
        holder = toml::parse(quoted + "\"", where);
    }

    std::vector<std::string> parts;
    std::stringstream ss(path);
    for (std::string p; std::getline(ss, p, '.');)
        parts.push_back(p);
    toml::node *cur = &doc;
    for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
        const auto &part = parts[k];
        if (auto *arr = cur->as_array()) {
            std::size_t idx = 0;
            try {
                idx = std::stoul(part);
            } catch (...) {
                throw InputError(
                    {where, 1, 1},
                    fmt::format("'{}' is an array: use an index, not '{}'", parts[k - 1], part));
            }
            if (idx >= arr->size())
                throw InputError({where, 1, 1},
                                 fmt::format("index {} is past the end of '{}' ({} entries)", idx,
                                             parts[k - 1], arr->size()));
            cur = arr->get(idx);
        } else if (auto *tab = cur->as_table()) {
            if (!tab->contains(part)) {
                const bool index_next = !parts[k + 1].empty() &&
                                        std::isdigit(static_cast<unsigned char>(parts[k + 1][0]));
                if (index_next)
                    throw InputError(
                        {where, 1, 1},
                        fmt::format("the scenario has no '{}' entries to index", part));
                tab->insert(part, toml::table{});
            }
            cur = tab->get(part);
        } else {
            throw InputError({where, 1, 1}, fmt::format("'{}' is not a table or an array", part));
        }
    }
    const auto &last = parts.back();
    if (auto *arr = cur->as_array()) {
        std::size_t idx = 0;
        try {
            idx = std::stoul(last);
        } catch (...) {
            throw InputError({where, 1, 1},
                             fmt::format("use an index into the array, not '{}'", last));
        }
        if (idx >= arr->size())
            throw InputError({where, 1, 1},
                             fmt::format("index {} is past the end of the array", idx));
        arr->replace(arr->begin() + static_cast<std::ptrdiff_t>(idx), *holder.get("v"));
    } else if (auto *tab = cur->as_table()) {
        tab->insert_or_assign(last, *holder.get("v"));
    } else {
        throw InputError({where, 1, 1}, fmt::format("cannot set '{}' inside a value", path));
    }
}

} // namespace ehm
