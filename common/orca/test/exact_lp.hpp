#pragma once
// Independent reference solutions of ORCA's velocity programs, for tests only. Shares no code
// with src/orca.cpp: the optimum is found by enumerating active sets (KKT), not incrementally.
//
// Half-spaces n_j·v >= b_j (|n_j| = 1, m/s), speed ball |v| <= r (m/s).
//
// exact_projection: the point of P ∩ B closest to p, P = {n_j·v >= b_j - shift}. By the KKT
// conditions and Carathéodory's theorem the optimum x* satisfies, for a set S of at most three
// half-spaces with linearly independent normals that are active at x*,
//   ball inactive:  x* = the point of the affine set {n_j·v = b_j - shift, j in S} closest to p;
//   ball active:    (1 + mu) x* = p + sum_S lambda_j n_j with |x*| = r, which leaves
//                   S = {}:      x* = r p / |p|;
//                   S = {j}:     x* on the circle plane_j ∩ sphere, in span(p, n_j) (2 points);
//                   S = {j, k}:  x* on the line plane_j ∩ plane_k ∩ sphere (2 points);
//                   |S| = 3 is a vertex, already a ball-inactive candidate.
// Every candidate is a point; those in P ∩ B (within tol) are compared by |x - p|. The true
// optimum is among them, every other feasible candidate is no closer, so the answer is exact
// up to round-off (candidates whose normals are nearly dependent are skipped: ill-conditioned).
//
// exact_min_largest_violation: t* = min over |v| <= r of max_j (b_j - n_j·v), by bisection on t
// with "P shifted by t meets B" decided by exact_projection (p = 0, any feasible candidate).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <span>

#include "orcamesh/geometry/geometry.hpp"

namespace orcamesh::orca::exact {

using Vec3 = geometry::Vec3;

struct HalfSpace {
  Vec3 n;    ///< unit normal
  double b;  ///< n·v >= b, m/s
};

namespace detail {

// Closest point to p of {n_a·x = c_a, n_b·x = c_b}; nullopt when the normals are (nearly)
// parallel.
inline std::optional<Vec3> closest_on_line(const Vec3& na, double ca, const Vec3& nb, double cb, const Vec3& p) {
  const double g = na.dot(nb);
  const double det = 1.0 - g * g;  // Gram determinant
  if (det < 1e-10) return std::nullopt;
  const double ra = ca - na.dot(p);
  const double rb = cb - nb.dot(p);
  const double la = (ra - g * rb) / det;
  const double lb = (rb - g * ra) / det;
  return p + la * na + lb * nb;
}

// Vertex of three planes; nullopt when the normals are (nearly) dependent.
inline std::optional<Vec3> vertex(const Vec3& n1, double c1, const Vec3& n2, double c2, const Vec3& n3, double c3) {
  const Vec3 c23 = n2.cross(n3);
  const double det = n1.dot(c23);
  if (std::abs(det) < 1e-6) return std::nullopt;
  return (c1 * c23 + c2 * n3.cross(n1) + c3 * n1.cross(n2)) / det;
}

struct Search {
  std::span<const HalfSpace> hs;
  double r;
  Vec3 p;
  double shift;
  double tol;
  bool any;  // stop at the first feasible candidate
  std::optional<Vec3> best;
  double best_sq = 0.0;

  double c(std::size_t j) const { return hs[j].b - shift; }

  // True when the search can stop.
  bool offer(const Vec3& x) {
    if (!x.allFinite() || x.norm() > r + tol) return false;
    for (const HalfSpace& h : hs) {
      if (h.b - shift - h.n.dot(x) > tol) return false;
    }
    const double d_sq = (x - p).squaredNorm();
    if (!best || d_sq < best_sq) {
      best = x;
      best_sq = d_sq;
    }
    return any;
  }

  void run() {
    const std::size_t m = hs.size();
    // Ball inactive.
    if (offer(p)) return;
    for (std::size_t j = 0; j < m; ++j) {
      if (offer(p + (c(j) - hs[j].n.dot(p)) * hs[j].n)) return;
    }
    for (std::size_t j = 0; j < m; ++j) {
      for (std::size_t k = j + 1; k < m; ++k) {
        if (const auto x = closest_on_line(hs[j].n, c(j), hs[k].n, c(k), p); x && offer(*x)) return;
      }
    }
    for (std::size_t j = 0; j < m; ++j) {
      for (std::size_t k = j + 1; k < m; ++k) {
        for (std::size_t l = k + 1; l < m; ++l) {
          const auto x = vertex(hs[j].n, c(j), hs[k].n, c(k), hs[l].n, c(l));
          if (x && offer(*x)) return;
        }
      }
    }
    // Ball active.
    const double p_len = p.norm();
    if (p_len > 0.0 && offer(r * p / p_len)) return;
    for (std::size_t j = 0; j < m; ++j) {
      const Vec3& n = hs[j].n;
      const double h_sq = r * r - c(j) * c(j);
      if (h_sq < 0.0) continue;
      Vec3 e = p - p.dot(n) * n;
      if (e.squaredNorm() < 1e-24) {
        // p along n: every point of the circle is equally far from p; any one will do.
        e = n.unitOrthogonal();
      }
      e.normalize();
      const double h = std::sqrt(h_sq);
      if (offer(c(j) * n + h * e) || offer(c(j) * n - h * e)) return;
    }
    for (std::size_t j = 0; j < m; ++j) {
      for (std::size_t k = j + 1; k < m; ++k) {
        const auto q = closest_on_line(hs[j].n, c(j), hs[k].n, c(k), Vec3::Zero());
        if (!q) continue;
        const double h_sq = r * r - q->squaredNorm();
        if (h_sq < 0.0) continue;
        const Vec3 d = hs[j].n.cross(hs[k].n).normalized();
        const double h = std::sqrt(h_sq);
        if (offer(*q + h * d) || offer(*q - h * d)) return;
      }
    }
  }
};

}  // namespace detail

/// The point of {n_j·v >= b_j - shift} ∩ {|v| <= r} closest to p (each met within tol, m/s),
/// or nullopt when that set is empty. With any = true: some point of the set (a feasibility
/// test), not necessarily the closest.
inline std::optional<Vec3> exact_projection(std::span<const HalfSpace> hs, double r, const Vec3& p,
                                            double shift = 0.0, double tol = 1e-9, bool any = false) {
  detail::Search s{hs, r, p, shift, tol, any, std::nullopt, 0.0};
  s.run();
  return s.best;
}

/// min over |v| <= r of max_j (b_j - n_j·v), m/s, within about 1e-10 (requires hs non-empty).
inline double exact_min_largest_violation(std::span<const HalfSpace> hs, double r) {
  double b_max = hs[0].b;
  for (const HalfSpace& h : hs) b_max = std::max(b_max, h.b);
  double lo = b_max - r;  // n_j·v <= r in the ball: no v does better on the largest b
  double hi = b_max;      // v = 0 achieves it
  while (hi - lo > 1e-10) {
    const double mid = 0.5 * (lo + hi);
    if (exact_projection(hs, r, Vec3::Zero(), mid, 1e-12, true)) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  return hi;
}

}  // namespace orcamesh::orca::exact
