// crackmesh::volume — the octree size function of the advancing front (paper, 2.1).
//
// Built from the boundary triangles in the paper's three steps:
//   a. the root cube spans the largest coordinate range of the boundary; the cell holding
//      each boundary face's centroid is split while its face area is at least the
//      triangle's area divided by `boundary_factor` (0.4). The paper gives the factor "to
//      avoid excessive refinement" and uses the cell size as the height of the ideal
//      point, which this reading makes about the height of a regular tet on the triangle
//      (cell edge 0.5 to 1.0 times the triangle's edge); the other reading (stop below
//      0.4 times the area) would give cells of a third of the triangle's edge and
//      sixteen octree cells per tet;
//   b. every cell larger than the largest cell touched in step a is split, so no interior
//      cell is bigger than the largest boundary cell; leaves outside the boundary (reached
//      from the root's faces without crossing a leaf that meets a boundary triangle's box)
//      hold no element and are left as they are;
//   c. neighbouring cells (sharing a face) are balanced to differ by at most one level.
// size(p) is the target edge length at p, constant over each leaf: in a leaf holding
// triangle centroids, the mean edge length of those triangles; elsewhere it grows from
// those leaves by at most `grading` per unit distance, up to the paper's interior limit
// (no interior cell larger than the largest boundary cell, taken as the size of the
// largest boundary triangle); then limited by the user's maximum / minimum size and size
// function.
#pragma once

#include <functional>
#include <memory>

#include "crackmesh/geometry/mesh.h"

namespace crackmesh::volume {

struct SizeFieldParams {
  double boundary_factor = 0.4;  // step a: split while cell face area >= triangle area / factor
  double grading = 0.3;          // largest growth of the size per unit distance (dimensionless)
  double max_size = 0.0;         // model units; 0: no maximum
  double min_size = 0.0;         // model units; 0: no minimum
  // Optional user size (model units) at a point; the field takes the smaller value.
  std::function<double(const geometry::Vec3&)> size_function;
};

class SizeField {
 public:
  // Throws geometry::Error{InvalidArgument} for an empty boundary or bad parameters.
  SizeField(const geometry::SurfaceMesh& boundary, const SizeFieldParams& params = {});
  ~SizeField();
  SizeField(SizeField&&) noexcept;
  SizeField& operator=(SizeField&&) noexcept;

  // Target edge length at p (model units, > 0). Points outside the root cube take the
  // size of the nearest cell.
  double size(const geometry::Vec3& p) const;

  // ---- Information ----
  std::size_t nb_cells() const;  // all octree cells, leaves included
  std::size_t nb_leaves() const;
  int max_level() const;
  double calibration() const;  // target size / leaf edge

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace crackmesh::volume
