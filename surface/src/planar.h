// Private: planar CAD faces meshed in their plane (see planar.cpp).
#pragma once

#include <functional>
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
// are (so its neighbours still conform), its inner points dropped, and CGAL's constrained
// Delaunay refinement filling it to edges no longer than `longest` times size_of(patch),
// with no angle below about 20.7 degrees away from short border edges, then smoothed. A
// patch whose points are not coplanar, or whose border CGAL cannot take as it is (crossing
// or touching border edges, two border points at one place), is left as it was. Returns
// the patches meshed; their old inner points stay unused in `mesh`.
std::set<geometry::Index> mesh_planar_patches(geometry::SurfaceMesh& mesh, const std::set<geometry::Index>& planar,
                                              const std::function<double(geometry::Index)>& size_of, double longest);

}  // namespace crackmesh::surface
