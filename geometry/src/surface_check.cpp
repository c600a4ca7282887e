#include "crackmesh/geometry/surface_check.h"

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "crackmesh/geometry/predicates.h"

namespace crackmesh::geometry {
namespace {

bool is_collinear(const Vec3& a, const Vec3& b, const Vec3& c) {
  return orient2d(a.x, a.y, b.x, b.y, c.x, c.y) == 0 && orient2d(a.y, a.z, b.y, b.z, c.y, c.z) == 0 &&
         orient2d(a.z, a.x, b.z, b.x, c.z, c.x) == 0;
}

// Items grouped by a small key (a point id), in their order of arrival within each group:
// a counting sort (compressed rows). The check groups edges and triangles by their
// smallest point: the counts fit in cache and most rows hold a handful, where a hash table
// of all edges would take a cache miss for nearly every lookup.
template <class Item>
class Rows {
 public:
  // keys(emit) calls emit(key, item) for every item, the same sequence each time it runs.
  template <class Keys>
  Rows(std::size_t nb_keys, Keys&& keys) : start_(nb_keys + 1, 0) {
    keys([&](Index key, const Item&) { ++start_[static_cast<std::size_t>(key) + 1]; });
    for (std::size_t k = 0; k < nb_keys; ++k) start_[k + 1] += start_[k];
    items_.resize(start_[nb_keys]);
    std::vector<std::size_t> next(start_.begin(), start_.end() - 1);
    keys([&](Index key, const Item& item) { items_[next[static_cast<std::size_t>(key)]++] = item; });
  }
  std::size_t size() const { return start_.size() - 1; }
  std::span<Item> row(std::size_t k) { return {items_.data() + start_[k], items_.data() + start_[k + 1]}; }

 private:
  std::vector<std::size_t> start_;
  std::vector<Item> items_;
};

// Sorts a row by `less`, stably: rows are short, so by insertion, but a long one (a point
// of very high valence) by merge sort.
template <class Item, class Less>
void sort_row(std::span<Item> row, Less less) {
  if (row.size() > 32) {
    std::stable_sort(row.begin(), row.end(), less);
    return;
  }
  for (std::size_t i = 1; i < row.size(); ++i)
    for (std::size_t j = i; j > 0 && less(row[j], row[j - 1]); --j) std::swap(row[j], row[j - 1]);
}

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

