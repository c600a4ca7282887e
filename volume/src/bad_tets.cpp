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

std::array<Index, 3> face_key(Index a, Index b, Index c) {
  std::array<Index, 3> v = {a, b, c};
  std::sort(v.begin(), v.end());
  return v;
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
  std::sort(bad.begin(), bad.end(), [](const BadTet& a, const BadTet& b) {
    return a.alpha != b.alpha ? a.alpha < b.alpha : a.tet < b.tet;
  });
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
    if (bt.boundary_triangle == NO_INDEX)
      for (Index v : k)
        for (Index b : at_point[v]) consider(b);
    if (bt.boundary_triangle != NO_INDEX && bt.boundary_triangle < static_cast<Index>(mesh.boundary_patch.size()))
      bt.patch = mesh.boundary_patch[bt.boundary_triangle];
  }
  return bad;
}

}  // namespace crackmesh::volume
