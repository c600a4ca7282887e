// Remeshing a zone of a tet mesh (zone.h): the zone chosen and cleaned, its cavity's
// boundary gathered, refilled by the advancing front, improved alone, and merged back.
#include "crackmesh/volume/zone.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <map>
#include <set>
#include <span>
#include <tuple>

#include "aabb_tree.h"
#include "face_table.h"
#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/intersect.h"
#include "crackmesh/volume/validate.h"

namespace crackmesh::volume {
namespace {

using detail::Aabb;
using geometry::CrackedSurface;
using geometry::Error;
using geometry::ErrorCode;
using geometry::Index;
using geometry::NO_INDEX;
using geometry::Tet;
using geometry::TetMesh;
using geometry::Triangle;
using geometry::Vec3;
using Key = std::array<Index, 3>;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Key sorted_key(const Triangle& t) {
  Key k = t;
  std::sort(k.begin(), k.end());
  return k;
}

Triangle tet_face(const Tet& t, int i) {
  const auto& f = geometry::TET_FACES[i];
  return {t[f[0]], t[f[1]], t[f[2]]};
}

// The tets at each point (compressed rows), and through them the faces of the tets matched
// on demand: only the zone's faces are ever asked for, so a zone remesh touches the rest of
// the mesh only to count and list its tets by point.
class FaceAdjacency {
 public:
  explicit FaceAdjacency(const TetMesh& mesh) : mesh_(mesh), start_(mesh.points.size() + 1, 0) {
    for (const Tet& t : mesh.tets)
      for (Index v : t) ++start_[v + 1];
    for (std::size_t v = 0; v < mesh.points.size(); ++v) start_[v + 1] += start_[v];
    tets_.resize(start_.back());
    std::vector<Index> fill(start_.begin(), start_.end() - 1);
    for (std::size_t t = 0; t < mesh.tets.size(); ++t)
      for (Index v : mesh.tets[t]) tets_[fill[v]++] = static_cast<Index>(t);
  }

  std::span<const Index> tets_at(Index v) const {
    return {tets_.data() + start_[v], static_cast<std::size_t>(start_[v + 1] - start_[v])};
  }

  // The tet face (4 u + j) of a tet other than `not_tet` with the points of t, the one
  // wound like t if there is one, or NO_INDEX.
  Index face(const Triangle& t, Index not_tet = NO_INDEX) const {
    const Index n = static_cast<Index>(mesh_.points.size());
    if (t[0] >= n || t[1] >= n || t[2] >= n) return NO_INDEX;  // a new point: no tet has it yet
    Index other = NO_INDEX;
    for (Index u : tets_at(t[0])) {
      if (u == not_tet) continue;
      const Tet& k = mesh_.tets[u];
      int j = -1, found = 0;
      for (int i = 0; i < 4; ++i) {
        if (k[i] == t[0] || k[i] == t[1] || k[i] == t[2])
          ++found;
        else
          j = i;
      }
      if (found != 3 || j < 0) continue;
      const Triangle f = tet_face(k, j);
      const bool same = (f[0] == t[0] && f[1] == t[1]) || (f[1] == t[0] && f[2] == t[1]) || (f[2] == t[0] && f[0] == t[1]);
      if (same) return 4 * u + j;
      other = 4 * u + j;
    }
    return other;
  }
  // The tet face on the other side of tet face f (4 t + i), or NO_INDEX on the boundary;
  // remembered for both faces (the zone's growth asks for the same faces round after round).
  Index across(Index f) const {
    if (across_.empty()) across_.assign(4 * mesh_.tets.size(), UNKNOWN);
    if (across_[f] != UNKNOWN) return across_[f];
    const Index o = face(tet_face(mesh_.tets[f / 4], f % 4), f / 4);
    across_[f] = o;
    if (o != NO_INDEX) across_[o] = f;
    return o;
  }
  // The tet whose face the boundary triangle t is, or NO_INDEX.
  Index owner(const Triangle& t) const {
    const Index f = face(t);
    return f == NO_INDEX ? NO_INDEX : f / 4;
  }