  // Per triangle, in order: out of range, degenerate, a duplicate (of `first`), or kept.
  enum Status : std::int8_t { KEPT, OUT_OF_RANGE, DEGENERATE, DUPLICATE };
  const Index nt = mesh.nb_triangles();
  std::vector<std::int8_t> status(static_cast<std::size_t>(nt), KEPT);
  bool indices_ok = true;
  for (Index t = 0; t < nt; ++t) {
    const Triangle& f = mesh.triangles[t];
    if (std::any_of(f.begin(), f.end(), [&](Index v) { return v < 0 || v >= mesh.nb_points(); })) {
      status[t] = OUT_OF_RANGE;
      indices_ok = false;
    } else if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2] || is_collinear(P[f[0]], P[f[1]], P[f[2]])) {
      status[t] = DEGENERATE;
    }
  }
  // Triangles with the same three points, by their smallest one: the first of a set keeps
  // its place, and each later one is a duplicate of it, but for the first wound the other
  // way, which makes an interface with it (two solids meet there).
  std::vector<Index> first(static_cast<std::size_t>(nt), NO_INDEX);
  {
    struct Same {
      Index b, c, t;
    };
    Rows<Same> by_point(static_cast<std::size_t>(mesh.nb_points()), [&](auto&& emit) {
      for (Index t = 0; t < nt; ++t)
        if (status[t] == KEPT) {
          const SortedIds s = sort_ids(mesh.triangles[t][0], mesh.triangles[t][1], mesh.triangles[t][2]);
          emit(s.a, Same{s.b, s.c, t});
        }
    });
    for (std::size_t v = 0; v < by_point.size(); ++v) {
      const std::span<Same> row = by_point.row(v);
      if (row.size() < 2) continue;
      sort_row(row, [](const Same& x, const Same& y) { return x.b != y.b ? x.b < y.b : x.c < y.c; });
      for (std::size_t i = 0; i < row.size();) {
        std::size_t j = i + 1;
        while (j < row.size() && row[j].b == row[i].b && row[j].c == row[i].c) ++j;
        const Index lead = row[i].t;  // (a stable sort: the first in triangle order)
        const Triangle& lf = mesh.triangles[lead];
        const bool lead_odd = sort_ids(lf[0], lf[1], lf[2]).odd;
        bool paired = false;
        for (std::size_t k = i + 1; k < j; ++k) {
          const Triangle& f = mesh.triangles[row[k].t];
          if (paired || sort_ids(f[0], f[1], f[2]).odd == lead_odd) {
            status[row[k].t] = DUPLICATE;
            first[row[k].t] = lead;
          } else {
            paired = true;  // an interface between two solids: the triangle and its reverse
            ++out.interface_pairs;
          }
        }
        i = j;
      }
    }
  }
  for (Index t = 0; t < nt; ++t) {
    if (status[t] == OUT_OF_RANGE) add({SurfaceDefectKind::PointOutOfRange, t});
    if (status[t] == DEGENERATE) add({SurfaceDefectKind::DegenerateTriangle, t});
    if (status[t] == DUPLICATE) add({SurfaceDefectKind::DuplicateTriangle, t, first[t]});
  }
  if (!indices_ok) return out;
  // The uses of each edge of the kept triangles, by its smaller point, in triangle order.
  struct Use {
    Index other;  // the edge's larger point
    Index t;
    bool forward;  // used as (smaller, larger)
  };
  Rows<Use> edges(static_cast<std::size_t>(mesh.nb_points()), [&](auto&& emit) {
    for (Index t = 0; t < nt; ++t)
      if (status[t] == KEPT)
        for (int k = 0; k < 3; ++k) {
          const Index a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
          emit(std::min(a, b), Use{std::max(a, b), t, a < b});
        }
  });
  // Edges whose uses do not pair up, reported in the order of their first triangle
  // (deterministic); each with its first two triangles.
  struct Bad {
    Index first_triangle, second_triangle, a, b;
    int uses;
  };
  std::vector<Bad> bad;
  for (std::size_t v = 0; v < edges.size(); ++v) {
    const std::span<Use> row = edges.row(v);
    sort_row(row, [](const Use& x, const Use& y) { return x.other < y.other; });
    for (std::size_t i = 0; i < row.size();) {
      std::size_t j = i;
      int forward = 0, backward = 0;
      for (; j < row.size() && row[j].other == row[i].other; ++j) (row[j].forward ? forward : backward) += 1;
      if (forward != backward)
        bad.push_back({row[i].t, j - i >= 2 ? row[i + 1].t : NO_INDEX, static_cast<Index>(v), row[i].other,
                       forward + backward});
      else if (forward > 1)
        ++out.shared_edges;
      i = j;
    }
  }
  std::sort(bad.begin(), bad.end(), [](const Bad& x, const Bad& y) {
    return x.first_triangle != y.first_triangle ? x.first_triangle < y.first_triangle
                                                : edge_key(x.a, x.b) < edge_key(y.a, y.b);
  });
  for (const Bad& e : bad) {
    const SurfaceDefectKind kind = e.uses == 1  ? SurfaceDefectKind::OpenEdge
                                   : e.uses > 2 ? SurfaceDefectKind::NonManifoldEdge
                                                : SurfaceDefectKind::InconsistentOrientation;
    add({kind, e.first_triangle, e.uses >= 2 ? e.second_triangle : NO_INDEX, e.a, e.b});
  }
  const double volume = enclosed_volume(mesh);
  out.enclosed_volume = volume;
  if (out.ok() && !(volume > 0.0)) add({SurfaceDefectKind::InwardOrientation});
  return out;
}

}  // namespace crackmesh::geometry
