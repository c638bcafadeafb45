#pragma once
// k-nearest-neighbour search among agent centres (a k-d tree rebuilt every step).

#include <cstddef>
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
  static constexpr std::size_t kLeafSize = 8;

  /// Rebuilds over `points` (copied). Points must be finite.
  void build(std::span<const geometry::Vec3> points);
  std::size_t size() const { return points_.size(); }

  /// The at most k points nearest to `query` whose squared distance is strictly below
  /// range_sq_m2, sorted by increasing distance (ties: lower index first), excluding the point
  /// with index `exclude` (pass size() or more to exclude nothing). `out` is overwritten.
  void k_nearest(const geometry::Vec3& query, std::size_t k, double range_sq_m2, std::size_t exclude,
                 std::vector<NeighborHit>& out) const;

 private:
  struct Node {
    geometry::Vec3 lo = geometry::Vec3::Zero();
    geometry::Vec3 hi = geometry::Vec3::Zero();
    std::size_t begin = 0;
    std::size_t end = 0;
    std::size_t left = 0;  // children indices; a leaf when end - begin <= kLeafSize
    std::size_t right = 0;
  };
  std::size_t build_node(std::size_t begin, std::size_t end);
  void query_node(std::size_t node, const geometry::Vec3& q, std::size_t k, double& range_sq,
                  std::size_t exclude, std::vector<NeighborHit>& out) const;

  std::vector<geometry::Vec3> points_;   // in tree order
  std::vector<std::size_t> original_;    // tree order -> caller's index
  std::vector<Node> nodes_;
};

}  // namespace orcamesh::orca
