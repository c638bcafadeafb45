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
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
  ASSERT_TRUE(keep_frame_memory());
  const std::size_t mapped_before = mallinfo2().hblkhd;
  const std::size_t frame_bytes = 640 * 360 * 4;  // 922 KB, far above glibc's initial 128 KB threshold
  void* frame = std::malloc(frame_bytes);
  ASSERT_NE(frame, nullptr);
  std::memset(frame, 0x5a, frame_bytes);
  escaped = frame;
  EXPECT_EQ(mallinfo2().hblkhd, mapped_before) << "the frame got a mapping of its own";
  std::free(escaped);
#else
  EXPECT_FALSE(keep_frame_memory()) << "a sanitizer's allocator takes no mallopt limits";
#endif
}

}  // namespace
}  // namespace orcamesh::vision
