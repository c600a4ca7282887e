// Private: the state of one advancing-front run and its operations.
//
// The front is the surface between the meshed and the unmeshed region. Each front face
// is wound so that the unmeshed side is positive: orient3d(v0, v1, v2, p) > 0 for p in
// front of it, so a tet (v0, v1, v2, p) on it is positively oriented. Original boundary
// triangles, wound outward (normal out of the material), enter the front reversed.
//
// Records (DESIGN.md, "The advancing front in practice"):
//   FrontFace   three ids, area, the tet behind it (NO_INDEX for an original boundary
//               face) and its local face there, phase, alive and waiting flags,
//               a stamp for lazy heap deletion;
//   points      coordinates; the candidates for a base face are the vertices of the live
//               front faces near it, so a point that left the front is never one again;
//   tets        four ids, four neighbours across faces 0..3 (face i opposite vertex i,
//               NO_INDEX for none), alive flag (back-tracking deletes tets).
// The heap holds (phase, area, face) with lazy deletion; an AABB tree finds the faces
// near a candidate, and the front points near it are the vertices of those faces. The
// faces a new tet closes are among those its validity test looked at, which records them.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "aabb_tree.h"
#include "dary_heap.h"
#include "crackmesh/geometry/mesh.h"
#include "crackmesh/volume/mesher.h"
#include "crackmesh/volume/size_field.h"
#include "face_table.h"
#include "huge_pages.h"

namespace crackmesh::volume::detail {

using geometry::Index;
using geometry::NO_INDEX;
using geometry::Tet;
using geometry::Triangle;
using geometry::Vec3;

enum Phase : std::int8_t { GEOMETRY = 0, TOPOLOGY = 1 };

struct FrontFace {
  Index v[3];
  Index behind_tet = NO_INDEX;
  std::int8_t behind_local = -1;
  std::int8_t phase = GEOMETRY;
  bool alive = false;
  bool waiting = false;  // failed in the topology phase: not retried until the front near it changes
  std::uint32_t stamp = 0;
  double area = 0.0;
};

// Heap order: phase, then area (smallest first, paper 2.2.1) by factors of two, then a
// Morton code of the centroid, so that faces of one size class are taken in a spatially
// coherent sweep (what the front touches next is what it touched last: warm caches), then
// the face id. Two words compared in turn: `key` holds the phase (4 bits, biased), the
// binary exponent of the area (12 bits, biased; a zero area below all) and the top 48 bits
// of the 63-bit Morton code, `tail` the face and its stamp. (The Morton code's last 15
// bits, cells of 2^-16 of the bounding box, far below any element, are left out: the
// corpus meshes are the same without them, and cube_void_l's without the last 36. Sixteen
// bytes an entry, not 24: a heap node's four children take 64 bytes, and graded_l's peak
// memory is 2.6 MB less. The first word nearly always decides, so the heap's
// choices compile to few branches.)
struct HeapEntry {
  std::uint64_t key;
  std::uint64_t tail;

  static HeapEntry make(int phase, int area_class, std::uint64_t morton, Index face, std::uint32_t stamp) {
    const auto p = static_cast<std::uint64_t>(std::clamp(phase + 8, 0, 15));
    const auto a = static_cast<std::uint64_t>(std::clamp(area_class + 2048, 0, 4095));
    return {p << 60 | a << 48 | morton >> 15, std::uint64_t{static_cast<std::uint32_t>(face)} << 32 | stamp};
  }
  Index face() const { return static_cast<Index>(tail >> 32); }
  std::uint32_t stamp() const { return static_cast<std::uint32_t>(tail); }
  // The heap is a max-heap: "less" means "later".
  // (As one 128-bit comparison: a subtraction with borrow, no branch.)
  bool operator<(const HeapEntry& o) const {
    __extension__ using Wide = unsigned __int128;
    return (Wide{key} << 64 | tail) > (Wide{o.key} << 64 | o.tail);
  }
};

class FrontMesher {
 public:
  // `cracks` (may be null) gives the twins and sides of `boundary`'s crack points.
  // `boundary_tree` holds the boxes of boundary's triangles (object t: triangle t), as
  // the boundary check builds it, or nothing (then the front builds it).
  FrontMesher(const geometry::SurfaceMesh& boundary, const geometry::CrackedSurface* cracks, const SizeField& size,
              const MesherParams& params, MesherStats& stats, AabbTree&& boundary_tree = AabbTree());
  void run();
  geometry::TetMesh result(const geometry::SurfaceMesh& boundary) const;

