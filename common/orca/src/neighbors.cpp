#include "orcamesh/orca/neighbors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace orcamesh::orca {

using geometry::Vec3;

void NeighborIndex::build(std::span<const Vec3> points) {
  const std::size_t n = points.size();
  if (n >= std::numeric_limits<std::uint32_t>::max()) {
    throw std::length_error("NeighborIndex: too many points");
  }
  // Build over an index permutation of the caller's points, then lay the points out in tree
  // order so that a leaf is contiguous in memory.
  build_points_.assign(points.begin(), points.end());
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), std::size_t{0});
  nodes_.clear();
  nodes_.reserve(n == 0 ? 0 : 4 * (n / kLeafSize + 1));
  if (n > 0) {
    build_node(0, static_cast<std::uint32_t>(n));
  }
  points_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    points_[i] = {build_points_[order_[i]], order_[i]};
  }
}

std::uint32_t NeighborIndex::build_node(std::uint32_t begin, std::uint32_t end) {
  const auto id = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back({});
  Vec3 lo = build_points_[order_[begin]];
  Vec3 hi = lo;
  for (std::uint32_t i = begin + 1; i < end; ++i) {
    lo = lo.cwiseMin(build_points_[order_[i]]);
    hi = hi.cwiseMax(build_points_[order_[i]]);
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
  const std::uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](std::size_t a, std::size_t b) { return build_points_[a][axis] < build_points_[b][axis]; });
  const std::uint32_t left = build_node(begin, mid);
  const std::uint32_t right = build_node(mid, end);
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
  Query q{query, k, exclude, range_sq_m2, false};
  query_node(0, q, out);
}

void NeighborIndex::query_node(std::uint32_t node, Query& query, std::vector<NeighborHit>& out) const {
  const Node& nd = nodes_[node];
  if (nd.end - nd.begin <= kLeafSize) {
    for (std::uint32_t i = nd.begin; i < nd.end; ++i) {
      const Point& pt = points_[i];
      const double d = (pt.p - query.q).squaredNorm();
      if (d > query.limit_sq || (!query.full && d == query.limit_sq) || pt.index == query.exclude) {
        continue;
      }
      const NeighborHit hit{d, pt.index};
      // Sorted insertion into at most k hits; once full, the bound is the k-th distance.
      if (!query.full) {
        out.push_back(hit);
      } else if (closer(hit, out.back())) {
        out.back() = hit;
      } else {
        continue;
      }
      for (std::size_t j = out.size() - 1; j > 0 && closer(out[j], out[j - 1]); --j) {
        std::swap(out[j], out[j - 1]);
      }
      if (out.size() == query.k) {
        query.full = true;
        query.limit_sq = out.back().dist_sq_m2;
      }
    }
    return;
  }
  const Node& l = nodes_[nd.left];
  const Node& r = nodes_[nd.right];
  const double dl = box_dist_sq(query.q, l.lo, l.hi);
  const double dr = box_dist_sq(query.q, r.lo, r.hi);
  const bool left_first = dl <= dr;
  const double d_first = left_first ? dl : dr;
  const double d_second = left_first ? dr : dl;
  // Nodes at exactly the bound are visited once full (an equal distance can win on index).
  auto reachable = [&](double d) { return d < query.limit_sq || (query.full && d == query.limit_sq); };
  if (reachable(d_first)) {
    query_node(left_first ? nd.left : nd.right, query, out);
    if (reachable(d_second)) {
      query_node(left_first ? nd.right : nd.left, query, out);
    }
  }
}

}  // namespace orcamesh::orca
