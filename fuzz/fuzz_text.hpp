// The fuzzer's bytes as text (file-format harnesses; no scratch folder, no files).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "common/diagnostics.hpp"

namespace maxq::fuzz {

inline std::string asText(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace maxq::fuzz
