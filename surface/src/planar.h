// Private: planar CAD faces meshed in their plane (see planar.cpp).
#pragma once

#include <functional>
#include <map>
#include <set>

#include "crackmesh/geometry/mesh.h"

namespace crackmesh::surface {

// The patches of `candidates` whose area holds `min_triangles` equilateral triangles of
// their size or more.
std::set<geometry::Index> patches_of_at_least(const geometry::SurfaceMesh& mesh,
                                              const std::set<geometry::Index>& candidates,
                                              const std::function<double(geometry::Index)>& size_of,
                                              double min_triangles);

// Meshes each patch of `mesh` in `planar` anew in its plane: its border edges kept as they
// are (so its neighbours still conform), its inner points dropped, and frontal-Delaunay
// insertion (frontal_2d.h) filling it to edges no longer than `longest` times
// size_of(patch), at 3/4 of that size, then smoothed. A
// patch whose points are not coplanar, or whose border CGAL cannot take as it is (crossing
// or touching border edges, two border points at one place), is left as it was. Returns
// the patches meshed; their old inner points stay unused in `mesh`.
std::set<geometry::Index> mesh_planar_patches(geometry::SurfaceMesh& mesh, const std::set<geometry::Index>& planar,
                                              const std::function<double(geometry::Index)>& size_of, double longest);

// A CAD face's cylinder: a point of its axis, the axis' direction (unit) and the radius.
struct Cylinder {
  geometry::Vec3 origin, axis;
  double radius = 0.0;
};

// Meshes each patch of `mesh` in `cylinders` anew on its cylinder, unrolled: its border kept
// as it is, its inner points dropped, and frontal-Delaunay insertion (frontal_2d.h) filling
// the unrolled domain at size_of(patch), the new points on the cylinder exactly. A patch
// that wraps around its axis (no gap of 30 degrees in the angles of its points) is cut open
// first, along a line between its two border loops, each once around the axis; one with
// any other border, whose points are not near the cylinder (within 5 % of its radius:
// border points split on chords are inside), or whose border CGAL cannot take, is left as
// it was. Returns the patches meshed; their old inner points stay unused in `mesh`.
std::set<geometry::Index> mesh_cylinder_patches(geometry::SurfaceMesh& mesh,
                                                const std::map<geometry::Index, Cylinder>& cylinders,
                                                const std::function<double(geometry::Index)>& size_of);

}  // namespace crackmesh::surface
