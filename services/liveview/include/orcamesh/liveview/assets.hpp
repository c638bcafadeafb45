#pragma once
// The page's files (services/liveview/assets/), compiled into the binary at build time by
// embed_assets.cmake: the live view serves nothing from disk and loads nothing from elsewhere.

#include <cstddef>
#include <string_view>

namespace orcamesh::liveview {

struct Asset {
  std::string_view path;          ///< URL path, e.g. "/liveview.js"
  std::string_view content_type;  ///< from the file's extension
  std::string_view body;
};

/// The file served at `path` ("/" is "/index.html"); nullptr when there is none.
const Asset* find_asset(std::string_view path);

namespace detail {
/// One embedded file (the generated table): its name in assets/ and its bytes.
struct EmbeddedFile {
  const char* name;
  const unsigned char* data;
  std::size_t size;
};
extern const EmbeddedFile kEmbeddedFiles[];
extern const std::size_t kEmbeddedFileCount;
}  // namespace detail

}  // namespace orcamesh::liveview
