// Exact fallbacks of the filtered predicates: CGAL's Epick kernel evaluates the sign
// of the same determinants exactly (interval filter, then multi-precision arithmetic).
#include "crackmesh/geometry/predicates.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <atomic>

namespace crackmesh::geometry {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

std::atomic<std::uint64_t> orient3d_exact_calls{0};
std::atomic<std::uint64_t> orient2d_exact_calls{0};

}  // namespace

namespace detail {

int orient3d_exact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  // Four points on one axis-aligned plane are coplanar, exactly: the common case on the
  // flat faces of CAD parts, where the filter cannot decide and CGAL's exact path is slow.
  if ((a.x == b.x && a.x == c.x && a.x == d.x) || (a.y == b.y && a.y == c.y && a.y == d.y) ||
      (a.z == b.z && a.z == c.z && a.z == d.z))
    return 0;
  orient3d_exact_calls.fetch_add(1, std::memory_order_relaxed);
  const Kernel::Point_3 pa(a.x, a.y, a.z), pb(b.x, b.y, b.z), pc(c.x, c.y, c.z), pd(d.x, d.y, d.z);
  return static_cast<int>(CGAL::orientation(pa, pb, pc, pd));
}

int orient2d_exact(double ax, double ay, double bx, double by, double cx, double cy) {
  if ((ax == bx && ax == cx) || (ay == by && ay == cy)) return 0;  // on one axis-parallel line
  orient2d_exact_calls.fetch_add(1, std::memory_order_relaxed);
  const Kernel::Point_2 pa(ax, ay), pb(bx, by), pc(cx, cy);
  return static_cast<int>(CGAL::orientation(pa, pb, pc));
}

}  // namespace detail

PredicateStats predicate_stats() {
  return {orient3d_exact_calls.load(std::memory_order_relaxed), orient2d_exact_calls.load(std::memory_order_relaxed)};
}

}  // namespace crackmesh::geometry
