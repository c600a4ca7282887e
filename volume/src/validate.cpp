#include "crackmesh/volume/validate.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "crackmesh/geometry/predicates.h"
#include "crackmesh/geometry/quality.h"
#include <limits>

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
struct FaceKeyHash {
  std::size_t operator()(const FaceKey& k) const {
    std::uint64_t h = static_cast<std::uint64_t>(k.a) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint64_t>(k.b) * 0xC2B2AE3D27D4EB4Full + (h >> 29);
    h ^= static_cast<std::uint64_t>(k.c) * 0x165667B19E3779F9ull + (h >> 31);
    return static_cast<std::size_t>(h);
  }
};

// A face keyed by its sorted ids; `parity` says whether the given winding is an even
// permutation of the sorted order (same orientation) or odd (opposite).
FaceKey key_of(Index a, Index b, Index c, bool& parity) {
  int swaps = 0;
  if (a > b) std::swap(a, b), ++swaps;
  if (b > c) std::swap(b, c), ++swaps;
  if (a > b) std::swap(a, b), ++swaps;
  parity = (swaps % 2) == 0;
  return {a, b, c};
}

struct FaceUse {
  int even = 0;  // tets having the face outward in the sorted winding
  int odd = 0;   // tets having it in the opposite winding
  Index tet = geometry::NO_INDEX;
};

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

  // Orientation, ids, and face pairing.
  std::unordered_map<FaceKey, FaceUse, FaceKeyHash> faces;
  faces.reserve(mesh.tets.size() * 2 + boundary.triangles.size());
  std::vector<char> used(np, 0);
  for (Index t = 0; t < mesh.nb_tets(); ++t) {
    const Tet& k = mesh.tets[t];
    if (std::any_of(k.begin(), k.end(), [&](Index v) { return v < 0 || v >= np; })) {
      ++r.bad_ids;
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
    for (const auto& lf : geometry::TET_FACES) {
      bool even;
      const FaceKey key = key_of(k[lf[0]], k[lf[1]], k[lf[2]], even);
      FaceUse& u = faces[key];
      (even ? u.even : u.odd) += 1;
      if (u.tet == geometry::NO_INDEX) u.tet = t;
    }
  }
  for (Index v = 0; v < np; ++v)
    if (!used[v]) {
      ++r.orphan_points;
      problem("point " + std::to_string(v) + " is used by no tet");
    }

  // Boundary triangles: each must be a face used once, outward with the same winding.
  std::unordered_map<FaceKey, char, FaceKeyHash> is_input;
  is_input.reserve(boundary.triangles.size());
  for (Index b = 0; b < boundary.nb_triangles(); ++b) {
    const Triangle& f = boundary.triangles[b];
    bool even;
    const FaceKey key = key_of(f[0], f[1], f[2], even);
    is_input[key] = 1;
    const auto it = faces.find(key);
    const bool match = it != faces.end() && it->second.even + it->second.odd == 1 &&
                       (even ? it->second.even : it->second.odd) == 1;
    if (!match) {
      ++r.missing_boundary;
      problem("boundary triangle " + std::to_string(b) + " " + tri_text(key) +
              (it == faces.end() ? " is not a face of any tet"
                                 : (it->second.even + it->second.odd > 1 ? " is shared by tets on both sides"
                                                                        : " is bounded by a tet on its outer side")));
    }
  }
  // Interior faces pair up; faces used once must be input triangles.
  std::vector<std::pair<FaceKey, FaceUse>> sorted(faces.begin(), faces.end());
  std::sort(sorted.begin(), sorted.end(), [](const auto& x, const auto& y) { return x.second.tet < y.second.tet; });
  for (const auto& [key, u] : sorted) {
    const int uses = u.even + u.odd;
    if (uses > 2 || (uses == 2 && u.even != 1)) {
      ++r.bad_faces;
      problem("face " + tri_text(key) + " of tet " + std::to_string(u.tet) + " is used " + std::to_string(uses) +
              " times" + (uses == 2 ? " in the same direction (overlapping tets)" : ""));
    } else if (uses == 1 && !is_input.count(key)) {
      ++r.extra_boundary;
      problem("face " + tri_text(key) + " of tet " + std::to_string(u.tet) +
              " is on the mesh boundary but is not an input triangle (a hole or a gap)");
    }
  }

  // Volume.
  Vec3 c{};
  for (const Vec3& p : boundary.points) c += p;
  if (boundary.nb_points() > 0) c = c / static_cast<double>(boundary.nb_points());
  double enclosed = 0.0;
  for (const Triangle& f : boundary.triangles) {
    if (std::any_of(f.begin(), f.end(), [&](Index v) { return v < 0 || v >= np; })) continue;
    enclosed += dot(P[f[0]] - c, cross(P[f[1]] - c, P[f[2]] - c)) / 6.0;
  }
  r.enclosed_volume = enclosed;
  r.relative_volume_error =
      std::fabs(r.tet_volume - enclosed) / std::max(std::fabs(enclosed), std::numeric_limits<double>::min());
  if (!(r.relative_volume_error <= 1e-9))
    problem("the tets' volume " + std::to_string(r.tet_volume) + " differs from the enclosed volume " +
            std::to_string(enclosed) + " (relative error " + std::to_string(r.relative_volume_error) + ")");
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