 private:
  // ---- Front records (front_mesher.cpp) ----
  Index add_face(Index a, Index b, Index c, Index behind_tet, int behind_local);
  // add_face() but for the tree, which the constructor fills at once.
  Index new_face(Index a, Index b, Index c, Index behind_tet, int behind_local);
  void remove_face(Index f);
  // The live front face (a, b, c), with that winding, or NO_INDEX: a tree query around it.
  Index find_face(Index a, Index b, Index c) const;
  void push(Index f);
  void push(Index f, std::int8_t priority);  // with an explicit phase key (back-tracking: < 0)
  std::uint64_t morton_of(const Vec3& p) const;
  Index add_point(const Vec3& p);
  Index make_tet(Index base, Index p);
  void delete_tet(Index t);
  double tet_volume(const Tet& k) const;
  Aabb face_box(Index f) const;

  // ---- Validity of a candidate tet on a base face (front_mesher.cpp) ----
  // gather() collects the live front faces and points whose boxes meet `box` (with
  // their boxes); is_valid_tet then tests a candidate against them alone, so `box` must
  // contain every candidate tet tried before the next gather().
  void gather(const Aabb& box);
  bool is_valid_tet(Index base, Index p) const;
  // After gather() around `base`: the front face across each of base's edges, in
  // edge_guard_, when it is the only other face on that edge, is wound the other way along
  // it, and bends toward the base's open side (its third point strictly in front of the
  // base); NO_INDEX elsewhere. The open space at such an edge is the wedge between the two
  // faces, so a point strictly behind the guard makes a tet that holds part of it, which
  // is_valid_tet would refuse: behind_guard() refuses it with one orient3d per edge.
  void find_edge_guards(Index base);
  bool behind_guard(Index q) const;
  // The near faces (indices into near_faces_) whose boxes meet `box`, written to the
  // front of `out` (which grows as needed) without a branch per face; returns the count.
  std::size_t near_faces_meeting(const BoxF& box, std::vector<std::int32_t>& out) const;
  // Cracks: a tet may not have points of both sides, and it must lie on the material side
  // of the crack faces around each of its crack points (the paper's side test, exact).
  bool on_crack_sides(const Index (&tv)[4]) const;
  bool on_material_side(Index v, Index w) const;
  // The id that stands for a point and its twin (the smaller), for the tests that decide
  // what two simplices share: coincident crack points share their position.
  Index canon(Index v) const { return v < static_cast<Index>(canon_.size()) ? canon_[v] : v; }
  Triangle canon(const Triangle& t) const { return {canon(t[0]), canon(t[1]), canon(t[2])}; }
  int side(Index v) const { return v < static_cast<Index>(point_side_.size()) ? point_side_[v] : 0; }
  bool on_crack(Index v) const { return v < static_cast<Index>(on_crack_.size()) && on_crack_[v]; }
  void wake_gathered();

  // ---- Phases (advancing_front.cpp) ----
  bool try_geometry(Index f);
  bool try_topology(Index f);
  bool try_candidates(Index f, std::span<const std::pair<double, Index>> ranked, std::size_t max_tries);
  // The tet on base face f with apex p when it is valid (then made): true.
  bool try_point(Index f, Index p);

