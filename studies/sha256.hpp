// SHA-256 (FIPS 180-4) of a byte string, as 64 lowercase hex digits: the
// identity of a run (its canonical resolved scene plus the engine version).
#pragma once

#include <string>

namespace dca::studies {

std::string sha256_hex(const std::string& data);

}  // namespace dca::studies