 private:
  static constexpr Index UNKNOWN = -2;
  const TetMesh& mesh_;
  std::vector<Index> start_, tets_;
  mutable std::vector<Index> across_;
};

Aabb box_of(const std::array<Vec3, 3>& t, double margin) {
  Aabb b = Aabb::of(t[0]);
  b.extend(t[1]);
  b.extend(t[2]);
  const Vec3 m{margin, margin, margin};
  return {b.lo - m, b.hi + m};
}

bool degenerate(const std::array<Vec3, 3>& t) { return t[0] == t[1] || t[1] == t[2] || t[0] == t[2]; }

// Whether the closed tet `p` and the near triangle (or segment) `t` meet.
bool tet_meets(const std::array<Vec3, 4>& p, const std::array<Vec3, 3>& t) {
  for (const Vec3& q : t)
    if (geometry::locate_in_tet(q, p[0], p[1], p[2], p[3]) != geometry::TetLocation::Outside) return true;
  for (const auto& f : geometry::TET_FACES) {
    const Vec3 &a = p[f[0]], &b = p[f[1]], &c = p[f[2]];
    if (degenerate(t)) {
      const Vec3& q = t[0] == t[1] ? t[2] : t[1];
      if (geometry::segment_triangle_intersect(t[0], q, a, b, c)) return true;
    } else if (geometry::triangle_triangle_intersect(a, b, c, t[0], t[1], t[2])) {
      return true;
    }
  }
  return false;
}

// Step 1: the tets within `radius` of the near triangles, or meeting one.
void select_near(const TetMesh& mesh, const std::vector<std::array<Vec3, 3>>& near, double radius,
                 std::vector<char>& zone) {
  std::vector<Aabb> boxes;
  boxes.reserve(near.size());
  for (const auto& t : near) boxes.push_back(box_of(t, radius));
  detail::AabbTree tree;
  tree.assign(boxes);
  const double r2 = radius * radius;
  if (boxes.empty()) return;
  Aabb all = boxes.front();
  for (const Aabb& b : boxes) all = Aabb::merge(all, b);
  for (std::size_t k = 0; k < mesh.tets.size(); ++k) {
    const Tet& t = mesh.tets[k];
    const std::array<Vec3, 4> p = {mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]], mesh.points[t[3]]};
    Aabb box = Aabb::of(p[0]);
    for (int i = 1; i < 4; ++i) box.extend(p[i]);
    if (!box.overlaps(all)) continue;
    tree.query(box, [&](std::int32_t id) {  // (returns whether to go on)
      const auto& n = near[id];
      bool hit = false;
      for (const Vec3& q : p) hit = hit || geometry::squared_distance_to_triangle(q, n[0], n[1], n[2]) < r2;
      hit = hit || tet_meets(p, n);
      if (hit) zone[k] = 1;
      return !hit;
    });
  }
}

// Step 1b: the kept tets next to the zone that are too coarse for a mesh graded from
// `near`, layer by layer.
void take_coarse_neighbours(const TetMesh& mesh, const FaceAdjacency& adj, const std::vector<std::array<Vec3, 3>>& near,
                            const ZoneGrading& g, std::vector<char>& zone) {
  if (near.empty() || !(g.size > 0)) return;
  const double reach = g.reach > 0 ? g.reach : 20.0 * g.size;
  auto distance_to_near = [&](const Vec3& p) {
    double d2 = HUGE_VAL;
    for (const auto& n : near) d2 = std::min(d2, geometry::squared_distance_to_triangle(p, n[0], n[1], n[2]));
    return std::sqrt(d2);
  };
  std::vector<char> judged(mesh.tets.size(), 0);  // kept tets found fine enough stay so
  std::vector<Index> fresh;                        // zone tets whose neighbours are not judged yet
  for (std::size_t t = 0; t < zone.size(); ++t)
    if (zone[t]) fresh.push_back(static_cast<Index>(t));
  while (!fresh.empty()) {
    std::vector<Index> layer;
    for (Index t : fresh)
      for (int i = 0; i < 4; ++i) {
        const Index o = adj.across(4 * t + i);
        if (o == NO_INDEX || zone[o / 4] || judged[o / 4]) continue;
        judged[o / 4] = 1;
        layer.push_back(o / 4);
      }
    fresh.clear();
    for (Index t : layer) {
      const Tet& k = mesh.tets[t];
      Vec3 c{0, 0, 0};
      double edge = 0.0;
      for (Index v : k) c += 0.25 * mesh.points[v];
      for (const auto& e : geometry::TET_EDGES) edge += geometry::distance(mesh.points[k[e[0]]], mesh.points[k[e[1]]]) / 6.0;
      // Coarse when edge > factor (size + grading d), i.e. d below this (most tets are not:
      // the distance is only worked out for those that may be).
      const double coarse_within = std::min(reach, (edge / g.factor - g.size) / std::max(g.grading, 1e-12));
      if (coarse_within > 0 && distance_to_near(c) < coarse_within) {
        zone[t] = 1;
        fresh.push_back(t);
      }
    }
  }
}

