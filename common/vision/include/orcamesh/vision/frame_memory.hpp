#pragma once
// Keeps the memory of a frame loop in the process between frames.
//
// AprilTag allocates and frees its working images (decimated copy, threshold, union-find, the
// clusters) on every detection, and a rendered 640x360 frame, or its copy on the way to the
// detector, is 230 KB. glibc serves blocks above its mmap threshold (128 KB at start) with a
// fresh mapping and returns them to the kernel when freed, and trims a heap whose free top
// passes 128 KB: every frame then page-faults its buffers back in, zero-filled by the kernel.
// keep_frame_memory() raises both limits, so freed frame buffers are reused. Measured on 4
// in-process trials of crossing_90 with three cameras and the gaze, one thread (results
// identical): 16.3 -> 8.1 CPU-s, minor page faults 1.04 M -> 0.22 M (with the detectors' shared
// decode table too, tag_detector.cpp: 5.9 CPU-s). The cost is that memory a loop once used
// stays in the process (no trim below kTrimThresholdBytes of free heap top), which a service's
// steady frame loop uses again anyway.
#include <cstddef>

// AddressSanitizer in this translation unit: GCC says so with __SANITIZE_ADDRESS__, clang with
// __has_feature(address_sanitizer).
#if defined(__SANITIZE_ADDRESS__)
#define ORCAMESH_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ORCAMESH_ASAN 1
#endif
#endif

namespace orcamesh::vision {

/// Blocks up to this size come from the heap, not from their own mapping (glibc's maximum on
/// 64-bit systems).
inline constexpr std::size_t kMmapThresholdBytes = std::size_t{32} << 20;
/// The heap is given back to the kernel only once this much is free at its top.
inline constexpr std::size_t kTrimThresholdBytes = std::size_t{256} << 20;

/// Sets the process's allocator limits (mallopt) for frame loops. Call once at start-up, before
/// threads start. Returns whether both were taken; false where the allocator does not take them
/// (AddressSanitizer's, another libc's, a 32-bit glibc's lower mmap maximum), which costs only
/// speed.
bool keep_frame_memory();

}  // namespace orcamesh::vision
