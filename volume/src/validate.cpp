#include "crackmesh/volume/validate.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>

#include "crackmesh/geometry/predicates.h"
#include "crackmesh/geometry/quality.h"
#include "crackmesh/geometry/surface_check.h"

namespace crackmesh::volume {
namespace {

using geometry::Index;
using geometry::Tet;
using geometry::Triangle;
using geometry::Vec3;

struct FaceKey {
  Index a, b, c;
  bool operator==(const FaceKey&) const = default;
};
// A face keyed by its sorted ids; `parity` says whether the given winding is an even
// permutation of the sorted order (same orientation) or odd (opposite).
FaceKey key_of(Index a, Index b, Index c, bool& parity) {
  const geometry::SortedIds s = geometry::sort_ids(a, b, c);
  parity = !s.odd;
  return {s.a, s.b, s.c};
}

std::string tet_text(Index t, const Tet& k) {
  return "tet " + std::to_string(t) + " (" + std::to_string(k[0]) + ", " + std::to_string(k[1]) + ", " +
         std::to_string(k[2]) + ", " + std::to_string(k[3]) + ")";
}

std::string tri_text(const FaceKey& f) {
  return "(" + std::to_string(f.a) + ", " + std::to_string(f.b) + ", " + std::to_string(f.c) + ")";
}

}  // namespace

std::string ValidationReport::describe(std::size_t max_lines) const {
  std::string s;
  for (std::size_t k = 0; k < problems.size() && k < max_lines; ++k) s += (k ? "\n" : "") + problems[k];
  if (problems.size() > max_lines) s += "\n... and " + std::to_string(problems.size() - max_lines) + " more";
  return s;
}

ValidationReport validate(const geometry::TetMesh& mesh, const geometry::SurfaceMesh& boundary) {
  constexpr std::size_t MAX_PROBLEMS = 50;
  ValidationReport r;
  r.tets = mesh.nb_tets();
  auto problem = [&](std::string s) {
    if (r.problems.size() < MAX_PROBLEMS) r.problems.push_back(std::move(s));
  };
  const auto& P = mesh.points;
  const Index np = mesh.nb_points();

  // Input points keep their ids and coordinates.
  if (boundary.nb_points() > np) {
    problem("the mesh has " + std::to_string(np) + " points, fewer than the boundary's " +
            std::to_string(boundary.nb_points()));
    return r;
  }
  for (Index v = 0; v < boundary.nb_points(); ++v)
    if (!(P[v] == boundary.points[v])) {
      ++r.moved_points;
      problem("boundary point " + std::to_string(v) + " moved");
    }

  // Orientation and ids; every tet face as (sorted key, tet and parity), sorted, so that
  // pairing is a walk over equal keys (16 bytes a face, no hash table).
  struct FaceRec {
    FaceKey key;
    Index tag;  // 2 tet + (1 when the tet winds the face like the sorted key)
    bool operator<(const FaceRec& o) const {
      if (key.a != o.key.a) return key.a < o.key.a;
      if (key.b != o.key.b) return key.b < o.key.b;
      if (key.c != o.key.c) return key.c < o.key.c;
      return tag < o.tag;
    }
  };
  // Ids, orientation and volume; then the faces, sorted by a counting sort on their
  // smallest id (the tets are walked twice, to count and to place, so the faces are held
  // once) and each point's few faces by the rest.
  std::vector<char> used(np, 0), good(mesh.tets.size(), 1);
  std::vector<Index> start(static_cast<std::size_t>(np) + 1, 0);
  for (Index t = 0; t < mesh.nb_tets(); ++t) {
    const Tet& k = mesh.tets[t];
    if (std::any_of(k.begin(), k.end(), [&](Index v) { return v < 0 || v >= np; })) {
      ++r.bad_ids;
      good[t] = 0;
      problem(tet_text(t, k) + " uses a point id out of range");
      continue;
    }
    for (Index v : k) used[v] = 1;
    const int o = geometry::orient3d(P[k[0]], P[k[1]], P[k[2]], P[k[3]]);
    if (o < 0) {
      ++r.inverted_tets;
      problem(tet_text(t, k) + " is inverted");
    } else if (o == 0) {
      ++r.flat_tets;
      problem(tet_text(t, k) + " is flat (zero volume)");
    }
    r.tet_volume += geometry::signed_volume(P[k[0]], P[k[1]], P[k[2]], P[k[3]]);
    for (const auto& lf : geometry::TET_FACES) ++start[std::min({k[lf[0]], k[lf[1]], k[lf[2]]}) + 1];
  }
  for (Index v = 0; v < np; ++v) start[v + 1] += start[v];
  std::vector<FaceRec> recs(static_cast<std::size_t>(start.back()));
  {
    std::vector<Index> fill(start.begin(), start.end() - 1);
    for (Index t = 0; t < mesh.nb_tets(); ++t) {
      if (!good[t]) continue;
      const Tet& k = mesh.tets[t];
      for (const auto& lf : geometry::TET_FACES) {
        bool even;
        const FaceKey key = key_of(k[lf[0]], k[lf[1]], k[lf[2]], even);
        recs[fill[key.a]++] = {key, 2 * t + (even ? 1 : 0)};
      }
    }
  }
  for (Index v = 0; v < np; ++v)
    if (start[v + 1] - start[v] > 1) std::sort(recs.begin() + start[v], recs.begin() + start[v + 1]);
  for (Index v = 0; v < np; ++v)
    if (!used[v]) {
      ++r.orphan_points;
      problem("point " + std::to_string(v) + " is used by no tet");
    }
  auto group_of = [&](const FaceKey& key) {
    const auto lo = std::lower_bound(recs.begin(), recs.end(), FaceRec{key, INT32_MIN});
    auto hi = lo;
    while (hi != recs.end() && hi->key == key) ++hi;
    return std::pair{lo, hi};
  };

  // Boundary triangles: each must be a face of one tet, on its inner side (the tet winds it
  // the same way), and of no other tet, except at an interface between two solids, where
  // the triangle and its reverse are both input and each bounds a tet of its own solid.
  std::vector<FaceKey> inputs;
  inputs.reserve(boundary.triangles.size());
  for (const Triangle& f : boundary.triangles) {
    bool even;
    inputs.push_back(key_of(f[0], f[1], f[2], even));
  }
  auto key_less = [](const FaceKey& x, const FaceKey& y) {
    return x.a != y.a ? x.a < y.a : (x.b != y.b ? x.b < y.b : x.c < y.c);
  };
  std::sort(inputs.begin(), inputs.end(), key_less);
  for (Index b = 0; b < boundary.nb_triangles(); ++b) {
    const Triangle& f = boundary.triangles[b];
    bool even;
    const FaceKey key = key_of(f[0], f[1], f[2], even);
    const auto [lo, hi] = group_of(key);
    const auto uses = hi - lo;
    const auto [in_lo, in_hi] = std::equal_range(inputs.begin(), inputs.end(), key, key_less);
    const auto expected = in_hi - in_lo;  // 2 at an interface
    int inner = 0;
    for (auto it = lo; it != hi; ++it) inner += ((it->tag & 1) == 1) == even;
    const bool match = uses == expected && inner == 1;
    if (!match) {
      ++r.missing_boundary;
      problem("boundary triangle " + std::to_string(b) + " " + tri_text(key) +
              (uses == 0          ? " is not a face of any tet"
               : uses > expected ? " is shared by tets on both sides"
               : uses < expected ? " is an interface between solids with a tet on one side only"
               : inner == 0      ? " is bounded by a tet on its outer side"
                                 : " is bounded by tets on its inner side only"));
    }
  }
  // Interior faces pair up; faces used once must be input triangles.
  for (std::size_t i = 0; i < recs.size();) {
    std::size_t j = i;
    int even = 0;
    while (j < recs.size() && recs[j].key == recs[i].key) even += recs[j++].tag & 1;
    const int uses = static_cast<int>(j - i);
    const Index tet = recs[i].tag / 2;
    if (uses > 2 || (uses == 2 && even != 1)) {
      ++r.bad_faces;
      problem("face " + tri_text(recs[i].key) + " of tet " + std::to_string(tet) + " is used " + std::to_string(uses) +
              " times" + (uses == 2 ? " in the same direction (overlapping tets)" : ""));
    } else if (uses == 1 && !std::binary_search(inputs.begin(), inputs.end(), recs[i].key, key_less)) {
      ++r.extra_boundary;
      problem("face " + tri_text(recs[i].key) + " of tet " + std::to_string(tet) +
              " is on the mesh boundary but is not an input triangle (a hole or a gap)");
    }
    i = j;
  }

  // Volume.
  const double enclosed = geometry::enclosed_volume(boundary);
  r.enclosed_volume = enclosed;
  r.relative_volume_error =
      std::fabs(r.tet_volume - enclosed) / std::max(std::fabs(enclosed), std::numeric_limits<double>::min());
  if (!(r.relative_volume_error <= 1e-9))
    problem("the tets' volume " + std::to_string(r.tet_volume) + " differs from the enclosed volume " +
            std::to_string(enclosed) + " (relative error " + std::to_string(r.relative_volume_error) + ")");
  return r;
}

ValidationReport validate(const geometry::TetMesh& mesh, const geometry::CrackedSurface& boundary) {
  ValidationReport r = validate(mesh, boundary.surface);
  const auto& side = boundary.point_side;
  for (Index t = 0; t < mesh.nb_tets(); ++t) {
    int sides = 0;
    for (Index v : mesh.tets[t])
      if (v >= 0 && v < static_cast<Index>(side.size())) sides |= side[v] > 0 ? 1 : (side[v] < 0 ? 2 : 0);
    if (sides == 3) {
      if (r.two_sided_tets++ < 5)
        r.problems.push_back(tet_text(t, mesh.tets[t]) + " has points of both sides of a crack");
    }
  }
  return r;
}

ValidationReport validate(const geometry::TetMesh& mesh) {
  geometry::SurfaceMesh boundary;
  boundary.triangles = mesh.boundary;
  boundary.patch = mesh.boundary_patch;
  boundary.points = mesh.points;  // no separate input points: compare against themselves
  return validate(mesh, boundary);
}

}  // namespace crackmesh::volume
