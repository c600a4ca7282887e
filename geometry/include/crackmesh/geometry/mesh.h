// crackmesh::geometry — the mesh data passed between stages.
//
// Flat index arrays, no pointer graphs (DESIGN.md, "Data"). Point ids are indices into
// `points`. Coincident points are never merged implicitly: two ids at one position are
// two distinct points (crack twins depend on it).
//
// Local numbering of a tetrahedron (a, b, c, d), positive orientation meaning
// orient3d(a, b, c, d) > 0, i.e. d lies on the side the right-hand normal of (a, b, c)
// points to:
//
//                d
//               /|\            face i is opposite vertex i, wound so that its
//              / | \           right-hand normal points out of the tet:
//             /  |  \            face 0 = (b, c, d)   face 1 = (a, d, c)
//            a---|---c           face 2 = (a, b, d)   face 3 = (a, c, b)
//             \  |  /
//              \ | /           edges: (a,b) (a,c) (a,d) (b,c) (b,d) (c,d)
//                b
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "crackmesh/geometry/vec3.h"

namespace crackmesh::geometry {

using Index = std::int32_t;
inline constexpr Index NO_INDEX = -1;

using Triangle = std::array<Index, 3>;
using Tet = std::array<Index, 4>;

// Outward-wound faces of a positively oriented tet, face i opposite vertex i.
inline constexpr std::array<std::array<int, 3>, 4> TET_FACES = {{{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}}};
// The six edges of a tet as local vertex pairs.
inline constexpr std::array<std::array<int, 2>, 6> TET_EDGES = {{{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}};
// The edge points of a 10-node tet as VTK (quadratic tetra) and Abaqus (C3D10) order them,
// on edges 0-1, 1-2, 2-0, 0-3, 1-3, 2-3: indices into TET_EDGES (and TetMesh::edge_points).
inline constexpr std::array<int, 6> TET10_EDGE_ORDER = {0, 3, 1, 2, 4, 5};

// A closed (or, for crack surfaces, open) triangulated surface.
//   points     n by 3 coordinates
//   triangles  m by 3 point ids, counter-clockwise seen from outside the solid
//              (right-hand normal out of the material)
//   patch      m ids >= 0: the CAD face id, or a crack side id
//   patch_names optional names for patch ids (written as physical group / set names)
struct SurfaceMesh {
  std::vector<Vec3> points;
  std::vector<Triangle> triangles;
  std::vector<Index> patch;
  std::map<Index, std::string> patch_names;

  Index nb_points() const { return static_cast<Index>(points.size()); }
  Index nb_triangles() const { return static_cast<Index>(triangles.size()); }
};

// A named polyline through mesh points (a crack front): its points in order, closed when
// the last joins the first.
struct PolyLine {
  std::string name;
  std::vector<Index> points;
  bool closed = false;
  bool operator==(const PolyLine&) const = default;
};

// A tetrahedral mesh with the boundary triangles it conforms to.
//   points         n by 3 coordinates
//   tets           k by 4 point ids, positive orientation (see the diagram above)
//   region         k ids >= 0, one per tet (one per solid / shell)
//   boundary       m by 3 point ids, outward wound, the input surface's triangles
//   boundary_patch m patch ids >= 0
//   patch_names, region_names  optional names, used for physical groups and sets
//   lines          optional named polylines (crack fronts): curves with line elements in
//                  .msh, ordered node sets in .inp; .vtu and .mesh do not carry them
//   edge_points    quadratic meshes only (empty for linear ones): per tet, the point on
//                  each of its edges, in TET_EDGES order (10-node tets)
//   boundary_edge_points  with edge_points: per boundary triangle (a, b, c), the points
//                  on (a, b), (b, c), (c, a) (6-node triangles); the same points as the tets'
struct TetMesh {
  std::vector<Vec3> points;
  std::vector<Tet> tets;
  std::vector<Index> region;
  std::vector<Triangle> boundary;
  std::vector<Index> boundary_patch;
  std::map<Index, std::string> patch_names;
  std::map<Index, std::string> region_names;
  std::vector<PolyLine> lines;
  std::vector<std::array<Index, 6>> edge_points;
  std::vector<std::array<Index, 3>> boundary_edge_points;

  Index nb_points() const { return static_cast<Index>(points.size()); }
  Index nb_tets() const { return static_cast<Index>(tets.size()); }
  bool quadratic() const { return !edge_points.empty(); }
  Index nb_boundary_triangles() const { return static_cast<Index>(boundary.size()); }
};

// A closed boundary with cracks in it (DESIGN.md, "Data"). Each crack face appears twice
// in `surface`: its upper side (the side its normal points to) with the original points,
// wound with the normal into the crack (out of the material above it), and its lower side
// with the twins, wound the other way; points on the crack front are shared by both sides.
// As a whole, `surface` is a closed, manifold, outward surface whose crack parts enclose
// no volume.
//   twin        per point: the coincident point on the other side of its crack, or NO_INDEX
//   point_side  per point: +1 on an upper crack face (off the front), -1 on a lower one, 0 else
//   side        per triangle: +1 upper crack face, -1 lower crack face, 0 the body
//   crack       per triangle: the crack's index in crack_names, NO_INDEX for the body
//   fronts      per crack: its front, an ordered polyline (closed for an embedded crack)
struct CrackFront {
  std::vector<Index> points;
  bool closed = true;
};
struct CrackedSurface {
  SurfaceMesh surface;
  std::vector<Index> twin;
  std::vector<std::int8_t> point_side;
  std::vector<std::int8_t> side;
  std::vector<Index> crack;
  std::vector<std::string> crack_names;
  std::vector<CrackFront> fronts;

  bool has_cracks() const { return !crack_names.empty(); }
};

// A triangle's ids in ascending order, and whether (a, b, c) is an odd permutation of
// that order (wound the other way).
struct SortedIds {
  Index a, b, c;
  bool odd;
};
inline SortedIds sort_ids(Index a, Index b, Index c) {
  bool odd = false;
  if (a > b) std::swap(a, b), odd = !odd;
  if (b > c) std::swap(b, c), odd = !odd;
  if (a > b) std::swap(a, b), odd = !odd;
  return {a, b, c, odd};
}

// A key for the undirected edge (a, b): the same for (b, a).
inline std::uint64_t edge_key(Index a, Index b) {
  if (a > b) std::swap(a, b);
  return static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32 | static_cast<std::uint32_t>(b);
}

// Bounding box of a point set.
Box3 bounding_box(const std::vector<Vec3>& points);

// Removes the triangles t with erase[t] != 0 (and their patch entries); the others keep
// their order.
void erase_triangles(SurfaceMesh& mesh, const std::vector<char>& erase);

// Removes the points no triangle uses; the others keep their order, and the triangles
// refer to their new ids.
void drop_unused_points(SurfaceMesh& mesh);

// Name of a patch or region: the stored name, else "<prefix>_<id>".
std::string patch_name(const std::map<Index, std::string>& names, Index id, const char* prefix);

}  // namespace crackmesh::geometry
