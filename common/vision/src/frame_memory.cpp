#include "orcamesh/vision/frame_memory.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace orcamesh::vision {

bool keep_frame_memory() {
#if defined(__GLIBC__) && !defined(ORCAMESH_ASAN)
  // Either call also ends glibc's dynamic adjustment of the two limits, which is the point.
  const bool mmap_ok = mallopt(M_MMAP_THRESHOLD, static_cast<int>(kMmapThresholdBytes)) == 1;
  const bool trim_ok = mallopt(M_TRIM_THRESHOLD, static_cast<int>(kTrimThresholdBytes)) == 1;
  return mmap_ok && trim_ok;
#else
  return false;
#endif
}

}  // namespace orcamesh::vision
