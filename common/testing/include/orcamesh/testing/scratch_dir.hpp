#pragma once
// A test process's scratch folder under the temporary directory ($TMPDIR, else /tmp), named
// <prefix>_<pid> and removed with everything in it when the object dies. Tests hold one as a
// function-local static, so the folder lives as long as the process and nothing is left behind.

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace orcamesh::testing {

class ScratchDir {
 public:
  explicit ScratchDir(const std::string& prefix)
      : path_(std::filesystem::temp_directory_path() / (prefix + "_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;  // a test that already removed it, or a folder in use, is not an error here
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace orcamesh::testing
