#include "crackmesh/geometry/surface_check.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>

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

// A hash table with open addressing and linear probing, for the check's edges and
// triangles: keys are only added (none removed), so a slot holds a key or the empty one.
template <class Key, class Value, class Hash>
class FlatTable {
 public:
  FlatTable(std::size_t expected, Key empty) : empty_(empty) {
    std::size_t capacity = 16;
    while (capacity < 2 * expected) capacity *= 2;
    slots_.assign(capacity, {empty_, Value{}});
  }
  // The value of key k; a new key gets Value{} (and `added` is set).
  Value& at(const Key& k, bool& added) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    for (std::size_t i = home(k);; i = (i + 1) & (slots_.size() - 1)) {
      Slot& s = slots_[i];
      if (s.key == k) {
        added = false;
        return s.value;
      }
      if (s.key == empty_) {
        s.key = k;
        ++size_;
        added = true;
        return s.value;
      }
    }
  }
  template <class Visit>
  void for_each(Visit&& visit) const {
    for (const Slot& s : slots_)
      if (!(s.key == empty_)) visit(s.key, s.value);
  }

 private:
  struct Slot {
    Key key;
    Value value;
  };
  void grow() {
    std::vector<Slot> old(2 * slots_.size(), Slot{empty_, Value{}});
    old.swap(slots_);
    for (const Slot& s : old)
      if (!(s.key == empty_))
        for (std::size_t i = home(s.key);; i = (i + 1) & (slots_.size() - 1))
          if (slots_[i].key == empty_) {
            slots_[i] = s;
            break;
          }
  }
  // The top bits of the key's 64-bit mix (Fibonacci hashing): the low bits of a product
  // depend on the low bits of the key alone.
  std::size_t home(const Key& k) const {
    return static_cast<std::size_t>(Hash{}(k) >> (64 - std::countr_zero(slots_.size())));
  }
  Key empty_;
  std::vector<Slot> slots_;
  std::size_t size_ = 0;
};

struct EdgeHash {
  std::uint64_t operator()(std::uint64_t k) const { return k * 0x9E3779B97F4A7C15ull; }
};
struct TriangleHash {
  std::uint64_t operator()(const Triangle& s) const {
    const std::uint64_t k = static_cast<std::uint64_t>(static_cast<std::uint32_t>(s[0])) * 0x9E3779B97F4A7C15ull ^
                            static_cast<std::uint64_t>(static_cast<std::uint32_t>(s[1])) * 0xC2B2AE3D27D4EB4Full ^
                            static_cast<std::uint64_t>(static_cast<std::uint32_t>(s[2])) * 0x165667B19E3779F9ull;
    return (k ^ (k >> 29)) * 0xBF58476D1CE4E5B9ull;
  }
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

double enclosed_volume(const SurfaceMesh& mesh) {
  const auto& P = mesh.points;
  const Index np = mesh.nb_points();
  Vec3 c{};
  for (const Vec3& p : P) c += p;
  if (np > 0) c = c / static_cast<double>(np);
  double volume = 0.0;
  for (const Triangle& f : mesh.triangles) {
    if (std::any_of(f.begin(), f.end(), [&](Index v) { return v < 0 || v >= np; })) continue;
    volume += dot(P[f[0]] - c, cross(P[f[1]] - c, P[f[2]] - c)) / 6.0;
  }
  return volume;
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

  FlatTable<std::uint64_t, EdgeUse, EdgeHash> edges(mesh.triangles.size() * 3 / 2, ~std::uint64_t{0});
  // The sorted triple -> the first triangle with it.
  FlatTable<Triangle, Index, TriangleHash> seen(mesh.triangles.size(), Triangle{NO_INDEX, NO_INDEX, NO_INDEX});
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
    bool added = false;
    Index& seen_first = seen.at(s, added);
    if (added) {
      seen_first = t;
    } else {
      const Index first_id = seen_first;
      const Triangle& first = mesh.triangles[first_id];
      if (paired[first_id] || sort_ids(f[0], f[1], f[2]).odd == sort_ids(first[0], first[1], first[2]).odd) {
        add({SurfaceDefectKind::DuplicateTriangle, t, first_id});
        continue;
      }
      paired[first_id] = 1;  // an interface between two solids: the triangle and its reverse
      ++out.interface_pairs;
    }
    for (int k = 0; k < 3; ++k) {
      const Index a = f[k], b = f[(k + 1) % 3];
      EdgeUse& e = edges.at(edge_key(a, b), added);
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
  edges.for_each([&](std::uint64_t key, const EdgeUse& e) {
    if (e.forward != e.backward)
      bad.push_back({key, e});
    else if (e.forward > 1)
      ++out.shared_edges;
  });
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
  const double volume = enclosed_volume(mesh);
  out.enclosed_volume = volume;
  if (out.ok() && !(volume > 0.0)) add({SurfaceDefectKind::InwardOrientation});
  return out;
}

}  // namespace crackmesh::geometry
