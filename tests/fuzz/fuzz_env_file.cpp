// A compose .env file as the launcher reads it (read_env_file next to the compose file), from
// an in-memory file, and its variables used to interpolate a compose value. Documented errors:
// ComposeError.
#include <sys/mman.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "orcamesh/launcher/compose.hpp"
#include "yaml_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace orcamesh::launcher;
  static const int fd = [] {
    const int f = memfd_create("fuzz.env", 0);
    if (f < 0) {
      std::perror("memfd_create");
      std::abort();
    }
    return f;
  }();
  if (ftruncate(fd, 0) != 0 || pwrite(fd, data, size, 0) != static_cast<ssize_t>(size)) std::abort();
  try {
    const VariableMap vars = read_env_file("/proc/self/fd/" + std::to_string(fd), true);
    (void)interpolate("${DRONE:-drone1} ${DOMAIN-0} $HOME", vars);
  } catch (const ComposeError&) {
  }
  return 0;
}
