// Private: angle-driven cleanup of a remeshed, patch-tagged triangulation.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>

#include "crackmesh/geometry/mesh.h"

namespace crackmesh::surface {

struct CleanupStats {
  std::int64_t refinements = 0, flips = 0, moves = 0, collapses = 0;
};

// Grades and cleans up `mesh`: edges inside a patch are split until no longer than 4/3 of
// the size wanted at their ends (the patch's target from `patch_target`, else
// `default_target`, limited near the patch's borders to the border edges' length growing
// by `grading` per unit distance: remeshing to a uniform target leaves short border edges
// beside long ones). Then raises the smallest angles without leaving the surface: edges
// inside one patch are flipped when both triangles are flat together and the flip raises their minimum angle;
// points inside one patch among triangles below 30 degrees are collapsed onto a neighbour
// when that raises the minimum angle around them (no pinch: the link condition); points
// inside one patch move toward their neighbours' centroid in their tangent plane when that
// raises the minimum angle around them. Every change must raise the minimum angle of the
// triangles it touches and keep them within ~14 degrees of the triangles they replace.
// Stops after `passes` rounds or when a round changes nothing.
// `onto_patch(patch, p)` puts a point made or moved inside a patch onto its surface (the
// CAD face), or returns nullopt when p has no place on it (off its trimmed domain): the
// split or move is not made. `onto_border(patch_a, patch_b, p)` (optional) puts a point onto
// the CAD edge between two patches, or returns nullopt; with it, the apex of a cap (an
// angle above 120 degrees) over a border edge moves onto that edge, splitting the triangle
// across it, when that raises the smallest angle.
using PatchProjection = std::function<std::optional<geometry::Vec3>(geometry::Index, const geometry::Vec3&)>;
using BorderProjection =
    std::function<std::optional<geometry::Vec3>(geometry::Index, geometry::Index, const geometry::Vec3&)>;
using SizeFunction = std::function<double(const geometry::Vec3&)>;
struct CleanupOptions {
  double grading = 0.3;
  int passes = 8;
  std::set<geometry::Index> frozen;  // patches left as they are
  // Collapsed points stay in `mesh.points` (unused), so that point ids keep their
  // meaning; by default they go and the others are renumbered in order.
  bool keep_unused_points = false;
  BorderProjection onto_border;
  // A size function (optional): no edge longer than 4/3 of what it asks at the edge's
  // middle or ends; border edges are split too when `onto_border` is given. Collapses then
  // make no edge the refinement would split again.
  SizeFunction size_at;
};
CleanupStats clean_up_triangles(geometry::SurfaceMesh& mesh, const std::map<geometry::Index, double>& patch_target,
                                double default_target, const PatchProjection& onto_patch,
                                const CleanupOptions& options = {});

}  // namespace crackmesh::surface