// The crack faces' pairs: per upper crack triangle, its lower twin (by the twins of its
// points, the front's own), as boundary triangle indices.
std::vector<std::pair<Index, Index>> crack_face_pairs(const CrackedSurface& cracks) {
  std::map<Key, Index> lower;
  const auto& tris = cracks.surface.triangles;
  for (std::size_t b = 0; b < tris.size(); ++b)
    if (cracks.side[b] < 0) lower[sorted_key(tris[b])] = static_cast<Index>(b);
  std::vector<std::pair<Index, Index>> pairs;
  for (std::size_t b = 0; b < tris.size(); ++b) {
    if (cracks.side[b] <= 0) continue;
    Triangle t = tris[b];
    for (Index& v : t)
      if (cracks.twin[v] != NO_INDEX) v = cracks.twin[v];
    const auto it = lower.find(sorted_key(t));
    if (it != lower.end()) pairs.push_back({static_cast<Index>(b), it->second});
  }
  return pairs;
}

// The zone's boundary faces (as 4 t + i): faces of zone tets whose other side is not in it.
std::vector<Index> zone_faces(const std::vector<char>& zone, const FaceAdjacency& adj) {
  std::vector<Index> faces;
  for (std::size_t t = 0; t < zone.size(); ++t) {
    if (!zone[t]) continue;
    for (int i = 0; i < 4; ++i) {
      const Index f = static_cast<Index>(4 * t + i), o = adj.across(f);
      if (o == NO_INDEX || !zone[o / 4]) faces.push_back(f);
    }
  }
  return faces;
}

// Where the zone's boundary is not a 2-manifold: edges with other than two of its faces,
// and points (off such edges) whose faces form more than one fan.
struct NonManifold {
  std::vector<std::pair<Index, Index>> edges;
  std::vector<Index> points;
  bool empty() const { return edges.empty() && points.empty(); }
};
NonManifold non_manifold(const TetMesh& mesh, const std::vector<Index>& faces) {
  std::map<std::pair<Index, Index>, int> edge_count;
  std::map<Index, std::vector<std::pair<Index, Index>>> fan;  // point -> the edges opposite it
  for (Index f : faces) {
    const Triangle t = tet_face(mesh.tets[f / 4], f % 4);
    for (int i = 0; i < 3; ++i) {
      const Index a = t[i], b = t[(i + 1) % 3];
      ++edge_count[{std::min(a, b), std::max(a, b)}];
      fan[t[(i + 2) % 3]].push_back({a, b});
    }
  }
  NonManifold out;
  std::set<Index> bad;
  for (const auto& [e, n] : edge_count)
    if (n != 2) {
      out.edges.push_back(e);
      bad.insert(e.first), bad.insert(e.second);
    }
  for (const auto& [v, edges] : fan) {
    if (bad.count(v)) continue;
    // The fan is one cycle when walking from an edge's end to the edge that starts there
    // comes back after visiting them all.
    std::map<Index, Index> next;
    for (const auto& [a, b] : edges) next[a] = b;
    std::size_t steps = 0;
    Index at = edges.front().first;
    do {
      const auto it = next.find(at);
      if (it == next.end()) break;
      at = it->second;
      ++steps;
    } while (at != edges.front().first && steps <= edges.size());
    if (steps != edges.size() || next.size() != edges.size()) out.points.push_back(v);
  }
  return out;
}

