// libFuzzer target: the bytes are a scenario file. Parsing and validation must either accept
// it or reject it with an InputError; any other exception, a crash or a sanitizer report is a
// finding.
#include "ehm/config/document.hpp"
#include "ehm/config/scenario.hpp"
#include "ehm/core/error.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
    const std::string text(reinterpret_cast<const char *>(data), size);
    try {
        const auto doc = ehm::parse_document(text, "fuzz.toml");
        const auto scenario = ehm::read_scenario(doc, "fuzz.toml");
        (void)scenario;
    } catch (const ehm::InputError &) {
        // Bad input, reported with its place: the expected way to refuse.
    } catch (const std::exception &e) {
        std::fprintf(stderr, "finding: exception other than InputError: %s\n", e.what());
        std::abort();
    } catch (...) {
        std::fprintf(stderr, "finding: exception of a non-standard type\n");
        std::abort();
    }
    return 0;
}
