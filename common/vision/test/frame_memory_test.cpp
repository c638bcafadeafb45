#include "orcamesh/vision/frame_memory.hpp"

#include <cstdlib>
#include <cstring>

#include <gtest/gtest.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace orcamesh::vision {
namespace {

void* volatile escaped = nullptr;  // keeps the compiler from eliding the allocation

TEST(FrameMemory, AFrameSizedBlockComesFromTheHeapNotFromAMappingOfItsOwn) {
#if defined(__GLIBC__) && !defined(ORCAMESH_ASAN)
  ASSERT_TRUE(keep_frame_memory());
  const std::size_t mapped_before = mallinfo2().hblkhd;
  // 24 MiB: above any threshold glibc's own adjustment can have reached from blocks other tests
  // of this process freed (it follows freed mappings up to 32 MiB, and the decode table, 36.5 MB,
  // is larger), so only keep_frame_memory's limit puts it in the heap.
  const std::size_t frame_bytes = std::size_t{24} << 20;
  void* frame = std::malloc(frame_bytes);
  ASSERT_NE(frame, nullptr);
  std::memset(frame, 0x5a, 4096);
  escaped = frame;
  EXPECT_EQ(mallinfo2().hblkhd, mapped_before) << "the frame got a mapping of its own";
  std::free(escaped);
#else
  EXPECT_FALSE(keep_frame_memory()) << "a sanitizer's allocator takes no mallopt limits";
#endif
}

}  // namespace
}  // namespace orcamesh::vision
