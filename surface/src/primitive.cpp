// Solids from OpenCASCADE primitives and booleans, with named faces.
#include <BRepAdaptor_Surface.hxx>
#include <BRepAlgoAPI_Cut.hxx>
#include <BRepGProp.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <GProp_GProps.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <cmath>
#include <gp_Ax2.hxx>
#include <string>

#include "cad_impl.h"
#include "crackmesh/geometry/error.h"

namespace crackmesh::surface {
namespace {

using geometry::Error;
using geometry::ErrorCode;

void require_positive(const char* what, double v) {
  if (!(std::isfinite(v) && v > 0.0))
    throw Error(ErrorCode::InvalidArgument,
                std::string("primitive: ") + what + " must be a positive number, got " + std::to_string(v));
}

TopoDS_Shape z_cylinder(double x, double y, double z, double r, double h) {
  return BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(x, y, z), gp_Dir(0, 0, 1)), r, h).Shape();
}

// Names each face of `model`: planes by the side of the bounding box they lie on (or
// `inner_plane` when they lie inside it), cylinders `cylinder_name`.
void name_faces(CadModel& model, const std::string& inner_plane, const std::string& cylinder_name,
                const char* const side_names[6]) {
  CadInfo& info = model.impl().info;
  const geometry::Box3& box = info.box;
  const double tol = 1e-7 * box.diagonal();
  TopTools_IndexedMapOfShape faces;
  TopExp::MapShapes(model.impl().shape, TopAbs_FACE, faces);
  for (int fi = 1; fi <= faces.Extent(); ++fi) {
    const TopoDS_Face face = TopoDS::Face(faces(fi));
    BRepAdaptor_Surface surface(face);
    if (surface.GetType() != GeomAbs_Plane) {
      info.face_names[fi] = cylinder_name;
      continue;
    }
    GProp_GProps props;
    BRepGProp::SurfaceProperties(face, props);
    const gp_Pnt c = props.CentreOfMass();
    const gp_Dir n = surface.Plane().Axis().Direction();
    const double at[3] = {c.X(), c.Y(), c.Z()};
    const double dir[3] = {n.X(), n.Y(), n.Z()};
    std::string name = inner_plane;
    for (int k = 0; k < 3; ++k) {
      if (std::fabs(std::fabs(dir[k]) - 1.0) > 1e-9) continue;
      if (std::fabs(at[k] - box.min[k]) < tol) name = side_names[2 * k];
      if (std::fabs(at[k] - box.max[k]) < tol) name = side_names[2 * k + 1];
    }
    info.face_names[fi] = name;
  }
}

constexpr const char* BOX_SIDES[6] = {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"};
constexpr const char* CYLINDER_SIDES[6] = {"side", "side", "side", "side", "bottom", "top"};

}  // namespace

CadModel make_primitive(const Primitive& primitive) {
  CadModel model;
  CadInfo& info = model.impl().info;
  info.units = "mm";
  try {
    switch (primitive.kind) {
      case Primitive::Kind::Box: {
        const geometry::Vec3& s = primitive.size;
        require_positive("size x", s.x);
        require_positive("size y", s.y);
        require_positive("size z", s.z);
        info.path = "box primitive";
        adopt_shape(model, BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), s.x, s.y, s.z).Shape());
        name_faces(model, "inner", "side", BOX_SIDES);
        break;
      }
      case Primitive::Kind::Cylinder: {
        require_positive("radius", primitive.radius);
        require_positive("height", primitive.height);
        info.path = "cylinder primitive";
        adopt_shape(model, z_cylinder(0, 0, 0, primitive.radius, primitive.height));
        name_faces(model, "inner", "side", CYLINDER_SIDES);
        break;
      }
      case Primitive::Kind::CtSpecimen: {
        const double w = primitive.width, b = primitive.thickness;
        require_positive("width", w);
        require_positive("thickness", b);
        const double notch = primitive.notch_length > 0.0 ? primitive.notch_length : 0.45 * w;
        if (!(notch >= 0.15 * w && notch <= 0.9 * w))
          throw Error(ErrorCode::InvalidArgument,
                      "primitive: ct_specimen notch_length must lie in [0.15, 0.9] x width (" +
                          std::to_string(0.15 * w) + " to " + std::to_string(0.9 * w) + "), got " +
                          std::to_string(notch));
        info.path = "ct_specimen primitive";
        TopoDS_Shape body = BRepPrimAPI_MakeBox(gp_Pnt(-0.25 * w, -0.6 * w, 0), 1.25 * w, 1.2 * w, b).Shape();
        for (double y : {-0.275 * w, 0.275 * w})
          body = BRepAlgoAPI_Cut(body, z_cylinder(0, y, -b, 0.125 * w, 3 * b)).Shape();
        const double half = w / 32.0;
        const TopoDS_Shape slot =
            BRepPrimAPI_MakeBox(gp_Pnt(-0.25 * w - b, -half, -b), notch + 0.25 * w + b, 2 * half, 3 * b).Shape();
        body = BRepAlgoAPI_Cut(body, slot).Shape();
        adopt_shape(model, body);
        name_faces(model, "notch", "load_holes", BOX_SIDES);
        break;
      }
    }
  } catch (const Standard_Failure& e) {
    throw Error(ErrorCode::MeshingFailed, info.path + ": OpenCASCADE failed to build it: " + e.GetMessageString());
  }
  return model;
}

}  // namespace crackmesh::surface
