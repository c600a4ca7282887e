#include "crackmesh/geometry/surface_check.h"

#include <algorithm>
#include <unordered_map>

#include "crackmesh/geometry/predicates.h"

namespace crackmesh::geometry {
namespace {

bool is_collinear(const Vec3& a, const Vec3& b, const Vec3& c) {
  return orient2d(a.x, a.y, b.x, b.y, c.x, c.y) == 0 && orient2d(a.y, a.z, b.y, b.z, c.y, c.z) == 0 &&
         orient2d(a.z, a.x, b.z, b.x, c.z, c.x) == 0;
}

struct EdgeUse {
  Index first_triangle = NO_INDEX;
  Index second_triangle = NO_INDEX;
  int forward = 0;   // uses as (min, max)
  int backward = 0;  // uses as (max, min)
};

}  // namespace

const char* defect_name(SurfaceDefectKind kind) {
  switch (kind) {
    case SurfaceDefectKind::PointOutOfRange:
      return "point id out of range";
    case SurfaceDefectKind::NonFinitePoint:
      return "non-finite point";
    case SurfaceDefectKind::DegenerateTriangle:
      return "degenerate triangle";
    case SurfaceDefectKind::DuplicateTriangle:
      return "duplicate triangle";
    case SurfaceDefectKind::OpenEdge:
      return "open edge";
    case SurfaceDefectKind::NonManifoldEdge:
      return "non-manifold edge";
    case SurfaceDefectKind::InconsistentOrientation:
      return "inconsistent orientation";
    case SurfaceDefectKind::InwardOrientation:
      return "inward orientation";
    case SurfaceDefectKind::SelfIntersection:
      return "self-intersection";
  }
  return "defect";
}

std::string SurfaceCheck::describe(std::size_t max_lines) const {
  std::string s;
  for (std::size_t k = 0; k < defects.size() && k < max_lines; ++k) {
    const SurfaceDefect& d = defects[k];
    if (!s.empty()) s += "\n";
    s += defect_name(d.kind);
    switch (d.kind) {
      case SurfaceDefectKind::OpenEdge:
      case SurfaceDefectKind::NonManifoldEdge:
      case SurfaceDefectKind::InconsistentOrientation:
        s += " (" + std::to_string(d.a) + ", " + std::to_string(d.b) + ") of triangle " + std::to_string(d.triangle);
        if (d.other != NO_INDEX) s += " and triangle " + std::to_string(d.other);
        break;
      case SurfaceDefectKind::DuplicateTriangle:
        s += ": triangle " + std::to_string(d.triangle) + " repeats triangle " + std::to_string(d.other);
        break;
      case SurfaceDefectKind::SelfIntersection:
        s += ": triangle " + std::to_string(d.triangle) + " crosses triangle " + std::to_string(d.other);
        break;
      case SurfaceDefectKind::NonFinitePoint:
        s += ": point " + std::to_string(d.a);
        break;
      case SurfaceDefectKind::InwardOrientation:
        s += ": the enclosed volume is " + std::to_string(enclosed_volume) + " (normals must point out of the solid)";
        break;
      default:
        s += ": triangle " + std::to_string(d.triangle);
        break;
    }
  }
  if (defects.size() > max_lines) s += "\n... and " + std::to_string(defects.size() - max_lines) + " more";
  return s;
}

SurfaceCheck check_closed_surface(const SurfaceMesh& mesh, std::size_t limit) {
  SurfaceCheck out;
  auto add = [&](SurfaceDefect d) {
    if (out.defects.size() < limit) out.defects.push_back(d);
  };
  const auto& P = mesh.points;
  for (Index v = 0; v < mesh.nb_points(); ++v)
    if (!is_finite(P[v])) add({SurfaceDefectKind::NonFinitePoint, NO_INDEX, NO_INDEX, v});
  if (!out.ok()) return out;

  std::unordered_map<std::uint64_t, EdgeUse> edges;
  edges.reserve(mesh.triangles.size() * 2);
  std::unordered_map<std::uint64_t, Index> seen;  // hash of the sorted triple -> first triangle
  seen.reserve(mesh.triangles.size());
  std::vector<char> paired(mesh.triangles.size(), 0);  // a first triangle that met its reverse
  bool indices_ok = true;
  for (Index t = 0; t < mesh.nb_triangles(); ++t) {
    const Triangle& f = mesh.triangles[t];
    if (std::any_of(f.begin(), f.end(), [&](Index v) { return v < 0 || v >= mesh.nb_points(); })) {
      add({SurfaceDefectKind::PointOutOfRange, t});
      indices_ok = false;
      continue;
    }
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2] || is_collinear(P[f[0]], P[f[1]], P[f[2]])) {
      add({SurfaceDefectKind::DegenerateTriangle, t});
      continue;
    }
    Triangle s = f;
    std::sort(s.begin(), s.end());
    const std::uint64_t key = (static_cast<std::uint64_t>(s[0]) * 0x9E3779B97F4A7C15ull) ^
                              (static_cast<std::uint64_t>(s[1]) * 0xC2B2AE3D27D4EB4Full) ^
                              (static_cast<std::uint64_t>(s[2]) * 0x165667B19E3779F9ull);
    const auto [it, inserted] = seen.try_emplace(key, t);
    if (!inserted) {
      Triangle o = mesh.triangles[it->second];
      std::sort(o.begin(), o.end());
      if (o == s) {
        const Triangle& first = mesh.triangles[it->second];
        if (paired[it->second] ||
            sort_ids(f[0], f[1], f[2]).odd == sort_ids(first[0], first[1], first[2]).odd) {
          add({SurfaceDefectKind::DuplicateTriangle, t, it->second});
          continue;
        }
        paired[it->second] = 1;  // an interface between two solids: the triangle and its reverse
        ++out.interface_pairs;
      }
    }
    for (int k = 0; k < 3; ++k) {
      const Index a = f[k], b = f[(k + 1) % 3];
      EdgeUse& e = edges[edge_key(a, b)];
      if (e.first_triangle == NO_INDEX)
        e.first_triangle = t;
      else if (e.second_triangle == NO_INDEX)
        e.second_triangle = t;
      (a < b ? e.forward : e.backward) += 1;
    }
  }
  if (!indices_ok) return out;
  // Report edge defects in the order of their first triangle (deterministic).
  std::vector<std::pair<std::uint64_t, EdgeUse>> bad;
  for (const auto& [key, e] : edges)
    if (e.forward != e.backward)
      bad.push_back({key, e});
    else if (e.forward > 1)
      ++out.shared_edges;
  std::sort(bad.begin(), bad.end(), [](const auto& x, const auto& y) {
    return x.second.first_triangle != y.second.first_triangle ? x.second.first_triangle < y.second.first_triangle
                                                              : x.first < y.first;
  });
  for (const auto& [key, e] : bad) {
    const Index a = static_cast<Index>(key >> 32), b = static_cast<Index>(key & 0xFFFFFFFFu);
    const int uses = e.forward + e.backward;
    const SurfaceDefectKind kind = uses == 1  ? SurfaceDefectKind::OpenEdge
                                   : uses > 2 ? SurfaceDefectKind::NonManifoldEdge
                                              : SurfaceDefectKind::InconsistentOrientation;
    add({kind, e.first_triangle, uses >= 2 ? e.second_triangle : NO_INDEX, a, b});
  }
  // Enclosed volume against the centroid of the points (less cancellation than the origin).
  Vec3 c{};
  for (const Vec3& p : P) c += p;
  if (!P.empty()) c = c / static_cast<double>(P.size());
  double volume = 0.0;
  for (const Triangle& f : mesh.triangles) volume += dot(P[f[0]] - c, cross(P[f[1]] - c, P[f[2]] - c)) / 6.0;
  out.enclosed_volume = volume;
  if (out.ok() && !(volume > 0.0)) add({SurfaceDefectKind::InwardOrientation});
  return out;
}

}  // namespace crackmesh::geometry
