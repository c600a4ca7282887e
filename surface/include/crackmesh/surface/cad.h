// crackmesh::surface — CAD import and triangulation (OpenCASCADE stays inside surface/src).
//
// import_cad reads STEP (.step .stp), IGES (.igs .iges) or BREP (.brep), heals it
// (ShapeFix, and sewing when the file has faces but no solid) and keeps its solids.
// triangulate meshes every face with OpenCASCADE's BRepMesh and stitches the faces along
// their shared edges (the same points on both sides of every edge), each triangle tagged
// with its CAD face id (1-based, in TopExp order) and wound out of its solid; optionally
// (TriangulationParams::remesh) remeshes it isotropically with CGAL, CAD face borders
// constrained, and puts every point back on its CAD face or edge.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "crackmesh/geometry/mesh.h"
#include "crackmesh/geometry/surface_check.h"

namespace crackmesh::surface {

struct CadInfo {
  std::string path;
  std::string units;  // the file's length unit, in which the model stays ("mm" when unknown or BREP)
  int solids = 0, shells = 0, faces = 0, edges = 0;
  geometry::Box3 box;   // model units
  double volume = 0.0;  // sum of the solids' volumes (BRepGProp), model units^3
  // Names of CAD faces by id (primitives name theirs: x_min, top, load_holes, ...); a face
  // without a name is "face_<id>" in meshes. Several faces may share a name.
  std::map<int, std::string> face_names;
  // Solids of the file that overlap (share volume), as import_cad found them: the two
  // solids (1-based, in the file's order) and the volume they share (model units^3).
  struct Overlap {
    int a = 0, b = 0;
    double volume = 0.0;
  };
  std::vector<Overlap> overlaps;
  int file_solids = 0;  // solids in the file; `solids` counts them after fragmenting or fusing
};

class CadModel {
 public:
  CadModel();
  ~CadModel();
  CadModel(CadModel&&) noexcept;
  CadModel& operator=(CadModel&&) noexcept;

  const CadInfo& info() const;

