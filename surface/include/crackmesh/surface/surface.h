// crackmesh::surface — closed boundary surfaces for the volume mesher.
//
// This stage turns a model into a closed, manifold, outward-oriented triangulation tagged
// by face. Today it reads surface mesh files; CAD import and triangulation with
// OpenCASCADE come with the CAD import stage.
#pragma once

#include <filesystem>

#include "crackmesh/geometry/mesh.h"
#include "crackmesh/geometry/surface_check.h"

namespace crackmesh::surface {

// ---- Input ------------------------------------------------------------------------------
// Reads a closed surface mesh (.stl .obj .off .mesh) and checks it as a solid's boundary.
// Throws geometry::Error: FileNotFound / FileFormat / UnsupportedFormat from the reader,
// InvalidMesh naming the file and the first offending triangles and edges when the
// surface is open, non-manifold, inconsistently or inward oriented, or has degenerate
// or duplicate triangles.
geometry::SurfaceMesh read_closed_surface(const std::filesystem::path& path);

// ---- Checks -----------------------------------------------------------------------------
// The checks of read_closed_surface on a mesh in memory: closed, manifold, consistently
// and outward oriented, no degenerate or duplicate triangle (geometry::check_closed_surface),
// then, when all that holds, no two triangles crossing (CGAL Polygon Mesh Processing; a
// SelfIntersection defect names both triangles).
geometry::SurfaceCheck check(const geometry::SurfaceMesh& mesh);

}  // namespace crackmesh::surface
