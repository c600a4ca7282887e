// The tets left below a quality threshold, and the boundary triangles that hold them there
// (see improve.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "crackmesh/geometry/quality.h"
#include "crackmesh/volume/improve.h"

namespace crackmesh::volume {
namespace {

using geometry::Index;
using geometry::NO_INDEX;

// A boundary triangle this round does not limit a tet on it.
constexpr double GOOD_TRIANGLE_DEG = 20.0;

std::array<Index, 3> face_key(Index a, Index b, Index c) {
  std::array<Index, 3> v = {a, b, c};
  std::sort(v.begin(), v.end());
  return v;
}

// The angle between the normals of two triangles, degrees.
double normal_angle(const std::vector<geometry::Vec3>& P, const geometry::Triangle& f, const geometry::Triangle& g) {
  return geometry::normal_angle(P[f[0]], P[f[1]], P[f[2]], P[g[0]], P[g[1]], P[g[2]]);
}

// The boundary's angle inside the solid at edge (a, b) of the triangles `first` and `second`.
double inner_angle(const std::vector<geometry::Vec3>& P, const geometry::Triangle& first,
                   const geometry::Triangle& second, Index a, Index b) {
  Index d = NO_INDEX;
  for (Index v : second)
    if (v != a && v != b) d = v;
  if (d == NO_INDEX) return 180.0;
  return geometry::inner_angle(P[first[0]], P[first[1]], P[first[2]], P[second[0]], P[second[1]], P[second[2]], P[d]);
}

}  // namespace

std::vector<BadTet> bad_tets(const geometry::TetMesh& mesh, double threshold, std::size_t limit, std::size_t* count) {
  const auto& P = mesh.points;
  std::vector<BadTet> bad;
  for (Index t = 0; t < mesh.nb_tets(); ++t) {
    const auto& k = mesh.tets[t];
    const double alpha = geometry::radius_ratio(P[k[0]], P[k[1]], P[k[2]], P[k[3]]);
    if (alpha < threshold) bad.push_back({t, alpha, (P[k[0]] + P[k[1]] + P[k[2]] + P[k[3]]) / 4.0});
  }
  if (count) *count = bad.size();
  std::sort(bad.begin(), bad.end(),
            [](const BadTet& a, const BadTet& b) { return a.alpha != b.alpha ? a.alpha < b.alpha : a.tet < b.tet; });
  if (bad.size() > limit) bad.resize(limit);
  if (bad.empty()) return bad;
  // Boundary triangles by their (sorted) points, and at each point.
  std::map<std::array<Index, 3>, Index> by_face;
  std::vector<std::vector<Index>> at_point(P.size());
  std::vector<char> on_boundary(P.size(), 0);
  for (Index b = 0; b < static_cast<Index>(mesh.boundary.size()); ++b) {
    const auto& f = mesh.boundary[b];
    by_face.emplace(face_key(f[0], f[1], f[2]), b);
    for (Index v : f) {
      at_point[v].push_back(b);
      on_boundary[v] = 1;
    }
  }
  for (BadTet& bt : bad) {
    const auto& k = mesh.tets[bt.tet];
    const auto patch_of = [&](Index b) {
      return b < static_cast<Index>(mesh.boundary_patch.size()) ? mesh.boundary_patch[b] : NO_INDEX;
    };
    bt.fixed = on_boundary[k[0]] && on_boundary[k[1]] && on_boundary[k[2]] && on_boundary[k[3]];
    auto consider = [&](Index b) {
      const auto& f = mesh.boundary[b];
      const double angle = geometry::triangle_min_angle(P[f[0]], P[f[1]], P[f[2]]) * 180.0 / M_PI;
      if (bt.boundary_triangle == NO_INDEX || angle < bt.triangle_min_angle) {
        bt.boundary_triangle = b;
        bt.triangle_min_angle = angle;
      }
    };
    for (const auto& lf : geometry::TET_FACES) {
      const auto it = by_face.find(face_key(k[lf[0]], k[lf[1]], k[lf[2]]));
      if (it != by_face.end()) consider(it->second);
    }
    // (Its own triangles may be good while the tet reaches a bad one at its points: a
    // flat tet from a face down to the foot of a step lower than the triangles.)
    if (bt.boundary_triangle == NO_INDEX || bt.triangle_min_angle >= GOOD_TRIANGLE_DEG)
      for (Index v : k)
        for (Index b : at_point[v]) consider(b);
    if (bt.boundary_triangle != NO_INDEX && bt.boundary_triangle < static_cast<Index>(mesh.boundary_patch.size()))
      bt.patch = mesh.boundary_patch[bt.boundary_triangle];
    // Its sharpest boundary edge (one of exactly two boundary triangles).
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        std::vector<Index> on_edge;
        for (Index b : at_point[k[i]]) {
          const auto& f = mesh.boundary[b];
          if (std::find(f.begin(), f.end(), k[j]) != f.end()) on_edge.push_back(b);
        }
        if (on_edge.size() != 2) continue;
        const double angle = inner_angle(P, mesh.boundary[on_edge[0]], mesh.boundary[on_edge[1]], k[i], k[j]);
        if (angle >= geometry::SHARP_EDGE_DEG || (bt.sharp_edge_angle > 0.0 && angle >= bt.sharp_edge_angle)) continue;
        bt.sharp_edge_angle = std::max(angle, 1e-9);
        bt.sharp_edge_on_tet = true;
        for (int s = 0; s < 2; ++s) bt.sharp_edge_patches[s] = patch_of(on_edge[s]);
      }
    if (bt.sharp_edge_angle > 0.0 || !bt.fixed) continue;
    // Two boundary triangles at its points that face each other across the solid.
    std::vector<Index> around;
    for (Index v : k) around.insert(around.end(), at_point[v].begin(), at_point[v].end());
    std::sort(around.begin(), around.end());
    around.erase(std::unique(around.begin(), around.end()), around.end());
    double apart = 0.0;  // the largest angle between two of their outward normals
    for (std::size_t i = 0; i < around.size(); ++i)
      for (std::size_t j = i + 1; j < around.size(); ++j) {
        const double a = normal_angle(P, mesh.boundary[around[i]], mesh.boundary[around[j]]);
        if (a <= apart) continue;
        apart = a;
        bt.sharp_edge_patches[0] = patch_of(around[i]);
        bt.sharp_edge_patches[1] = patch_of(around[j]);
      }
    if (180.0 - apart < geometry::SHARP_EDGE_DEG)
      bt.sharp_edge_angle = std::max(180.0 - apart, 1e-9);
    else
      bt.sharp_edge_patches[0] = bt.sharp_edge_patches[1] = NO_INDEX;
  }
  return bad;
}

}  // namespace crackmesh::volume