// Step 2: grows the zone until it splits no crack face from its twin and its boundary is
// a 2-manifold: the tets around a bad edge join it (two wedges of the zone meeting at the
// edge, as the twins of crack faces on one side bring in on the other, become one), and
// the tets at a bad point. Taking every tet at both ends of a bad edge instead made the
// zone creep along a crack near a surface crack's mouth, ring by ring (28 % more tets).
void grow_to_clean_cavity(const TetMesh& mesh, const CrackedSurface& cracks, const FaceAdjacency& adj,
                          std::vector<char>& zone) {
  std::vector<std::pair<Index, Index>> owners;  // of each crack face pair's two faces
  for (const auto& [up, low] : crack_face_pairs(cracks)) {
    const Index a = adj.owner(cracks.surface.triangles[up]), b = adj.owner(cracks.surface.triangles[low]);
    if (a != NO_INDEX && b != NO_INDEX) owners.push_back({a, b});
  }
  for (bool changed = true; changed;) {
    changed = false;
    for (const auto& [a, b] : owners) {
      if (zone[a] == zone[b]) continue;
      zone[a] = zone[b] = 1;
      changed = true;
    }
    const NonManifold bad = non_manifold(mesh, zone_faces(zone, adj));
    auto take_all_at = [&](Index v) {
      for (Index t : adj.tets_at(v))
        if (!zone[t]) zone[t] = 1, changed = true;
    };
    for (const auto& [a, b] : bad.edges) {
      bool took = false;
      for (Index t : adj.tets_at(a)) {
        const Tet& k = mesh.tets[t];
        if (!zone[t] && std::find(k.begin(), k.end(), b) != k.end()) zone[t] = 1, took = changed = true;
      }
      if (!took) take_all_at(a), take_all_at(b);  // every tet around it is in already: grow past its ends
    }
    for (Index v : bad.points) take_all_at(v);
  }
}

}  // namespace

geometry::CrackedSurface crack_state(const TetMesh& mesh) {
  CrackedSurface c;
  c.surface.points = mesh.points;
  c.surface.triangles = mesh.boundary;
  c.surface.patch = mesh.boundary_patch;
  c.surface.patch_names = mesh.patch_names;
  const std::size_t np = mesh.points.size(), nt = mesh.boundary.size();
  c.twin.assign(np, NO_INDEX);
  c.point_side.assign(np, 0);
  c.side.assign(nt, 0);
  c.crack.assign(nt, NO_INDEX);
  const std::string suffix = "_front";
  for (const geometry::PolyLine& line : mesh.lines) {
    if (line.name.size() <= suffix.size() || line.name.compare(line.name.size() - suffix.size(), suffix.size(), suffix))
      continue;
    const std::string crack = line.name.substr(0, line.name.size() - suffix.size());
    Index upper = NO_INDEX, lower = NO_INDEX;
    for (const auto& [id, patch] : mesh.patch_names) {
      if (patch == crack + "_upper") upper = id;
      if (patch == crack + "_lower") lower = id;
    }
    if (upper == NO_INDEX || lower == NO_INDEX) continue;
    // Upper points off the front and the lower points at the same place.
    std::map<std::tuple<double, double, double>, Index> lower_at;
    std::set<Index> upper_points;
    const std::set<Index> front(line.points.begin(), line.points.end());
    for (std::size_t b = 0; b < nt; ++b)
      for (Index v : mesh.boundary[b]) {
        if (front.count(v)) continue;
        const Vec3& p = mesh.points[v];
        if (mesh.boundary_patch[b] == lower) lower_at[{p.x, p.y, p.z}] = v;
        if (mesh.boundary_patch[b] == upper) upper_points.insert(v);
      }
    std::size_t pairs = 0;
    for (Index v : upper_points) {
      const Vec3& p = mesh.points[v];
      const auto it = lower_at.find({p.x, p.y, p.z});
      if (it == lower_at.end() || it->second == v) continue;
      c.twin[v] = it->second;
      c.twin[it->second] = v;
      c.point_side[v] = 1;
      c.point_side[it->second] = -1;
      ++pairs;
    }
    if (pairs == 0) continue;  // glued: its faces share their points
    const Index k = static_cast<Index>(c.crack_names.size());
    for (std::size_t b = 0; b < nt; ++b)
      if (mesh.boundary_patch[b] == upper || mesh.boundary_patch[b] == lower) {
        c.side[b] = mesh.boundary_patch[b] == upper ? 1 : -1;
        c.crack[b] = k;
      }
    c.crack_names.push_back(crack);
    c.fronts.push_back({line.points, line.closed});
  }
  return c;
}

