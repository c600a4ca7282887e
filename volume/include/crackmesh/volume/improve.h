// crackmesh::volume — a-posteriori improvement of a tet mesh (paper 2.3, and beyond).
//
// Without moving a boundary point or changing a boundary face (crack faces included):
//   * Laplacian smoothing of interior points (paper eq. 2 with unit weights, phi = 0.5)
//     where the point's worst incident tet is below `smooth_below`, a move kept only when
//     no incident tet inverts (exact orient3d) or falls below a floor;
//   * optimisation-based smoothing: an interior point of a bad tet moves to the position
//     that maximises the worst radius ratio of its ball (pattern search);
//   * topological improvement: edge removal (3-2 flips and their generalisation to rings
//     of up to 7 tets, best triangulation by dynamic programming), 2-3 face flips and
//     multi-face removal (the faces between two apexes, up to 8, replaced by the tets
//     around the new edge joining the apexes);
//   * point removal: an inner point of a bad tet is contracted onto the neighbour that
//     leaves the best tets, when that beats its ball's worst and the mesh stays a manifold
//     (the link condition); only points numbered after every boundary point go, so the
//     boundary's ids never change;
//   * quality-driven local back-tracking (paper 2.3.2): a bad tet and its neighbours are
//     deleted and the cavity refilled from a point of its kernel, or else by the advancing
//     front (with its face deletion), when that is better;
// interleaved `rounds` times (paper: five). "Bad" is a gamma outside [gamma_low,
// gamma_high] (paper: 5.0 and 8.5 x 30) or a radius ratio below `alpha_target`.
#pragma once

#include <cstdint>
#include <vector>

#include "crackmesh/geometry/mesh.h"

namespace crackmesh::volume {

struct ImproveParams {
  int rounds = 5;                  // smoothing / back-tracking interleavings (paper: 5)
  int smoothing_passes = 5;        // Laplacian passes per round (paper: 5)
  double phi = 0.5;                // relaxation of eq. 2 (paper: 0.5)
  double smooth_below = 0.6;       // Laplacian smoothing moves only points whose worst incident tet is below this
  double smooth_tolerance = 1e-2;  // a Laplacian step shorter than this x the (RMS) edge at the point is not made
  double floor_alpha = 0.2;        // a smoothing move may not leave an incident tet below this (or below its old worst)
  double gamma_low = 5.0;          // paper's bad range for gamma = S_rms^3 / V
  double gamma_high = 8.48528137423857 * 30.0;
  bool edge_removal = true;   // edge removal (3-2 flips and rings up to 7)
  bool face_removal = true;   // 2-3 face flips and multi-face removal
  bool point_removal = true;  // edge contraction of an inner point of a bad tet
  double alpha_target = 0.5;  // tets below this radius ratio are bad too (beyond the paper)
  // Cracks (CrackedSurface::point_side, by point id; empty without cracks): no operation
  // makes a tet with points of both sides of a crack.
  std::vector<std::int8_t> point_side;
};

struct ImproveStats {
  std::int64_t smoothing_moves = 0;
  std::int64_t optimisation_moves = 0;
  std::int64_t edge_removals = 0;
  std::int64_t face_flips = 0;
  std::int64_t face_removals = 0;          // multi-face removals (more than the 2-3 flip's one face)
  std::int64_t point_removals = 0;         // edge contractions
  std::int64_t cavity_refills = 0;         // from a kernel point or by the advancing front
  std::int64_t front_refill_attempts = 0;  // cavities without a good kernel refill given to the front
  std::int64_t front_refills = 0;          // ... and kept
  std::int64_t inserted_points = 0;
  double seconds = 0.0;
};

// Improves `mesh` in place; its boundary triangles (mesh.boundary) and their points stay
// exactly as they are, and every tet stays positively oriented. Regions are kept (an
// operation never mixes tets of two regions). Points that end up unused are removed
// (inserted ones, and removed inner points numbered after every boundary point; ids of
// points used by the boundary never change).
void improve(geometry::TetMesh& mesh, const ImproveParams& params = {}, ImproveStats* stats = nullptr);

// A tet left below a radius-ratio threshold, with the boundary triangle that limits it.
struct BadTet {
  geometry::Index tet = geometry::NO_INDEX;
  double alpha = 0.0;
  geometry::Vec3 centre;
  // The worst-shaped boundary triangle among its faces, else (none, or all with angles of
  // 20 degrees or more) among the boundary triangles at its points (NO_INDEX when it
  // touches the boundary nowhere), its smallest angle in degrees and its patch.
  geometry::Index boundary_triangle = geometry::NO_INDEX;
  double triangle_min_angle = 0.0;
  geometry::Index patch = geometry::NO_INDEX;
  bool fixed = false;  // all four points are boundary points: no smoothing can move them
  // The sharpest boundary edge among its edges, when the boundary meets itself there at less
  // than geometry::SHARP_EDGE_DEG inside the solid (a knife edge, a cusp where two faces touch
  // tangentially): no tet on that edge has a dihedral angle above it, so none is good. The
  // angle in degrees (0: no such edge) and the patches of its two triangles. Else, for a tet
  // with all four points on the boundary, two boundary triangles at its points that face
  // each other across the solid within that angle (a wedge or a sheet thinner than the
  // triangles): `sharp_edge_on_tet` false.
  double sharp_edge_angle = 0.0;
  geometry::Index sharp_edge_patches[2] = {geometry::NO_INDEX, geometry::NO_INDEX};
  bool sharp_edge_on_tet = false;
};

// The tets of `mesh` with radius ratio below `threshold`, worst first, at most `limit`;
// `count` (when given) receives how many there are in all.
std::vector<BadTet> bad_tets(const geometry::TetMesh& mesh, double threshold = 0.1, std::size_t limit = 10,
                             std::size_t* count = nullptr);

}  // namespace crackmesh::volume
