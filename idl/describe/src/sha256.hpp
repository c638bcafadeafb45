#pragma once
// SHA-256 (FIPS 180-4), for REP 2011's RIHS01 type hashes at build time.
#include <string>

namespace orcamesh::idl {

/// The SHA-256 digest of `data` as 64 lower-case hex digits.
std::string sha256_hex(const std::string& data);

}  // namespace orcamesh::idl
