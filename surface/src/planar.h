// Private: planar CAD faces meshed in their plane (see planar.cpp).
#pragma once

#include <functional>
#include <set>

#include "crackmesh/geometry/mesh.h"

namespace crackmesh::surface {

// Meshes each patch of `mesh` in `planar` anew in its plane: its border edges kept as they
// are (so its neighbours still conform), its inner points dropped, and CGAL's constrained
// Delaunay refinement filling it to edges no longer than `longest` times size_of(patch),
// with no angle below about 20.7 degrees away from short border edges. A patch whose
// points are not coplanar, or whose border CGAL cannot take as it is (crossing or
// touching border edges, two border points at one place), is left as it was, and so is
// one smaller than `min_triangles` equilateral triangles of its size. Returns the patches
// meshed; their old inner points stay unused in `mesh`.
std::set<geometry::Index> mesh_planar_patches(geometry::SurfaceMesh& mesh, const std::set<geometry::Index>& planar,
                                              const std::function<double(geometry::Index)>& size_of, double longest,
                                              double min_triangles);

}  // namespace crackmesh::surface
