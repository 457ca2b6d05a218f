#pragma once
// SHA-256 (FIPS 180-4) of a byte string, as 64 lowercase hex digits. Tables
// record the hash of the config text they were built from.

#include <string>

namespace pullbounds::io {
std::string sha256_hex(const std::string& data);
}
