#pragma once
// k-nearest-neighbour search among agent centres (a k-d tree rebuilt every step).

#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "orcamesh/geometry/geometry.hpp"

namespace orcamesh::orca {

/// One neighbour found by NeighborIndex: its index in the built point set and the squared
/// centre distance, m^2.
struct NeighborHit {
  double dist_sq_m2 = 0.0;
  std::size_t index = 0;
};

/// A k-d tree over a fixed set of points (bounding boxes per node, widest-axis median splits,
/// leaves of at most kLeafSize points). Build O(n log n), query O(log n + k) on spread data.
class NeighborIndex {
 public:
  static constexpr std::size_t kLeafSize = 16;

  /// Rebuilds over `points` (copied). Points must be finite.
  void build(std::span<const geometry::Vec3> points);
  std::size_t size() const { return points_.size(); }

  /// The at most k points nearest to `query` whose squared distance is strictly below
  /// range_sq_m2, sorted by increasing distance (ties: lower index first), excluding the point
  /// with index `exclude` (pass size() or more to exclude nothing). `out` is overwritten.
  void k_nearest(const geometry::Vec3& query, std::size_t k, double range_sq_m2, std::size_t exclude,
                 std::vector<NeighborHit>& out) const;

 private:
  struct Node {  // 64 bytes: one cache line
    geometry::Vec3 lo = geometry::Vec3::Zero();
    geometry::Vec3 hi = geometry::Vec3::Zero();
    std::uint32_t begin = 0;
    std::uint32_t end = 0;
    std::uint32_t left = 0;  // children indices; a leaf when end - begin <= kLeafSize
    std::uint32_t right = 0;
  };
  struct Point {
    geometry::Vec3 p;
    std::size_t index;  // caller's index
  };
  struct Query {
    geometry::Vec3 q;
    std::size_t k;
    std::size_t exclude;
    double limit_sq;  // strict bound until k hits, then the k-th distance (ties by index)
    bool full;
  };
  std::uint32_t build_node(std::uint32_t begin, std::uint32_t end);
  void query_node(std::uint32_t node, Query& query, std::vector<NeighborHit>& out) const;

  std::vector<geometry::Vec3> build_points_;  // caller's order, during build
  std::vector<std::size_t> order_;            // tree order -> caller's index, during build
  std::vector<Point> points_;                 // in tree order
  std::vector<Node> nodes_;
};

}  // namespace orcamesh::orca
