// crackmesh::geometry — mesh file formats.
//
// Surfaces: STL (ASCII and binary), OBJ, OFF, Medit .mesh.
// Volumes:  Gmsh MSH 4.1 (ASCII), VTK XML .vtu, Abaqus/CalculiX .inp, Medit .mesh.
//
// Readers throw Error{FileNotFound | FileFormat | UnsupportedFormat} with a message of
// the form "path:line: what is wrong" (binary files: "path: record N: ..."); they never
// return a partial mesh. Readers reject non-finite coordinates, point ids out of range and
// counts that do not match the content.
//
// Writers write to a temporary file beside the target and rename it at the end, so a
// failed write leaves no partial file; they throw Error{FileWrite} on failure.
//
// What each format keeps:
//   STL   points are welded when exactly equal (STL has no shared points, so crack twins
//         cannot be stored in it); ASCII keeps patches as one `solid patch_<id>` block per
//         run of triangles; binary keeps the patch id in the 16-bit attribute field.
//         Binary coordinates are 32-bit floats.
//   OBJ   patches as `g patch_<id> [name]` groups.
//   OFF   points and triangles only (every patch reads back as 0).
//   .mesh (Medit, MeshVersionFormatted 2) triangle refs = patch, tet refs = region.
//   .msh  physical group tag = id + 1 for patches (dim 2) and regions (dim 3), with
//         names; element order and triangle winding are kept exactly; the tets touching
//         each line are also in a volume group <line>_elements.
//   .vtu  triangles and tets as cells, cell data `region`, `patch`, `alpha`, `gamma`,
//         `min_dihedral` (patch and region names are not stored); with lines, point and
//         cell data `front` (line index + 1 on its points and the tets touching it).
//   .inp  C3D4 elements, ELSET and NSET per region, NSET and element-face *SURFACE per
//         patch; boundary triangles read back from the element faces, so each keeps its
//         winding but may start at another vertex, and they come back grouped by patch.
// Quadratic meshes (TetMesh::edge_points) are written and read as 10-node tets and 6-node
// triangles in .msh (types 11, 9), .vtu (VTK types 24, 22) and .inp (C3D10); .mesh refuses them.
#pragma once

#include <filesystem>
#include <string_view>

#include "crackmesh/geometry/mesh.h"

namespace crackmesh::geometry {

enum class StlEncoding { Binary, Ascii };

// ---- Surfaces --------------------------------------------------------------------------
// Format chosen by extension: .stl .obj .off .mesh. A .mesh file with tetrahedra gives
// its triangles.
SurfaceMesh read_surface(const std::filesystem::path& path);
void write_surface(const SurfaceMesh& mesh, const std::filesystem::path& path,
                   StlEncoding stl_encoding = StlEncoding::Binary);

SurfaceMesh read_stl(const std::filesystem::path& path);
void write_stl(const SurfaceMesh& mesh, const std::filesystem::path& path, StlEncoding encoding);
SurfaceMesh read_obj(const std::filesystem::path& path);
void write_obj(const SurfaceMesh& mesh, const std::filesystem::path& path);
SurfaceMesh read_off(const std::filesystem::path& path);
void write_off(const SurfaceMesh& mesh, const std::filesystem::path& path);
SurfaceMesh read_medit_surface(const std::filesystem::path& path);
void write_medit_surface(const SurfaceMesh& mesh, const std::filesystem::path& path);

// ---- Volumes ---------------------------------------------------------------------------
// Format chosen by extension: .msh .vtu .inp .mesh.
TetMesh read_volume(const std::filesystem::path& path);
void write_volume(const TetMesh& mesh, const std::filesystem::path& path);

TetMesh read_msh(const std::filesystem::path& path);
void write_msh(const TetMesh& mesh, const std::filesystem::path& path);
TetMesh read_vtu(const std::filesystem::path& path);
void write_vtu(const TetMesh& mesh, const std::filesystem::path& path);
TetMesh read_inp(const std::filesystem::path& path);
void write_inp(const TetMesh& mesh, const std::filesystem::path& path);
TetMesh read_medit_volume(const std::filesystem::path& path);
void write_medit_volume(const TetMesh& mesh, const std::filesystem::path& path);

// Writes `text` to `path` through a temporary file renamed at the end (reports, JSON);
// throws Error{FileWrite} when it cannot, leaving nothing behind.
void write_text(const std::filesystem::path& path, std::string_view text);

// True when a Medit .mesh file has a non-empty Tetrahedra section (other volume
// formats: always). Throws like the readers.
bool has_tetrahedra(const std::filesystem::path& path);

// True when the extension names a surface / volume format above.
bool is_surface_format(const std::filesystem::path& path);
bool is_volume_format(const std::filesystem::path& path);

}  // namespace crackmesh::geometry