  // ---- Back-tracking with face deletion (backtracking.cpp) ----
  void backtrack(Index f);
  // The front faces edge-connected to the one nearest `centre` (within `reach`); false when
  // there are none or more than a star fill takes.
  bool front_component(const Vec3& centre, double reach, std::vector<Index>& component);
  bool fill_star(const std::vector<Index>& component, std::vector<Index>& hiding);
  [[noreturn]] void fail(Index f, const std::string& why) const;

  const SizeField& size_;
  const MesherParams& params_;
  MesherStats& stats_;
  Index nb_input_points_;

  BigVector<Vec3> points_;

  // Cracks (empty without): canonical ids and sides of the input points, and for each
  // crack point the input crack triangles on its side around it (CSR).
  bool has_cracks_ = false;
  std::vector<Index> canon_;
  std::vector<std::int8_t> point_side_;
  std::vector<char> on_crack_;  // input points on a crack face (front points included)
  std::vector<Index> crack_adjacency_start_;
  std::vector<Triangle> crack_adjacency_;

  BigVector<FrontFace> faces_;
  std::vector<Index> free_faces_;
  BufferedHeap<HeapEntry, 16> heap_;
  Index nb_alive_faces_ = 0;
  Index nb_waiting_ = 0;  // live faces with the waiting flag

  // The volume the boundary encloses, and that of the live tets: valid tets never
  // overlap, so the second stays below the first (to rounding). A front that left the
  // domain (only a wrong validity decision could let it) would fill the unbounded outside
  // for ever; it ends the run once the tets hold more than the domain.
  double enclosed_volume_ = 0.0;
  bool single_precision_accept_ = false;  // is_valid_tet's quick accept in floats may run
  double tet_volume_ = 0.0;

  BigVector<Tet> tets_;
  BigVector<std::array<Index, 4>> neighbours_;
  BigVector<char> tet_alive_;

  AabbTree face_tree_;
  BigVector<std::uint32_t> point_mark_;  // gather(): stamp of the last gather that saw the point
  std::uint32_t gather_stamp_ = 0;
  std::unordered_map<std::uint64_t, int> backtrack_level_;  // by quantised location
  Vec3 morton_origin_;
  double morton_scale_ = 1.0;
  // A front face near the base face, with its points; its box (rounded outward to single
  // precision, as the tree keeps it) is lane k % 4 of near_boxes_[k / 4] for near_faces_[k].
  struct NearFace {
    Index id;
    Index v[3];
  };
  std::vector<NearFace> near_faces_;
  std::vector<NearFace> near_canon_;  // with cracks: near_faces_ by canonical ids
  std::vector<Boxes4> near_boxes_;  // (room for more: the blocks used are near_blocks())
  std::vector<std::int32_t> near_ids_;
  std::size_t near_blocks() const { return (near_faces_.size() + 3) / 4; }
  BoxF near_box(std::size_t k) const { return near_boxes_[k / 4].get(static_cast<int>(k % 4)); }
  // What the last is_valid_tet that passed found: the front faces its tet closes (by its
  // new faces 0..2, NO_INDEX for none), for make_tet, which follows it.
  mutable Index closed_base_ = NO_INDEX, closed_apex_ = NO_INDEX;
  // The near face (index into near_faces_) that refused the last candidate since the last
  // gather(), or SIZE_MAX: is_valid_tet tests it first.
  mutable std::size_t blocker_ = SIZE_MAX;
  mutable Index closed_[3] = {NO_INDEX, NO_INDEX, NO_INDEX};
  Index edge_guard_[3] = {NO_INDEX, NO_INDEX, NO_INDEX};
  Index guards_for_ = NO_INDEX;  // the base face edge_guard_ holds the guards of, since the last gather()
  std::vector<Index> near_points_;
  mutable std::vector<std::int32_t> meeting_;  // scratch of is_valid_tet and find_edge_guards (only grows)
  std::vector<Index> point_buffer_;  // gather()'s scratch (only grows)
  std::vector<std::pair<double, Index>> ranked_;
};

}  // namespace crackmesh::volume::detail
