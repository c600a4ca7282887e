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

#include <filesystem>
#include <memory>
#include <string>

#include "crackmesh/geometry/mesh.h"

namespace crackmesh::surface {

struct CadInfo {
  std::string path;
  std::string units;        // the file's length unit as it declares it ("mm" when unknown)
  int solids = 0, shells = 0, faces = 0, edges = 0;
  geometry::Box3 box;       // model units
  double volume = 0.0;      // sum of the solids' volumes (BRepGProp), model units^3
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

// Throws geometry::Error: FileNotFound, UnsupportedFormat (extension), FileFormat (the
// reader fails, or the file holds no solid and sewing cannot close its faces into one,
// or a solid has zero volume), naming the file.
CadModel import_cad(const std::filesystem::path& path);

struct TriangulationParams {
  double size = 0.0;        // target edge length (model units); 0: bounding-box diagonal / 25
  double deflection = 0.0;  // largest chord deviation (model units); 0: size / 10
  double angle_deg = 20.0;  // largest angle between neighbouring normals on curved faces
  // Isotropic remeshing to `size` (per face no coarser than the curvature allows, CAD
  // borders kept), points put back on the CAD faces and edges. Experimental: on some parts
  // the projection leaves self-intersections, hence off by default.
  bool remesh = false;
};

// A closed, outward triangulation of all solids of `model`, patch = CAD face id.
// Throws geometry::Error{MeshingFailed} naming the face when BRepMesh fails on it.
geometry::SurfaceMesh triangulate(const CadModel& model, const TriangulationParams& params = {});

}  // namespace crackmesh::surface
