// Private: surface-breaking planar cracks (semi-elliptical, quarter-elliptical, through),
// their outlines clipped by the body and their mouths cut into the body's triangulation.
#pragma once

#include <memory>
#include <vector>

#include "crackmesh/cracks/insert.h"
#include "crackmesh/surface/cad.h"

namespace crackmesh::cracks::detail {

class SurfaceChart;

// True for the planar shapes that always break the surface (semi- and quarter-elliptical,
// through). cut_mouths also takes a crack surface from a file that meets the body's surface.
bool is_surface_breaking(const CrackShape& shape);

// A surface-breaking crack after its mouth is cut: its surface (normal = the crack
// normal), which of its points are body points (the mouth and the two ends of the front),
// and its front, ordered from one end on the body's surface to the other.
struct BrokenCrack {
  std::vector<Vec3> points;
  std::vector<geometry::Triangle> triangles;
  std::vector<geometry::Index> body_id;  // per point: the body point it is, or NO_INDEX
  std::vector<geometry::Index> front;    // crack point ids
  Vec3 origin, normal;                   // the crack plane (a surface's mean plane)
  std::shared_ptr<const SurfaceChart> chart;  // a crack surface from a file, else null
  // Signed height of p over the crack (its plane, or its surface), along `normal`.
  double height(const Vec3& p) const;
};

// For each spec (surface-breaking shapes only), in order: clips the crack's outline (the
// full ellipse, or the half-plane behind a through crack's front) to the body's section
// by the crack plane, samples the front at front_size and the mouth graded from it, meshes
// the crack graded toward the front, and re-triangulates the CAD faces the mouth crosses
// so that the mouth's segments are body edges and the faces grade toward the front's
// ends. `body` is changed in place (points no longer used are removed); a later crack keeps
// the mouths of the earlier ones. Throws geometry::Error{InvalidArgument} naming the crack
// when its front does not meet the body's surface at exactly two points, when it would cut
// the body apart or enclose a hole of it, or when its plane meets a face at a grazing
// angle; {UnsupportedFormat} when the mouth crosses a curved face and `cad` is null (a
// curved face is re-triangulated near the mouth in its CAD parameters, patch = face id).
std::vector<BrokenCrack> cut_mouths(geometry::SurfaceMesh& body, const std::vector<CrackSpec>& specs,
                                    const CrackMeshParams& params, const surface::CadModel* cad);

}  // namespace crackmesh::cracks::detail
