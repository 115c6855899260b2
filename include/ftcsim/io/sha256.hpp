#pragma once
#include <string>
#include <string_view>

namespace ftcsim::io {
// SHA-256 of `data` as 64 lowercase hex digits (FIPS 180-4); equals `sha256sum` of the same bytes.
// Uses the x86 SHA extensions when the processor has them, else portable code; both give the same digest.
std::string sha256_hex(std::string_view data);

namespace detail {
std::string sha256_hex_portable(std::string_view data);  // for tests: the portable code alone
bool sha256_has_hardware();                               // whether sha256_hex uses the SHA extensions
}  // namespace detail
}  // namespace ftcsim::io
