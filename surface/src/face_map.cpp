// Parameter planes of CAD faces (see cad.h, FaceMap).
#include <BRepAdaptor_Surface.hxx>
#include <BRep_Tool.hxx>
#include <GeomAbs_SurfaceType.hxx>
#include <Geom_Surface.hxx>
#include <ShapeAnalysis_Surface.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <cmath>
#include <gp_Pnt.hxx>
#include <gp_Pnt2d.hxx>
#include <gp_Vec.hxx>
#include <string>

#include "cad_impl.h"
#include "crackmesh/geometry/error.h"
#include "crackmesh/surface/cad.h"

namespace crackmesh::surface {

struct FaceMap::Impl {
  Handle(Geom_Surface) surface;
  Handle(ShapeAnalysis_Surface) analysis;
  double precision = 1e-7;
  bool planar = false;
};

FaceMap::FaceMap() = default;
FaceMap::~FaceMap() = default;
FaceMap::FaceMap(FaceMap&&) noexcept = default;
FaceMap& FaceMap::operator=(FaceMap&&) noexcept = default;
FaceMap::FaceMap(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

FaceMap::UV FaceMap::uv(const geometry::Vec3& p, const UV* near) const {
  const UV fallback = near ? *near : UV{0.0, 0.0};
  try {
    const gp_Pnt q(p.x, p.y, p.z);
    const gp_Pnt2d r = near ? impl_->analysis->NextValueOfUV(gp_Pnt2d((*near)[0], (*near)[1]), q, impl_->precision)
                            : impl_->analysis->ValueOfUV(q, impl_->precision);
    UV out{r.X(), r.Y()};
    if (near) {
      // The copy of a periodic parameter nearest the hint.
      const UV period = this->period();
      for (int k = 0; k < 2; ++k)
        if (period[k] > 0) out[k] += period[k] * std::round(((*near)[k] - out[k]) / period[k]);
    }
    return out;
  } catch (const Standard_Failure&) {
    return fallback;
  }
}

geometry::Vec3 FaceMap::point(const UV& uv) const {
  try {
    const gp_Pnt q = impl_->surface->Value(uv[0], uv[1]);
    return {q.X(), q.Y(), q.Z()};
  } catch (const Standard_Failure&) {
    return {0.0, 0.0, 0.0};
  }
}

FaceMap::UV FaceMap::scale(const UV& uv) const {
  try {
    gp_Pnt q;
    gp_Vec du, dv;
    impl_->surface->D1(uv[0], uv[1], q, du, dv);
    return {du.Magnitude(), dv.Magnitude()};
  } catch (const Standard_Failure&) {
    return {1.0, 1.0};
  }
}

bool FaceMap::planar() const { return impl_->planar; }

FaceMap::UV FaceMap::period() const {
  return {impl_->surface->IsUPeriodic() ? impl_->surface->UPeriod() : 0.0,
          impl_->surface->IsVPeriodic() ? impl_->surface->VPeriod() : 0.0};
}

FaceMap face_map(const CadModel& model, int face_id) {
  TopTools_IndexedMapOfShape faces;
  TopExp::MapShapes(model.impl().shape, TopAbs_FACE, faces);
  if (face_id < 1 || face_id > faces.Extent())
    throw geometry::Error(geometry::ErrorCode::InvalidArgument,
                          model.info().path + ": no CAD face " + std::to_string(face_id) +
                              " (the model's faces are 1 to " + std::to_string(faces.Extent()) + ")");
  const TopoDS_Face face = TopoDS::Face(faces(face_id));
  auto impl = std::make_unique<FaceMap::Impl>();
  impl->surface = BRep_Tool::Surface(face);  // placed: in model coordinates
  impl->analysis = new ShapeAnalysis_Surface(impl->surface);
  impl->precision = std::max(1e-9, 1e-7 * model.info().box.diagonal());
  impl->planar = BRepAdaptor_Surface(face).GetType() == GeomAbs_Plane;
  return FaceMap(std::move(impl));
}

}  // namespace crackmesh::surface
