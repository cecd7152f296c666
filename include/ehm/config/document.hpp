#pragma once
// Loading a scenario file into a TOML document and applying command-line overrides.
#include <string>
#include <toml++/toml.h>
#include <vector>

namespace ehm {

// Reads and parses FILE. Refuses non-ASCII bytes outside strings and comments (they carry no
// meaning in a scenario and trip a known toml++ 3.3 bug). Throws InputError.
toml::table load_document(const std::string &path);
toml::table parse_document(const std::string &text, const std::string &source_name);

// Applies one "--set key.path=value" override. Array elements are addressed by index
// ("flaws.0.angle"). The value is read as TOML, and as a string when it is not valid TOML.
void apply_override(toml::table &doc, const std::string &assignment);

} // namespace ehm
