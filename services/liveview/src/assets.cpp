#include "orcamesh/liveview/assets.hpp"

#include <string>
#include <vector>

namespace orcamesh::liveview {

namespace {

std::string_view content_type_of(std::string_view name) {
  const auto ends_with = [&](std::string_view s) {
    return name.size() >= s.size() && name.substr(name.size() - s.size()) == s;
  };
  if (ends_with(".html")) return "text/html; charset=utf-8";
  if (ends_with(".js")) return "text/javascript; charset=utf-8";
  if (ends_with(".css")) return "text/css; charset=utf-8";
  if (ends_with(".svg")) return "image/svg+xml";
  return "application/octet-stream";
}

struct Table {
  std::vector<std::string> paths;
  std::vector<Asset> assets;
  Table() {
    paths.reserve(detail::kEmbeddedFileCount);
    for (std::size_t i = 0; i < detail::kEmbeddedFileCount; ++i)
      paths.push_back("/" + std::string(detail::kEmbeddedFiles[i].name));
    for (std::size_t i = 0; i < detail::kEmbeddedFileCount; ++i) {
      const detail::EmbeddedFile& f = detail::kEmbeddedFiles[i];
      assets.push_back(Asset{paths[i], content_type_of(f.name),
                             std::string_view(reinterpret_cast<const char*>(f.data), f.size)});
    }
  }
};

}  // namespace

const Asset* find_asset(std::string_view path) {
  static const Table table;
  if (path == "/") path = "/index.html";
  for (const Asset& a : table.assets)
    if (a.path == path) return &a;
  return nullptr;
}

}  // namespace orcamesh::liveview
