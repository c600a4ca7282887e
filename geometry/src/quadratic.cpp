// Quadratic tets from linear ones (see quadratic.h).
#include "crackmesh/geometry/quadratic.h"

#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <unordered_set>

#include "crackmesh/geometry/error.h"

namespace crackmesh::geometry {
namespace {

// Where the tet's Jacobian is tested: near each corner (not at it: a quarter-point tet is
// singular at its crack-tip corner by design) and at the centre.
constexpr double SAMPLES[5][3] = {
    {0.1, 0.1, 0.1}, {0.7, 0.1, 0.1}, {0.1, 0.7, 0.1}, {0.1, 0.1, 0.7}, {0.25, 0.25, 0.25}};

}  // namespace

double quadratic_jacobian(const TetMesh& mesh, Index t, double l1, double l2, double l3) {
  const double L[4] = {1.0 - l1 - l2 - l3, l1, l2, l3};
  // dL_i / dl_k for k = 1..3.
  auto dL = [](int i, int k) { return i == 0 ? -1.0 : (i == k ? 1.0 : 0.0); };
  Vec3 col[3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  const Tet& v = mesh.tets[t];
  for (int k = 1; k <= 3; ++k) {
    Vec3 d{0, 0, 0};
    for (int i = 0; i < 4; ++i) d += ((4.0 * L[i] - 1.0) * dL(i, k)) * mesh.points[v[i]];
    for (int e = 0; e < 6; ++e) {
      const int i = TET_EDGES[e][0], j = TET_EDGES[e][1];
      d += (4.0 * (dL(i, k) * L[j] + L[i] * dL(j, k))) * mesh.points[mesh.edge_points[t][e]];
    }
    col[k - 1] = d;
  }
  return dot(col[0], cross(col[1], col[2]));
}

QuadraticStats make_quadratic(TetMesh& mesh, const QuadraticParams& params) {
  if (mesh.quadratic()) throw Error(ErrorCode::InvalidArgument, "the mesh is quadratic already");
  QuadraticStats stats;
  const std::unordered_set<Index> front(params.quarter_point_at.begin(), params.quarter_point_at.end());
  std::unordered_map<std::uint64_t, std::pair<Index, Index>> boundary_patch;  // the patches on each side
  for (std::size_t b = 0; b < mesh.boundary.size(); ++b)
    for (int i = 0; i < 3; ++i) {
      const Index patch = mesh.boundary_patch.empty() ? 0 : mesh.boundary_patch[b];
      auto [it, fresh] =
          boundary_patch.try_emplace(edge_key(mesh.boundary[b][i], mesh.boundary[b][(i + 1) % 3]), patch, NO_INDEX);
      if (!fresh && it->second.first != patch) it->second.second = patch;
    }
  std::unordered_map<std::uint64_t, Index> point_of;
  point_of.reserve(mesh.tets.size() * 2);
  std::vector<Vec3> straight;  // the chord midpoint of each new point, by new index
  std::vector<char> curved;
  const Index first_new = mesh.nb_points();
  auto edge_point = [&](Index a, Index b) {
    const auto [it, fresh] = point_of.try_emplace(edge_key(a, b), mesh.nb_points());
    if (!fresh) return it->second;
    const Vec3 pa = mesh.points[a], pb = mesh.points[b], mid = 0.5 * (pa + pb);
    Vec3 p = mid;
    bool moved = false;
    if (front.count(a) != front.count(b)) {
      p = front.count(a) ? pa + 0.25 * (pb - pa) : pb + 0.25 * (pa - pb);
      ++stats.quarter_points;
    } else if (params.place_boundary) {
      const auto bp = boundary_patch.find(edge_key(a, b));
      if (bp != boundary_patch.end()) {
        p = params.place_boundary(bp->second.first, bp->second.second, pa, pb, mid);
        moved = !(p == mid);
      }
    }
    mesh.points.push_back(p);
    straight.push_back(mid);
    curved.push_back(moved);
    stats.curved += moved;
    return it->second;
  };
  mesh.edge_points.resize(mesh.tets.size());
  for (std::size_t t = 0; t < mesh.tets.size(); ++t)
    for (int e = 0; e < 6; ++e)
      mesh.edge_points[t][e] = edge_point(mesh.tets[t][TET_EDGES[e][0]], mesh.tets[t][TET_EDGES[e][1]]);
  mesh.boundary_edge_points.resize(mesh.boundary.size());
  for (std::size_t b = 0; b < mesh.boundary.size(); ++b)
    for (int i = 0; i < 3; ++i) {
      const auto it = point_of.find(edge_key(mesh.boundary[b][i], mesh.boundary[b][(i + 1) % 3]));
      if (it == point_of.end())
        throw Error(ErrorCode::InvalidMesh, "boundary triangle " + std::to_string(b) + " has an edge of no tet");
      mesh.boundary_edge_points[b][i] = it->second;
    }
  stats.edge_points = mesh.nb_points() - first_new;
  // Curved points that fold a tet go back onto their chord.
  for (int pass = 0; pass < 3; ++pass) {
    bool changed = false;
    for (Index t = 0; t < mesh.nb_tets(); ++t) {
      bool folded = false;
      for (const auto& s : SAMPLES) folded |= !(quadratic_jacobian(mesh, t, s[0], s[1], s[2]) > 0.0);
      if (!folded) continue;
      for (Index p : mesh.edge_points[t]) {
        const Index k = p - first_new;
        if (!curved[k]) continue;
        mesh.points[p] = straight[k];
        curved[k] = 0;
        ++stats.straightened;
        changed = true;
      }
    }
    if (!changed) break;
  }
  return stats;
}

}  // namespace crackmesh::geometry
