#pragma once
// The mesh layer's own log lines (security on/off, skipped reports): always on stderr, as
// logger "mesh", whatever the process made its default logger (stdout is a process's report).
#include <memory>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

namespace orcamesh::mesh::detail {

inline spdlog::logger& log() {
  static const std::shared_ptr<spdlog::logger> logger = [] {
    std::shared_ptr<spdlog::logger> existing = spdlog::get("mesh");
    return existing ? existing : spdlog::stderr_color_mt("mesh");
  }();
  return *logger;
}

}  // namespace orcamesh::mesh::detail
