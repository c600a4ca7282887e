// Crack surfaces read from a file: checks and front extraction (see insert.h).
#include "surface_crack.h"

#include <algorithm>
#include <map>
#include <string>

#include "crackmesh/cracks/insert.h"
#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"

namespace crackmesh::cracks {
namespace {

using geometry::Error;
using geometry::ErrorCode;
using geometry::Index;
using geometry::Triangle;

using Edge = std::pair<Index, Index>;

// The directed edges of the triangles, with the triangle each comes from.
std::map<Edge, std::vector<std::size_t>> directed_edges(const geometry::SurfaceMesh& m) {
  std::map<Edge, std::vector<std::size_t>> out;
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) out[{m.triangles[t][k], m.triangles[t][(k + 1) % 3]}].push_back(t);
  return out;
}

}  // namespace

CrackSurface read_crack_surface(const std::string& name, const std::string& file) {
  const std::string who = "crack " + name + " (" + file + ")";
  geometry::SurfaceMesh m;
  try {
    m = geometry::read_surface(file);
  } catch (const Error& e) {
    throw Error(e.code(), "crack " + name + ": " + e.what());
  }
  if (m.triangles.empty()) throw Error(ErrorCode::InvalidMesh, who + ": no triangles");
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const Triangle& f = m.triangles[t];
    const auto n = geometry::cross(m.points[f[1]] - m.points[f[0]], m.points[f[2]] - m.points[f[0]]);
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2] || !(geometry::norm(n) > 0.0))
      throw Error(ErrorCode::InvalidMesh, who + ": triangle " + std::to_string(t) + " is degenerate");
  }
  // Chords (edges between two border points that are not border edges) would be shared by
  // both crack sides: split them at their midpoints until none is left.
  for (int round = 0;; ++round) {
    const auto edges = directed_edges(m);
    std::vector<char> on_border(m.points.size(), 0);
    for (const auto& [e, tris] : edges) {
      if (tris.size() > 1)
        throw Error(ErrorCode::InvalidMesh, who + ": edge (" + std::to_string(e.first) + ", " +
                                                std::to_string(e.second) +
                                                ") is used twice in one direction "
                                                "(non-manifold or inconsistently oriented)");
      if (!edges.count({e.second, e.first})) on_border[e.first] = on_border[e.second] = 1;
    }
    std::vector<Edge> chords;
    for (const auto& [e, tris] : edges)
      if (e.first < e.second && edges.count({e.second, e.first}) && on_border[e.first] && on_border[e.second])
        chords.push_back(e);
    if (chords.empty()) break;
    if (round > 8) throw Error(ErrorCode::MeshingFailed, who + ": cannot split the chords between its border points");
    for (const Edge& e : chords) {
      const auto here = directed_edges(m);
      const auto a = here.find(e), b = here.find({e.second, e.first});
      if (a == here.end() || b == here.end()) continue;
      const Index mid = m.nb_points();
      m.points.push_back(0.5 * (m.points[e.first] + m.points[e.second]));
      for (std::size_t t : {a->second.front(), b->second.front()}) {
        const Triangle f = m.triangles[t];
        int k = 0;
        while (!((f[k] == e.first && f[(k + 1) % 3] == e.second) || (f[k] == e.second && f[(k + 1) % 3] == e.first)))
          ++k;
        const Index p = f[k], q = f[(k + 1) % 3], r = f[(k + 2) % 3];
        m.triangles[t] = {p, mid, r};
        m.triangles.push_back({mid, q, r});
      }
    }
  }
  // The front: the border edges, one loop.
  const auto edges = directed_edges(m);
  std::map<Index, Index> next;
  for (const auto& [e, tris] : edges)
    if (!edges.count({e.second, e.first})) {
      if (!next.emplace(e.first, e.second).second)
        throw Error(ErrorCode::InvalidMesh, who + ": its border touches itself at point " + std::to_string(e.first));
    }
  if (next.empty())
    throw Error(ErrorCode::InvalidMesh, who + ": the surface is closed; a crack surface needs a border");
  CrackSurface out;
  const Index start = next.begin()->first;
  Index v = start;
  do {
    out.front.points.push_back(v);
    v = next.at(v);
  } while (v != start && out.front.points.size() <= next.size());
  if (out.front.points.size() != next.size())
    throw Error(ErrorCode::InvalidMesh, who + ": its border has several loops; an embedded crack has one front");
  out.front.closed = true;
  std::vector<char> used(m.points.size(), 0);
  for (const Triangle& f : m.triangles)
    for (Index p : f) used[p] = 1;
  if (std::find(used.begin(), used.end(), 0) != used.end())
    throw Error(ErrorCode::InvalidMesh, who + ": some points are used by no triangle");
  m.patch.assign(m.triangles.size(), 0);
  out.mesh = std::move(m);
  return out;
}

}  // namespace crackmesh::cracks
