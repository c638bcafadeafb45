#pragma once
// What every YAML and compose harness shares: the input as text, and the rule that a reader's
// documented error exceptions are its answer to bad input while anything else escaping is a
// finding (libFuzzer reports the uncaught exception as a crash).

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "orcamesh/config/config.hpp"

namespace orcamesh::fuzz {

inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Runs `read`; config::ConfigError and std::invalid_argument (the readers' documented errors,
/// e.g. scenario.hpp: "throw config::ConfigError naming the key"; validate(): "throws
/// std::invalid_argument naming the field") are the expected refusals.
template <class F>
void expect_only_documented_errors(F&& read) {
  try {
    read();
  } catch (const config::ConfigError&) {
  } catch (const std::invalid_argument&) {
  }
}

}  // namespace orcamesh::fuzz