std::vector<char> zone_tets(const TetMesh& mesh, const CrackedSurface& cracks,
                            const std::vector<std::array<Vec3, 3>>& near, double radius, const ZoneGrading* grading) {
  std::vector<char> zone(mesh.tets.size(), 0);
  select_near(mesh, near, radius, zone);
  const FaceAdjacency adj(mesh);
  if (grading) take_coarse_neighbours(mesh, adj, near, *grading, zone);
  grow_to_clean_cavity(mesh, cracks, adj, zone);
  return zone;
}

std::vector<char> widen_zone(const TetMesh& mesh, const CrackedSurface& cracks, const std::vector<char>& zone) {
  std::vector<char> wider = zone;
  std::vector<char> at_zone(mesh.points.size(), 0);
  for (std::size_t t = 0; t < zone.size(); ++t)
    if (zone[t])
      for (Index v : mesh.tets[t]) at_zone[v] = 1;
  for (std::size_t t = 0; t < mesh.tets.size(); ++t)
    for (Index v : mesh.tets[t])
      if (at_zone[v]) wider[t] = 1;
  const FaceAdjacency adj(mesh);
  grow_to_clean_cavity(mesh, cracks, adj, wider);
  return wider;
}

namespace {

// The cavity: its boundary as a cracked surface on local ids, and what it came from.
struct Cavity {
  CrackedSurface surface;
  std::vector<Index> global;       // local point -> id in the new boundary's numbering
  std::vector<Index> wall_region;  // per local triangle: the region of the deleted tet behind it, or NO_INDEX
};

// Step 3: the cavity's boundary: the deleted tets' faces against kept tets, and the new
// boundary's triangles that no kept tet has as a face.
Cavity gather_cavity(const TetMesh& mesh, const std::vector<char>& zone, const CrackedSurface& boundary,
                     const FaceAdjacency& adj) {
  auto kept_face = [&](const Triangle& t) {
    const Index f = adj.face(t);
    return f != NO_INDEX && !zone[f / 4];
  };

  // The kept tets' outer faces must all be in the new boundary.
  detail::FaceTable new_boundary(boundary.surface.triangles.size());
  for (std::size_t b = 0; b < boundary.surface.triangles.size(); ++b) {
    const Triangle& t = boundary.surface.triangles[b];
    new_boundary.insert(detail::key_of(t[0], t[1], t[2]), static_cast<Index>(b));
  }
  for (const Triangle& t : mesh.boundary) {
    const Index o = adj.owner(t);
    if (o == NO_INDEX || zone[o]) continue;
    if (new_boundary.find(detail::key_of(t[0], t[1], t[2])) == detail::FaceTable::NONE &&
        new_boundary.find(detail::key_of(t[0], t[2], t[1])) == detail::FaceTable::NONE)
      throw Error(ErrorCode::InvalidArgument, "zone remesh: the new boundary drops the face (" + std::to_string(t[0]) +
                                                  ", " + std::to_string(t[1]) + ", " + std::to_string(t[2]) +
                                                  ") of a kept tet");
  }

  std::vector<Triangle> tris;
  std::vector<Index> patch, region;
  std::vector<std::int8_t> side;
  std::vector<Index> crack;
  const Index wall_patch = 0;
  for (Index f : zone_faces(zone, adj)) {
    const Index o = adj.across(f);
    if (o == NO_INDEX) continue;
    tris.push_back(tet_face(mesh.tets[f / 4], f % 4));
    patch.push_back(wall_patch);
    region.push_back(mesh.region.empty() ? 0 : mesh.region[f / 4]);
    side.push_back(0);
    crack.push_back(NO_INDEX);
  }
  for (std::size_t b = 0; b < boundary.surface.triangles.size(); ++b) {
    const Triangle& t = boundary.surface.triangles[b];
    if (kept_face(t)) continue;
    tris.push_back(t);
    patch.push_back(boundary.surface.patch[b]);
    const Index owner = adj.owner(t);  // a face of a deleted tet, or a new one
    region.push_back(owner != NO_INDEX && !mesh.region.empty() ? mesh.region[owner] : NO_INDEX);
    side.push_back(boundary.side[b]);
    crack.push_back(boundary.crack[b]);
  }

  Cavity cav;
  std::vector<Index> local(boundary.surface.points.size(), NO_INDEX);
  for (const Triangle& t : tris)
    for (Index v : t) local[v] = 0;
  for (std::size_t v = 0; v < local.size(); ++v)
    if (local[v] == 0) {
      local[v] = static_cast<Index>(cav.global.size());
      cav.global.push_back(static_cast<Index>(v));
    }
  CrackedSurface& c = cav.surface;
  for (Index g : cav.global) c.surface.points.push_back(boundary.surface.points[g]);
  for (Triangle t : tris) {
    for (Index& v : t) v = local[v];
    c.surface.triangles.push_back(t);
  }
  c.surface.patch = patch;
  c.side = side;
  c.crack = crack;
  c.crack_names = boundary.crack_names;
  c.twin.assign(cav.global.size(), NO_INDEX);
  c.point_side.assign(cav.global.size(), 0);
  for (std::size_t v = 0; v < cav.global.size(); ++v) {
    const Index g = cav.global[v], w = boundary.twin[g];
    if (w == NO_INDEX || local[w] == NO_INDEX) continue;  // its other side is not in the cavity
    c.twin[v] = local[w];
    c.point_side[v] = boundary.point_side[g];
  }
  for (const geometry::CrackFront& f : boundary.fronts) {
    geometry::CrackFront lf{{}, f.closed};
    for (Index v : f.points)
      if (local[v] != NO_INDEX) lf.points.push_back(local[v]);
    c.fronts.push_back(lf);
  }
  cav.wall_region = region;
  return cav;
}

// The region of each tet of the refill: that of the deleted tets behind the faces of its
// connected part.
std::vector<Index> refill_regions(const TetMesh& fill, const Cavity& cav) {
  std::map<Key, Index> region_of_face;
  for (std::size_t b = 0; b < cav.surface.surface.triangles.size(); ++b)
    if (cav.wall_region[b] != NO_INDEX) region_of_face[sorted_key(cav.surface.surface.triangles[b])] = cav.wall_region[b];
  const Index parts = fill.region.empty() ? 0 : *std::max_element(fill.region.begin(), fill.region.end()) + 1;
  std::vector<Index> of_part(static_cast<std::size_t>(parts), NO_INDEX);
  for (std::size_t t = 0; t < fill.tets.size(); ++t) {
    Index& r = of_part[fill.region[t]];
    if (r != NO_INDEX) continue;
    for (int i = 0; i < 4 && r == NO_INDEX; ++i) {
      const auto it = region_of_face.find(sorted_key(tet_face(fill.tets[t], i)));
      if (it != region_of_face.end()) r = it->second;
    }
  }
  std::vector<Index> region(fill.tets.size());
  for (std::size_t t = 0; t < fill.tets.size(); ++t) region[t] = std::max<Index>(0, of_part[fill.region[t]]);
  return region;
}

// The crack data of `boundary` on the merged mesh's points.
CrackedSurface renumbered_cracks(const TetMesh& m, const CrackedSurface& boundary, const std::vector<Index>& renumbered) {
  CrackedSurface c;
  c.surface.points = m.points;
  c.surface.triangles = m.boundary;
  c.surface.patch = m.boundary_patch;
  c.surface.patch_names = m.patch_names;
  c.twin.assign(m.points.size(), NO_INDEX);
  c.point_side.assign(m.points.size(), 0);
  for (std::size_t g = 0; g < renumbered.size(); ++g) {
    const Index v = renumbered[g];
    if (v == NO_INDEX) continue;
    c.point_side[v] = boundary.point_side[g];
    if (boundary.twin[g] != NO_INDEX) c.twin[v] = renumbered[boundary.twin[g]];
  }
  c.side = boundary.side;
  c.crack = boundary.crack;
  c.crack_names = boundary.crack_names;
  for (const geometry::CrackFront& f : boundary.fronts) {
    geometry::CrackFront nf{{}, f.closed};
    for (Index v : f.points) nf.points.push_back(renumbered[v]);
    c.fronts.push_back(std::move(nf));
  }
  return c;
}

// Step 5: the kept tets and the refill in one mesh on the new boundary, points no tet uses
// dropped.
ZoneRemesh merge(const TetMesh& mesh, const std::vector<char>& zone, const CrackedSurface& boundary,
                 const Cavity& cav, const TetMesh& fill) {
  std::vector<Vec3> points = boundary.surface.points;
  std::vector<Index> to_global(fill.points.size());
  for (std::size_t v = 0; v < fill.points.size(); ++v) {
    if (v < cav.global.size()) {
      to_global[v] = cav.global[v];
    } else {
      to_global[v] = static_cast<Index>(points.size());
      points.push_back(fill.points[v]);
    }
  }
  std::vector<Tet> tets;
  std::vector<Index> region;
  for (std::size_t t = 0; t < mesh.tets.size(); ++t)
    if (!zone[t]) {
      tets.push_back(mesh.tets[t]);
      region.push_back(mesh.region.empty() ? 0 : mesh.region[t]);
    }
  const std::vector<Index> fill_region = refill_regions(fill, cav);
  for (std::size_t t = 0; t < fill.tets.size(); ++t) {
    Tet k = fill.tets[t];
    for (Index& v : k) v = to_global[v];
    tets.push_back(k);
    region.push_back(fill_region[t]);
  }

  ZoneRemesh out;
  std::vector<Index> renumber(points.size(), NO_INDEX);
  for (const Tet& t : tets)
    for (Index v : t) renumber[v] = 0;
  for (const Triangle& t : boundary.surface.triangles)
    for (Index v : t) renumber[v] = 0;
  TetMesh& m = out.mesh;
  for (std::size_t v = 0; v < points.size(); ++v) {
    if (renumber[v] == NO_INDEX) continue;
    renumber[v] = static_cast<Index>(m.points.size());
    m.points.push_back(points[v]);
    out.previous.push_back(v < mesh.points.size() ? static_cast<Index>(v) : NO_INDEX);
  }
  for (Tet& t : tets)
    for (Index& v : t) v = renumber[v];
  m.tets = std::move(tets);
  m.region = std::move(region);
  for (Triangle t : boundary.surface.triangles) {
    for (Index& v : t) v = renumber[v];
    m.boundary.push_back(t);
  }
  m.boundary_patch = boundary.surface.patch;
  m.patch_names = boundary.surface.patch_names;
  m.region_names = mesh.region_names;
  for (std::size_t k = 0; k < boundary.fronts.size(); ++k) {
    geometry::PolyLine line{boundary.crack_names[k] + "_front", {}, boundary.fronts[k].closed};
    for (Index v : boundary.fronts[k].points) line.points.push_back(renumber[v]);
    m.lines.push_back(std::move(line));
  }
  out.renumbered.assign(renumber.begin(), renumber.begin() + static_cast<std::ptrdiff_t>(boundary.surface.points.size()));
  out.cracks = renumbered_cracks(m, boundary, out.renumbered);
  return out;
}

// The size the fronts ask for at a point: min over fronts of (mean edge + grading x distance).
struct FrontSizes {
  struct Front {
    std::vector<Vec3> points;
    bool closed = true;
    double size = 0.0;
  };
  std::vector<Front> fronts;
  double grading = 0.3;

