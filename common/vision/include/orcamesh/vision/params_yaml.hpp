#pragma once
// Reading the detector's parameters from YAML (strict: orcamesh::config; every error names the
// key). The caller runs reject_unknown_keys() on the whole file afterwards.
//
//   camera:                      # either all four intrinsics ...
//     width_px: 640
//     height_px: 360
//     fx_px: 308.9               # ... or hfov_deg (square pixels, centred principal point)
//     fy_px: 308.9
//     cx_px: 319.5
//     cy_px: 179.5
//   detector:                    # every key optional; defaults of TagDetectorParams
//     family: tag36h11
//     decimate: 1.0
//     quad_sigma: 0.0
//     threads: 1
//     refine_edges: true
//     decode_sharpening: 0.25
//     max_hamming: 2
//     min_decision_margin: 20
//     default_tag_size_m: 0.15
//     drop_unmapped_tags: false
//   tags:                        # optional; which drone carries which tag, and its size
//     - {id: 0, drone: drone1, size_m: 0.2}
//     - {id: 1, drone: drone1}

#include "orcamesh/config/config.hpp"
#include "orcamesh/vision/camera.hpp"
#include "orcamesh/vision/tag_detector.hpp"

namespace orcamesh::vision {

/// The `camera:` map. Throws config::ConfigError naming the key (also for invalid intrinsics).
CameraModel camera_from_yaml(const config::Node& camera);

/// `detector:` (optional map) and `tags:` (optional list) of `root`, over `defaults`; the camera
/// is read from `root.camera` when present, else kept from `defaults`. Throws
/// config::ConfigError naming the key, also for values TagDetectorParams::validate() refuses.
TagDetectorParams tag_detector_params_from_yaml(const config::Node& root, TagDetectorParams defaults = {});

}  // namespace orcamesh::vision