  struct Impl;  // the OpenCASCADE shape, private to surface/src
  const Impl& impl() const { return *impl_; }
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

// True when the extension names a CAD format import_cad reads.
bool is_cad_file(const std::filesystem::path& path);

// What to do with an assembly's solids that overlap (a pin pressed into a bore, sloppy
// modelling). Solids that only touch share their faces in every mode.
//   Fragment  each overlap becomes a solid of its own (OpenCASCADE's general fuse, as Gmsh's
//             BooleanFragments): the pieces share faces, so the volume mesh joins them node
//             for node, a region each; CadInfo::overlaps lists the common volumes
//   Separate  refused: FileFormat naming the two solids
//   Fuse      all solids united into one (BRepAlgoAPI_Fuse), one region
enum class AssemblyMode { Fragment, Separate, Fuse };
struct ImportParams {
  AssemblyMode assembly = AssemblyMode::Fragment;
};

// Throws geometry::Error: FileNotFound, UnsupportedFormat (extension), FileFormat (the
// reader fails, or the file holds no solid and sewing cannot close its faces into one,
// or a solid has zero volume, or with AssemblyMode::Separate two solids overlap), naming
// the file.
CadModel import_cad(const std::filesystem::path& path, const ImportParams& params = {});

// A solid built with OpenCASCADE primitives (shared/SCENARIO.md, "model: {primitive: ...}").
struct Primitive {
  enum class Kind { Box, Cylinder, CtSpecimen };
  Kind kind = Kind::Box;
  geometry::Vec3 size;  // Box: edge lengths along x, y, z; corner at the origin
  double radius = 0.0;  // Cylinder: axis z, base centred at the origin
  double height = 0.0;
  // CtSpecimen (ASTM E399 compact tension, proportions of width W): body 1.25W (x) by
  // 1.2W (y) by the thickness B (z), load line at x = 0, the back face at x = W, two load
  // holes of diameter 0.25W at y = +-0.275W, and a notch of width W/16 along the plane
  // y = 0 from the front face (x = -0.25W) to x = notch_length (default 0.45W), square
  // at its tip; the crack plane is y = 0, z runs through the thickness from 0 to B.
  double width = 0.0;
  double thickness = 0.0;
  double notch_length = 0.0;
};

// Builds the primitive. Faces are named: a box x_min x_max y_min y_max z_min z_max (by
// the side they lie on), a cylinder bottom top side, a CT specimen load_holes, notch and
// the box names for its outer sides. Throws geometry::Error{InvalidArgument} for sizes that
// are not positive and finite, or a notch length outside [0.15W, 0.9W].
CadModel make_primitive(const Primitive& primitive);

struct TriangulationParams {
  double size = 0.0;        // target edge length (model units); 0: bounding-box diagonal / 25
  double deflection = 0.0;  // largest chord deviation (model units, absolute); 0: size / 10
  double angle_deg = 20.0;  // largest angle an element spans on a curved face (degrees)
  double grading = 0.3;     // with remesh: largest growth of the size per unit distance
  // With remesh: bounds on every face's size (curvature-limited, per-face or global); 0: none.
  double min_size = 0.0, max_size = 0.0;
  // Isotropic remeshing to `size` wherever the geometry does not need finer, and finer only
  // by these rules, each graded out at `grading` (across faces too): curvature (an element
  // spans at most angle_deg: h <= R angle, R the smaller principal radius at a point), the
  // chord deviation (h <= sqrt(8 R deflection)), thin walls (h <= the wall's thickness), the
  // size function, and the border edges of short CAD edges and small faces. CAD borders
  // kept, points put back on the CAD faces and edges. Off by default here (BRepMesh's
  // triangles as they are); the pipeline and `crackmesh volume` of a CAD model turn it on.
  bool remesh = false;
  // With remesh: target edge lengths for single CAD faces (by id), instead of `size`; the
  // curvature limit still applies. Ids that the model does not have are an error.
  std::map<int, double> face_sizes;
  // With remesh: a size function, the edge length wanted at a point (model units), for
  // local refinement (crack fronts); where it asks less than the rest, edges are split to
  // it, CAD borders included (in an assembly, borders keep their points). Empty: none.
  std::function<double(const geometry::Vec3&)> size_function;
};

// What made the triangles of one CAD face: their count against the count its plain
// target would give (its area over an equilateral triangle's of the target's edge), and
// the count of triangles each rule made finer than the target. Rules: "size" (at the
// target), "curvature", "deflection", "feature" (a thin wall), "size_function" (a crack
// front), "border" (graded from a short CAD edge or a small face).
struct FaceSizing {
  int face = 0;         // CAD face id
  double target = 0.0;  // the face's target edge length (model units)
  std::int64_t triangles = 0;
  double plain_triangles = 0.0;
  std::map<std::string, std::int64_t> by_rule;
};
// Two CAD faces that meet at a knife edge: along `edges` triangle edges, at less than
// geometry::SHARP_EDGE_DEG (30) inside the solid (a cusp where a fillet touches a plane tangentially, a sliver
// wedge): no tet on such an edge can be good. The sharpest spot: its angle, its middle,
// and its two triangulation point ids.
struct SharpEdge {
  int faces[2] = {0, 0};  // CAD face ids, the smaller first
  double angle_deg = 0.0;
  geometry::Vec3 at;
  std::int64_t edges = 0;
  std::pair<geometry::Index, geometry::Index> points{0, 0};
};

struct TriangulationReport {
  std::int64_t triangles = 0;
  double plain_triangles = 0.0;
  std::map<std::string, std::int64_t> by_rule;  // over all faces
  std::vector<FaceSizing> faces;                // by face id
  // The time of each step, in order: "BRepMesh", "remesh" (CGAL, thin-wall pass included),
  // "thin walls" (their sizes), "cleanup" (with the projections onto the CAD), "crossings"
  // (the self-intersection check, per round), in seconds.
  std::vector<std::pair<std::string, double>> seconds;
  // With remesh: surface::check of the triangulation returned (made by its last step, so
  // that a caller need not check again).
  std::optional<geometry::SurfaceCheck> check;
  // With remesh: the faces that meet at knife edges (sharp_edges.h), sharpest first.
  std::vector<SharpEdge> sharp_edges;
};

// A closed, outward triangulation of all solids of `model`, patch = CAD face id, patch
// name = the face's name (numbered _1, _2, ... when several faces share it) or face_<id>.
// `report` (optional) receives the sizing summary above. Throws geometry::Error
// {MeshingFailed} naming the face when BRepMesh fails on it, and {InvalidArgument} for a
// face_sizes id the model does not have or a size that is not positive.
geometry::SurfaceMesh triangulate(const CadModel& model, const TriangulationParams& params = {},
                                  TriangulationReport* report = nullptr);

// The parameter plane of one CAD face, for meshing a piece of it in two dimensions.
//   uv(p, near)  the parameters of the surface point nearest p; on a periodic surface the
//                ones closest to `near` (so that a walk over the face does not jump a seam)
//   point(uv)    the surface point at uv
//   period()     the periods in u and v (0 where the surface is not periodic)
//   scale(uv)    the lengths of the surface's derivatives along u and v at uv: (u su, v sv)
//                is close to isometric about uv
// Methods never throw; a projection that fails returns `near` (or (0, 0)).
class FaceMap {
 public:
  using UV = std::array<double, 2>;
  FaceMap();
  ~FaceMap();
  FaceMap(FaceMap&&) noexcept;
  FaceMap& operator=(FaceMap&&) noexcept;

  UV uv(const geometry::Vec3& p, const UV* near = nullptr) const;
  geometry::Vec3 point(const UV& uv) const;
  UV scale(const UV& uv) const;
  UV period() const;
  bool planar() const;

  struct Impl;
  explicit FaceMap(std::unique_ptr<Impl> impl);

 private:
  std::unique_ptr<Impl> impl_;
};

// The map of CAD face `face_id` (1-based, as in triangulate's patch ids). Throws
// geometry::Error{InvalidArgument} for an id the model does not have.
FaceMap face_map(const CadModel& model, int face_id);

}  // namespace crackmesh::surface
