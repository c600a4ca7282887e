// Knife edges and cusps between CAD faces (see sharp_edges.h).
#include "sharp_edges.h"

#include <algorithm>
#include <map>
#include <unordered_map>
#include <utility>

#include "crackmesh/geometry/quality.h"

namespace crackmesh::surface {

std::vector<SharpEdge> sharp_edges(const geometry::SurfaceMesh& mesh, double below_deg) {
  using geometry::Index;
  // The triangles on each edge between two patches (more than two: left out).
  std::unordered_map<std::uint64_t, std::vector<Index>> on_edge;
  for (Index t = 0; t < mesh.nb_triangles(); ++t)
    for (int k = 0; k < 3; ++k)
      on_edge[geometry::edge_key(mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3])].push_back(t);
  std::map<std::pair<int, int>, SharpEdge> by_pair;
  const auto& P = mesh.points;
  for (const auto& [key, tris] : on_edge) {
    if (tris.size() != 2 || mesh.patch[tris[0]] == mesh.patch[tris[1]]) continue;
    const Index a = static_cast<Index>(key >> 32), b = static_cast<Index>(key & 0xffffffffu);
    const geometry::Triangle &f = mesh.triangles[tris[0]], &g = mesh.triangles[tris[1]];
    Index apex = geometry::NO_INDEX;
    for (Index v : g)
      if (v != a && v != b) apex = v;
    if (apex == geometry::NO_INDEX) continue;
    const double angle = geometry::inner_angle(P[f[0]], P[f[1]], P[f[2]], P[g[0]], P[g[1]], P[g[2]], P[apex]);
    if (!(angle < below_deg)) continue;
    const int p = static_cast<int>(mesh.patch[tris[0]]), q = static_cast<int>(mesh.patch[tris[1]]);
    SharpEdge& e = by_pair.try_emplace({std::min(p, q), std::max(p, q)}).first->second;
    e.faces[0] = std::min(p, q);
    e.faces[1] = std::max(p, q);
    ++e.edges;
    // The sharpest spot; ties to the smaller point ids (the map's order does not matter).
    const std::pair<Index, Index> ids{a, b};
    if (e.edges == 1 || angle < e.angle_deg || (angle == e.angle_deg && ids < e.points)) {
      e.angle_deg = angle;
      e.at = 0.5 * (P[a] + P[b]);
      e.points = ids;
    }
  }
  std::vector<SharpEdge> out;
  for (const auto& [pair, e] : by_pair) out.push_back(e);
  std::stable_sort(out.begin(), out.end(),
                   [](const SharpEdge& x, const SharpEdge& y) { return x.angle_deg < y.angle_deg; });
  return out;
}

}  // namespace crackmesh::surface
