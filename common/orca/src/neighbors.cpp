#include "orcamesh/orca/neighbors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace orcamesh::orca {

using geometry::Vec3;

void NeighborIndex::build(std::span<const Vec3> points) {
  const std::size_t n = points.size();
  // Build over an index permutation of the caller's points, then lay the points out in tree
  // order so that leaves are contiguous in memory.
  original_.resize(n);
  std::iota(original_.begin(), original_.end(), std::size_t{0});
  points_.assign(points.begin(), points.end());
  nodes_.clear();
  nodes_.reserve(n == 0 ? 0 : 4 * (n / kLeafSize + 1));
  if (n > 0) {
    build_node(0, n);
  }
  for (std::size_t i = 0; i < n; ++i) {
    points_[i] = points[original_[i]];
  }
}

std::size_t NeighborIndex::build_node(std::size_t begin, std::size_t end) {
  // While building, points_ is still in the caller's order and original_[begin, end) holds
  // the indices of this node's points.
  const std::size_t id = nodes_.size();
  nodes_.push_back({});
  Vec3 lo = points_[original_[begin]];
  Vec3 hi = lo;
  for (std::size_t i = begin + 1; i < end; ++i) {
    lo = lo.cwiseMin(points_[original_[i]]);
    hi = hi.cwiseMax(points_[original_[i]]);
  }
  nodes_[id].lo = lo;
  nodes_[id].hi = hi;
  nodes_[id].begin = begin;
  nodes_[id].end = end;
  if (end - begin <= kLeafSize) {
    return id;
  }
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const std::size_t mid = begin + (end - begin) / 2;
  const auto first = original_.begin() + static_cast<std::ptrdiff_t>(begin);
  std::nth_element(first, original_.begin() + static_cast<std::ptrdiff_t>(mid),
                   original_.begin() + static_cast<std::ptrdiff_t>(end),
                   [&](std::size_t a, std::size_t b) { return points_[a][axis] < points_[b][axis]; });
  const std::size_t left = build_node(begin, mid);
  const std::size_t right = build_node(mid, end);
  nodes_[id].left = left;
  nodes_[id].right = right;
  return id;
}

namespace {

inline double box_dist_sq(const Vec3& q, const Vec3& lo, const Vec3& hi) {
  double d = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double below = lo[a] - q[a];
    const double above = q[a] - hi[a];
    const double e = below > 0.0 ? below : (above > 0.0 ? above : 0.0);
    d += e * e;
  }
  return d;
}

inline bool closer(const NeighborHit& a, const NeighborHit& b) {
  return a.dist_sq_m2 < b.dist_sq_m2 || (a.dist_sq_m2 == b.dist_sq_m2 && a.index < b.index);
}

}  // namespace

void NeighborIndex::k_nearest(const Vec3& query, std::size_t k, double range_sq_m2, std::size_t exclude,
                              std::vector<NeighborHit>& out) const {
  out.clear();
  if (k == 0 || nodes_.empty()) {
    return;
  }
  double range_sq = range_sq_m2;
  query_node(0, query, k, range_sq, exclude, out);
}

void NeighborIndex::query_node(std::size_t node, const Vec3& q, std::size_t k, double& range_sq,
                               std::size_t exclude, std::vector<NeighborHit>& out) const {
  const Node& nd = nodes_[node];
  if (nd.end - nd.begin <= kLeafSize) {
    for (std::size_t i = nd.begin; i < nd.end; ++i) {
      if (original_[i] == exclude) {
        continue;
      }
      const NeighborHit hit{(points_[i] - q).squaredNorm(), original_[i]};
      if (!(hit.dist_sq_m2 < range_sq)) {
        continue;
      }
      // Sorted insertion into at most k hits; once full, the range shrinks to the k-th.
      if (out.size() < k) {
        out.push_back(hit);
      } else if (!closer(hit, out.back())) {
        continue;
      } else {
        out.back() = hit;
      }
      for (std::size_t j = out.size() - 1; j > 0 && closer(out[j], out[j - 1]); --j) {
        std::swap(out[j], out[j - 1]);
      }
      if (out.size() == k) {
        // Keep equal-distance points with a lower index reachable: shrink to just above.
        range_sq = std::nextafter(out.back().dist_sq_m2, std::numeric_limits<double>::infinity());
      }
    }
    return;
  }
  const double dl = box_dist_sq(q, nodes_[nd.left].lo, nodes_[nd.left].hi);
  const double dr = box_dist_sq(q, nodes_[nd.right].lo, nodes_[nd.right].hi);
  const std::size_t first = dl <= dr ? nd.left : nd.right;
  const std::size_t second = dl <= dr ? nd.right : nd.left;
  const double d_first = std::min(dl, dr);
  const double d_second = std::max(dl, dr);
  if (d_first < range_sq) {
    query_node(first, q, k, range_sq, exclude, out);
    if (d_second < range_sq) {
      query_node(second, q, k, range_sq, exclude, out);
    }
  }
}

}  // namespace orcamesh::orca
