// Private: the mutable state of mesh improvement (improve.h) and its local operations.
//
// Tets keep their slot ids with an alive flag (tombstones, compacted at the end); each
// point lists its alive tets, which is all the adjacency the operations need: the tets
// around an edge are those in both endpoints' lists, the two tets of a face those in all
// three. Boundary points (the points of the boundary triangles) never move, boundary
// faces are never removed; an operation never mixes regions.
#pragma once

#include <cmath>
#include <optional>
#include <unordered_set>
#include <vector>

#include "crackmesh/geometry/mesh.h"
#include "crackmesh/volume/improve.h"
#include "kernel_point.h"

namespace crackmesh::volume::detail {

using geometry::Index;
using geometry::Tet;
using geometry::Triangle;
using geometry::Vec3;

class Improver {
 public:
  Improver(geometry::TetMesh& mesh, const ImproveParams& params, ImproveStats& stats);
  void run();

 private:
  // ---- Records (improver.cpp) ----
  double quality(const Tet& t) const;
  bool is_bad(Index t) const;
  // Positively oriented (exact), and not joining the two sides of a crack.
  bool positive(const Tet& t) const;
  Index add_tet(const Tet& t, Index region);
  void kill_tet(Index t);
  std::vector<Index> tets_with(Index a, Index b) const;
  bool is_boundary_face(Index a, Index b, Index c) const;

  // ---- Operations (one file each) ----
  bool smooth_laplacian(Index v);         // smoothing.cpp
  bool smooth_optimise(Index v);          // smoothing.cpp
  bool remove_edge(Index a, Index b);     // edge_removal.cpp
  bool flip_face(Index t, int local);     // edge_removal.cpp
  bool remove_faces(Index t, int local);  // edge_removal.cpp: multi-face removal
  bool remove_point(Index v);             // point_removal.cpp: edge contraction
  struct Link;
  Link link_of(Index v, Index skip) const;  // leaving out the tets that hold `skip`
  bool refill_cavity(Index t);              // cavity_refill.cpp
  void grow_cavity(std::vector<Index>& cavity, Index region) const;
  bool refill(const std::vector<Index>& cavity, Index region);
  bool refill_by_front(const std::vector<Index>& cavity, const std::vector<Triangle>& hull, double old_worst,
                       Index region);  // cavity_refill.cpp
  Index add_point(const Vec3& p);      // a new free point
  void drop_last_point();              // undoes add_point (the point is in no tet)
  double ball_min_quality(Index v, const Vec3& at, bool& valid, double stop_below = -HUGE_VAL) const;
  double ball_min_cached(Index v) const;
  void move_point(Index v, const Vec3& to);

  geometry::TetMesh& mesh_;
  const ImproveParams& params_;
  ImproveStats& stats_;
  Index nb_original_points_;  // points kept whatever happens (inserted ones may go)
  Index last_fixed_ = -1;     // the largest id of a boundary point: points after it may go
  std::vector<char> alive_;
  std::vector<float> tet_quality_;                  // radius ratio of each tet, kept current
  mutable std::vector<float> ball_quality_;         // ball_min_quality(): the last complete evaluation,
  mutable Index ball_vertex_ = geometry::NO_INDEX;  // of this point
  mutable Vec3 ball_at_;                            // moved here
  std::vector<std::vector<Index>> point_tets_;
  std::vector<char> fixed_;
  // A point whose last Laplacian attempt changed nothing (left alone or refused) and whose
  // ball has not changed since: the next attempt would give the same answer, so none is made.
  std::vector<char> settled_;
  void unsettle(const Tet& t) {
    for (Index u : t) settled_[u] = 0;
  }
  struct TripleHash {
    std::size_t operator()(const std::array<Index, 3>& k) const {
      std::uint64_t h = static_cast<std::uint64_t>(k[0]) * 0x9E3779B97F4A7C15ull;
      h ^= (static_cast<std::uint64_t>(k[1]) + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full;
      h ^= (static_cast<std::uint64_t>(k[2]) + 0x85EBCA77C2B2AE63ull) * 0x165667B19E3779F9ull;
      return static_cast<std::size_t>(h ^ (h >> 29));
    }
  };
  std::unordered_set<std::array<Index, 3>, TripleHash> boundary_faces_;  // sorted triples
  // Cavities the front failed to refill better, by a hash of all its input (the cavity's
  // boundary, its points' coordinates, the quality to beat): the front is deterministic, so
  // the same input fails again, and it is not tried again (the pinned tets at a cusp came
  // back round after round: 19k attempts for 20 refills on a 25k-tet part).
  std::unordered_set<std::uint64_t> failed_refills_;
};

}  // namespace crackmesh::volume::detail
