#pragma once
#include <string>
#include <string_view>

namespace ftcsim::io {
// SHA-256 of `data` as 64 lowercase hex digits (FIPS 180-4), from OpenSSL's EVP interface; equals `sha256sum`
// of the same bytes.
std::string sha256_hex(std::string_view data);
}  // namespace ftcsim::io
