// The scenario file's names for the core's fields (core/field.hpp), and the text of the core's hints and
// mentions: the core reports a field and a reason, the file format names them.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "ftcsim/core/error.hpp"
#include "ftcsim/core/field.hpp"

namespace ftcsim::io {

// The key path of a field in the scenario file, e.g. "faults.1.onset.uniform.0".
std::string field_key(const Field& f);
// `text` with each {i} replaced by the key path of mentions[i].
std::string with_mentions(std::string_view text, const std::vector<Field>& mentions);
// The suggestion that follows a problem ("; did you mean 0.3? ..."), or "" for none.
std::string hint_text(const Hint& h);
// "KEY: problem[; hint] (got VALUE; expected ...)"
std::string error_message(const ScenarioError& e);
// "message[; hint]", without the key.
std::string warning_message(const Warning& w);

}  // namespace ftcsim::io