  FrontSizes(const CrackedSurface& b, double g) : grading(g) {
    for (const geometry::CrackFront& f : b.fronts) {
      if (f.points.size() < 2) continue;
      Front fr;
      fr.closed = f.closed;
      for (Index v : f.points) fr.points.push_back(b.surface.points[v]);
      const std::size_t n = fr.points.size(), segs = f.closed ? n : n - 1;
      for (std::size_t i = 0; i < segs; ++i) fr.size += geometry::distance(fr.points[i], fr.points[(i + 1) % n]);
      fr.size /= static_cast<double>(segs);
      fronts.push_back(std::move(fr));
    }
  }
  double operator()(const Vec3& p) const {
    double h = HUGE_VAL;
    for (const Front& f : fronts) {
      const std::size_t n = f.points.size(), segs = f.closed ? n : n - 1;
      double d2 = HUGE_VAL;
      for (std::size_t i = 0; i < segs; ++i) {
        const Vec3 &a = f.points[i], &b = f.points[(i + 1) % n];
        d2 = std::min(d2, geometry::squared_distance(p, a + geometry::closest_on_segment(p, a, b) * (b - a)));
      }
      h = std::min(h, f.size + grading * std::sqrt(d2));
    }
    return h;
  }
};

}  // namespace

ZoneRemesh remesh_zone(const TetMesh& mesh, const std::vector<char>& zone, const CrackedSurface& boundary,
                       const ZoneParams& params) {
  if (zone.size() != mesh.tets.size())
    throw Error(ErrorCode::InvalidArgument, "zone remesh: the zone needs one flag per tet");
  if (std::none_of(zone.begin(), zone.end(), [](char z) { return z != 0; }))
    throw Error(ErrorCode::InvalidArgument, "zone remesh: the zone is empty");
  const std::size_t np = boundary.surface.points.size(), nt = boundary.surface.triangles.size();
  if (boundary.twin.size() != np || boundary.point_side.size() != np || boundary.side.size() != nt ||
      boundary.crack.size() != nt || boundary.surface.patch.size() != nt)
    throw Error(ErrorCode::InvalidArgument,
                "zone remesh: the new boundary's crack data need twin and point_side per point, side, crack and "
                "patch per triangle");
  if (boundary.surface.points.size() < mesh.points.size() ||
      !std::equal(mesh.points.begin(), mesh.points.end(), boundary.surface.points.begin()))
    throw Error(ErrorCode::InvalidArgument,
                "zone remesh: the new boundary's points must start with the mesh's points, unchanged");

  ZoneStats st;
  auto start = std::chrono::steady_clock::now();
  const FaceAdjacency adj(mesh);
  const Cavity cav = gather_cavity(mesh, zone, boundary, adj);
  st.seconds_cavity = seconds_since(start);

  st.zone_tets = std::count(zone.begin(), zone.end(), 1);
  st.kept_tets = static_cast<std::int64_t>(mesh.tets.size()) - st.zone_tets;
  st.cavity_triangles = cav.surface.surface.nb_triangles();

  start = std::chrono::steady_clock::now();
  TetMesh fill;
  try {
    MesherParams mp = params.mesher;
    if (params.front_grading > 0 && !boundary.fronts.empty()) {
      auto sizes = std::make_shared<FrontSizes>(boundary, params.front_grading);
      const auto given = mp.size_function;
      mp.size_function = [sizes, given](const Vec3& p) { return std::min((*sizes)(p), given ? given(p) : HUGE_VAL); };
    }
    fill = generate(cav.surface, mp, &st.mesher);
  } catch (const Error& e) {
    throw Error(e.code(), std::string("zone remesh: the cavity of ") + std::to_string(st.zone_tets) +
                              " tets could not be refilled: " + e.what());
  }
  st.seconds_refill = seconds_since(start);

  start = std::chrono::steady_clock::now();
  if (params.improve) {
    ImproveParams ip = params.improver;
    ip.point_side = cav.surface.point_side;
    improve(fill, ip, &st.improver);
  }
  st.seconds_improve = seconds_since(start);
  st.quality = geometry::quality_stats(fill);
  st.new_tets = fill.nb_tets();

  start = std::chrono::steady_clock::now();
  ZoneRemesh out = merge(mesh, zone, boundary, cav, fill);
  st.seconds_merge = seconds_since(start);
  start = std::chrono::steady_clock::now();
  const ValidationReport report = validate(out.mesh, out.cracks);
  st.seconds_validate = seconds_since(start);
  if (!report.ok())
    throw Error(ErrorCode::MeshingFailed, "zone remesh: the remeshed mesh fails validation:\n" + report.describe());
  out.stats = st;
  return out;
}

}  // namespace crackmesh::volume
