// CAD import (STEP / IGES / BREP) and BRepMesh triangulation, stitched along CAD edges.
#include "crackmesh/surface/cad.h"

#include <BOPAlgo_Builder.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_Sewing.hxx>
#include <BRepGProp.hxx>
#include <BRepLProp_SLProps.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRepTools.hxx>
#include <BRepTopAdaptor_FClass2d.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <GProp_GProps.hxx>
#include <GeomAPI_ProjectPointOnCurve.hxx>
#include <GeomAPI_ProjectPointOnSurf.hxx>
#include <Geom_Curve.hxx>
#include <Geom_Surface.hxx>
#include <IGESControl_Reader.hxx>
#include <IGESData_GlobalSection.hxx>
#include <IGESData_IGESModel.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <OSD.hxx>
#include <OSD_Signal.hxx>
#include <Poly_PolygonOnTriangulation.hxx>
#include <Poly_Triangulation.hxx>
#include <STEPControl_Reader.hxx>
#include <ShapeFix_Shape.hxx>
#include <ShapeUpgrade_UnifySameDomain.hxx>
#include <Standard_ErrorHandler.hxx>
#include <Standard_Failure.hxx>
#include <TColStd_SequenceOfAsciiString.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <TopoDS_Vertex.hxx>
#include <signal.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <vector>

#include "cad_impl.h"
#include "cleanup.h"
#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/quality.h"
#include "crackmesh/geometry/surface_check.h"
#include "crackmesh/surface/surface.h"
#include "feature_size.h"
#include "remesh.h"
#include "sharp_edges.h"
#include "sizing.h"

namespace crackmesh::surface {

using geometry::Error;
using geometry::ErrorCode;

CadModel::CadModel() : impl_(std::make_unique<Impl>()) {}
CadModel::~CadModel() = default;
CadModel::CadModel(CadModel&&) noexcept = default;
CadModel& CadModel::operator=(CadModel&&) noexcept = default;
const CadInfo& CadModel::info() const { return impl_->info; }

namespace {

// OpenCASCADE prints banners and warnings on its default messenger: silence it.
void silence_occt() {
  static const bool once = [] {
    const Handle(Message_Messenger)& m = Message::DefaultMessenger();
    Message_SequenceOfPrinters printers = m->Printers();
    for (Message_SequenceOfPrinters::Iterator it(printers); it.More(); it.Next()) m->RemovePrinter(it.Value());
    return true;
  }();
  (void)once;
}

// While it lives, a fault inside OpenCASCADE (an access violation, a stack overflow in its
// recursion, a bus error, an illegal instruction or an integer division by zero: its
// readers have them on malformed files) is turned into an OSD_Signal exception, a
// Standard_Failure, at the OCC_CATCH_SIGNALS of the innermost try block, instead of ending
// the process. OpenCASCADE's handlers go in for these four signals only (every other
// handler, SIGINT's and SIGTERM's stop included, is put back at once), on a stack of their
// own (a handler on the overflowed stack would fault again), and the handlers and stack
// before are put back at the end. The handlers are the process's: not for two threads at a
// time.
class FaultsAsExceptions {
 public:
  FaultsAsExceptions() : stack_(ALT_STACK_BYTES) {
    for (std::size_t i = 0; i < ALL.size(); ++i) sigaction(ALL[i], nullptr, &before_[i]);
    OSD::SetSignal(OSD_SignalMode_Set, false);  // (no floating-point traps)
    for (std::size_t i = FAULTS; i < ALL.size(); ++i) sigaction(ALL[i], &before_[i], nullptr);
    stack_t own{};
    own.ss_sp = stack_.data();
    own.ss_size = stack_.size();
    sigaltstack(&own, &stack_before_);
    for (std::size_t i = 0; i < FAULTS; ++i) {
      struct sigaction on_own;
      sigaction(ALL[i], nullptr, &on_own);
      on_own.sa_flags |= SA_ONSTACK;
      sigaction(ALL[i], &on_own, nullptr);
    }
  }
  ~FaultsAsExceptions() {
    for (std::size_t i = 0; i < FAULTS; ++i) sigaction(ALL[i], &before_[i], nullptr);
    sigaltstack(&stack_before_, nullptr);
  }
  FaultsAsExceptions(const FaultsAsExceptions&) = delete;
  FaultsAsExceptions& operator=(const FaultsAsExceptions&) = delete;

 private:
  // The faults first; then the others OpenCASCADE sets a handler for.
  static constexpr std::size_t FAULTS = 4;
  static constexpr std::array<int, 10> ALL = {SIGSEGV, SIGBUS, SIGILL,  SIGFPE,  SIGHUP,
                                              SIGINT,  SIGQUIT, SIGTERM, SIGSYS, SIGTRAP};
  static constexpr std::size_t ALT_STACK_BYTES = 256 * 1024;
  std::array<struct sigaction, ALL.size()> before_{};
  std::vector<char> stack_;
  stack_t stack_before_{};
};

// A length unit's short name and size in mm, by its STEP name (lower case) or IGES unit flag.
std::optional<std::pair<std::string, double>> step_length_unit(const std::string& name) {
  static const std::map<std::string, std::pair<std::string, double>> units = {
      {"millimetre", {"mm", 1.0}},    {"centimetre", {"cm", 10.0}}, {"metre", {"m", 1000.0}},
      {"kilometre", {"km", 1e6}},     {"micrometre", {"um", 1e-3}}, {"inch", {"in", 25.4}},
      {"foot", {"ft", 304.8}},        {"mile", {"mi", 1609344.0}},  {"mil", {"mil", 0.0254}},
      {"microinch", {"uin", 2.54e-5}}};
  const auto it = units.find(name);
  if (it == units.end()) return std::nullopt;
  return it->second;
}
std::optional<std::pair<std::string, double>> iges_length_unit(int flag) {
  switch (flag) {
    case 1:
      return std::pair<std::string, double>{"in", 25.4};
    case 2:
      return std::pair<std::string, double>{"mm", 1.0};
    case 4:
      return std::pair<std::string, double>{"ft", 304.8};
    case 5:
      return std::pair<std::string, double>{"mi", 1609344.0};
    case 6:
      return std::pair<std::string, double>{"m", 1000.0};
    case 7:
      return std::pair<std::string, double>{"km", 1e6};
    case 8:
      return std::pair<std::string, double>{"mil", 0.0254};
    case 9:
      return std::pair<std::string, double>{"um", 1e-3};
    case 10:
      return std::pair<std::string, double>{"cm", 10.0};
    case 11:
      return std::pair<std::string, double>{"uin", 2.54e-5};
    default:
      return std::nullopt;  // 3: named in the file; mm then
  }
}

std::string lower_extension(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

// The volume by adaptive integration to a relative error of 1e-9: the fixed-order rule
// is off by 1.3% on the B-spline thread of a corpus screw (its triangulations converge to
// 336.7, the fixed rule says 332.3).
double solid_volume(const TopoDS_Shape& s) {
  GProp_GProps props;
  BRepGProp::VolumeProperties(s, props, 1e-9);
  return props.Mass();
}

// An assembly's solids in contact must share the faces (and edges) where they touch, so
// that both are triangulated alike and the volume mesh joins them node for node: the
// general fuse splits the faces in contact and makes their common parts one face of both
// solids. It runs only when some solids' boxes meet. A piece that two solids have is their
// overlap (a common volume, not just a contact): `mode` keeps it as a solid of its own,
// refuses it, or unites all solids.
std::vector<TopoDS_Shape> join_touching_solids(const TopTools_IndexedMapOfShape& solids, AssemblyMode mode,
                                               CadInfo& info) {
  const std::string& path = info.path;
  std::vector<TopoDS_Shape> out;
  for (int i = 1; i <= solids.Extent(); ++i) out.push_back(solids(i));
  if (solids.Extent() < 2) return out;
  std::vector<Bnd_Box> boxes(solids.Extent());
  for (int i = 1; i <= solids.Extent(); ++i) BRepBndLib::Add(solids(i), boxes[i - 1]);
  bool contact = false;
  for (std::size_t i = 0; i < boxes.size() && !contact; ++i)
    for (std::size_t j = i + 1; j < boxes.size() && !contact; ++j) contact = !boxes[i].IsOut(boxes[j]);
  if (!contact) return out;
  BOPAlgo_Builder fuse;
  for (const TopoDS_Shape& s : out) fuse.AddArgument(s);
  fuse.SetRunParallel(false);
  fuse.Perform();
  if (fuse.HasErrors())
    throw Error(ErrorCode::MeshingFailed, path + ": the solids in contact could not be joined (general fuse failed)");
  // The pieces of each solid (a solid the fuse did not touch is its own piece), and which
  // solids have each piece.
  std::vector<std::vector<TopoDS_Shape>> pieces(out.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    for (const TopoDS_Shape& s : fuse.Modified(out[i]))
      if (s.ShapeType() == TopAbs_SOLID) pieces[i].push_back(s);
    if (pieces[i].empty()) pieces[i].push_back(out[i]);
  }
  TopTools_IndexedMapOfShape all;
  std::vector<std::vector<int>> owners;
  for (std::size_t i = 0; i < out.size(); ++i)
    for (const TopoDS_Shape& s : pieces[i]) {
      const int k = all.Add(s);
      if (static_cast<int>(owners.size()) < k) owners.resize(k);
      owners[k - 1].push_back(static_cast<int>(i) + 1);
    }
  for (int k = 1; k <= all.Extent(); ++k)
    if (owners[k - 1].size() >= 2) info.overlaps.push_back({owners[k - 1][0], owners[k - 1][1], solid_volume(all(k))});
  std::vector<TopoDS_Shape> fragments;  // every piece once, solid by solid
  for (int k = 1; k <= all.Extent(); ++k) fragments.push_back(all(k));
  if (info.overlaps.empty()) return fragments;
  switch (mode) {
    case AssemblyMode::Separate: {
      const CadInfo::Overlap& o = info.overlaps.front();
      throw Error(ErrorCode::FileFormat,
                  path + ": solid " + std::to_string(o.a) + " overlaps solid " + std::to_string(o.b) +
                      " (they share volume, not only faces): an assembly's solids may only touch "
                      "(mesh.assembly: fragment meshes the overlap as a region of its own, fuse unites them)");
    }
    case AssemblyMode::Fragment:
      return fragments;
    case AssemblyMode::Fuse: {
      BRepAlgoAPI_Fuse unite;
      TopTools_ListOfShape first, rest;
      first.Append(out[0]);
      for (std::size_t i = 1; i < out.size(); ++i) rest.Append(out[i]);
      unite.SetArguments(first);
      unite.SetTools(rest);
      unite.SetRunParallel(false);
      unite.Build();
      if (!unite.IsDone() || unite.HasErrors())
        throw Error(ErrorCode::MeshingFailed, path + ": the overlapping solids could not be united (fuse failed)");
      ShapeUpgrade_UnifySameDomain unify(unite.Shape(), true, true, false);
      unify.Build();
      TopTools_IndexedMapOfShape united;
      TopExp::MapShapes(unify.Shape(), TopAbs_SOLID, united);
      std::vector<TopoDS_Shape> result;
      for (int k = 1; k <= united.Extent(); ++k) result.push_back(united(k));
      return result;
    }
  }
  return out;
}

}  // namespace

void adopt_shape(CadModel& model, TopoDS_Shape shape, const ImportParams& params) {
  CadInfo& info = model.impl().info;
  const std::string& p = info.path;
  // Heal; when there is no solid, sew the faces and try to close them into one.
  Handle(ShapeFix_Shape) fix = new ShapeFix_Shape(shape);
  fix->Perform();
  shape = fix->Shape();
  TopTools_IndexedMapOfShape solids;
  TopExp::MapShapes(shape, TopAbs_SOLID, solids);
  if (solids.Extent() == 0) {
    TopTools_IndexedMapOfShape faces;
    TopExp::MapShapes(shape, TopAbs_FACE, faces);
    if (faces.Extent() == 0) throw Error(ErrorCode::FileFormat, p + ": the file holds no solid and no face");
    BRepBuilderAPI_Sewing sewing;
    sewing.Add(shape);
    sewing.Perform();
    Handle(ShapeFix_Shape) close = new ShapeFix_Shape(sewing.SewedShape());
    close->Perform();
    shape = close->Shape();
    TopExp::MapShapes(shape, TopAbs_SOLID, solids);
    if (solids.Extent() == 0)
      throw Error(ErrorCode::FileFormat,
                  p + ": the file holds no solid, and " +
                      (faces.Extent() == 1 ? std::string("its one face does not")
                                           : "its " + std::to_string(faces.Extent()) + " faces do not") +
                      " close into one");
  }
  Bnd_Box bounds;
  BRepBndLib::Add(shape, bounds);
  const double diagonal = bounds.IsVoid() ? 0.0 : std::sqrt(bounds.SquareExtent());
  for (int i = 1; i <= solids.Extent(); ++i) {
    const double v = solid_volume(solids(i));
    if (!(std::fabs(v) > 1e-12 * diagonal * diagonal * diagonal))  // zero, to rounding
      throw Error(ErrorCode::FileFormat, p + ": solid " + std::to_string(i) + " has zero volume");
  }
  info.file_solids = solids.Extent();
  const std::vector<TopoDS_Shape> joined = join_touching_solids(solids, params.assembly, info);
  // The volume of what is meshed: overlaps once (fragments), or the union.
  info.volume = 0.0;
  for (const TopoDS_Shape& s : joined) info.volume += std::fabs(solid_volume(s));
  TopoDS_Compound compound;
  BRep_Builder builder;
  builder.MakeCompound(compound);
  for (const TopoDS_Shape& s : joined) builder.Add(compound, s);
  model.impl().shape = compound;
  TopTools_IndexedMapOfShape shells, faces, edges;
  TopExp::MapShapes(compound, TopAbs_SHELL, shells);
  TopExp::MapShapes(compound, TopAbs_FACE, faces);
  TopExp::MapShapes(compound, TopAbs_EDGE, edges);
  info.solids = static_cast<int>(joined.size());
  info.shells = shells.Extent();
  info.faces = faces.Extent();
  info.edges = edges.Extent();
  Bnd_Box box;
  BRepBndLib::AddOptimal(compound, box, false, false);  // exact: B-spline poles and tolerances left out
  double x0, y0, z0, x1, y1, z1;
  box.Get(x0, y0, z0, x1, y1, z1);
  info.box.extend({x0, y0, z0});
  info.box.extend({x1, y1, z1});
}

bool is_cad_file(const std::filesystem::path& path) {
  const std::string e = lower_extension(path);
  return e == ".step" || e == ".stp" || e == ".igs" || e == ".iges" || e == ".brep";
}

CadModel import_cad(const std::filesystem::path& path, const ImportParams& params) {
  silence_occt();
  const std::string p = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error(ErrorCode::FileNotFound, p + ": no such file");
  const std::string ext = lower_extension(path);
  CadModel model;
  CadInfo& info = model.impl().info;
  info.path = p;
  info.units = "mm";
  TopoDS_Shape shape;
  try {
    const FaultsAsExceptions faults;  // (put back when the block ends, before any catch)
    OCC_CATCH_SIGNALS
    if (ext == ".step" || ext == ".stp") {
      STEPControl_Reader reader;
      if (reader.ReadFile(p.c_str()) != IFSelect_RetDone)
        throw Error(ErrorCode::FileFormat, p + ": not a readable STEP file");
      // The model stays in the file's length unit (OpenCASCADE would convert it to mm):
      // a scenario's lengths are in the model's units.
      TColStd_SequenceOfAsciiString length, angle, solid;
      reader.FileUnits(length, angle, solid);
      if (length.Length() > 0) {
        std::string u = length.Value(1).ToCString();
        std::transform(u.begin(), u.end(), u.begin(), [](unsigned char c) { return std::tolower(c); });
        const auto known = step_length_unit(u);
        if (known) {
          info.units = known->first;
          reader.SetSystemLengthUnit(known->second);
        } else {
          info.units = "mm (converted from " + u + ")";
        }
      }
      const int roots = reader.NbRootsForTransfer();
      if (reader.TransferRoots() == 0 && roots > 0)
        throw Error(ErrorCode::FileFormat, p + ": the file holds no shape: OpenCASCADE could not translate its " +
                                               (roots == 1 ? std::string("root entity")
                                                           : "root entities (" + std::to_string(roots) + ")"));
      shape = reader.OneShape();
    } else if (ext == ".igs" || ext == ".iges") {
      IGESControl_Reader reader;
      if (reader.ReadFile(p.c_str()) != IFSelect_RetDone)
        throw Error(ErrorCode::FileFormat, p + ": not a readable IGES file");
      // In the file's length unit, as for STEP.
      IGESData_GlobalSection global = reader.IGESModel()->GlobalSection();
      if (const auto known = iges_length_unit(global.UnitFlag())) {
        info.units = known->first;
        global.SetCascadeUnit(known->second);
        reader.IGESModel()->SetGlobalSection(global);
      }
      reader.TransferRoots();
      shape = reader.OneShape();
    } else if (ext == ".brep") {
      BRep_Builder builder;
      if (!BRepTools::Read(shape, p.c_str(), builder))
        throw Error(ErrorCode::FileFormat, p + ": not a readable BREP file");
    } else {
      throw Error(ErrorCode::UnsupportedFormat, p + ": unknown CAD format \"" + path.extension().string() +
                                                    "\" (expected .step, .stp, .igs, .iges or .brep)");
    }
    if (shape.IsNull()) throw Error(ErrorCode::FileFormat, p + ": the file holds no shape");
    adopt_shape(model, shape, params);
  } catch (const OSD_Signal& e) {
    throw Error(ErrorCode::FileFormat, p + ": OpenCASCADE's reader faulted on it (" +
                                           std::string(e.DynamicType()->Name()) + ": " + e.GetMessageString() +
                                           "): the file is malformed or holds what the reader cannot take");
  } catch (const Standard_Failure& e) {
    throw Error(ErrorCode::FileFormat, p + ": OpenCASCADE failed to read it: " + e.GetMessageString());
  }
  return model;
}

namespace {

// The angle BRepMesh is given, in units of the angle asked, when its triangles are remeshed.
constexpr double BREPMESH_ANGLE_FACTOR = 2.0;

// Projection of points onto single CAD faces. A projection that fails, lands on the
// bounds of the face's parameter box (on top of its border points: flat or doubled
// triangles) or outside the face's trimmed domain (a point near the border of a partial
// cylinder can land beyond it, folding its triangles) gives nothing: the caller keeps its
// point, which lies on the BRepMesh facets within the deflection.
class FaceProjector {
 public:
  explicit FaceProjector(const TopoDS_Shape& shape) { TopExp::MapShapes(shape, TopAbs_FACE, faces_); }
  const TopTools_IndexedMapOfShape& faces() const { return faces_; }

  // `outside` (if given) is set when the projection lands off the face's trimmed domain
  // or on the bounds of its parameter box, and cleared otherwise.
  std::optional<geometry::Vec3> onto(int face_id, const geometry::Vec3& p, bool* outside = nullptr) {
    if (outside) *outside = false;
    try {
      Face& f = face(face_id);
      if (!f.projector) return std::nullopt;
      f.projector->Perform(gp_Pnt(p.x, p.y, p.z).Transformed(f.to_local));
      if (!f.projector->IsDone() || f.projector->NbPoints() == 0) return std::nullopt;
      double u, v;
      f.projector->LowerDistanceParameters(u, v);
      auto at_bound = [](double x, double lo, double hi) {
        const double tol = 1e-9 * std::max(1.0, std::fabs(hi - lo));
        return std::fabs(x - lo) <= tol || std::fabs(x - hi) <= tol;
      };
      // (A seam is no border: a periodic direction has no bound to land on.)
      if ((!f.u_periodic && at_bound(u, f.u0, f.u1)) || (!f.v_periodic && at_bound(v, f.v0, f.v1)) ||
          f.classifier->Perform(gp_Pnt2d(u, v)) != TopAbs_IN) {
        if (outside) *outside = true;
        return std::nullopt;
      }
      const gp_Pnt r = f.projector->NearestPoint().Transformed(f.to_global);
      return geometry::Vec3{r.X(), r.Y(), r.Z()};
    } catch (const Standard_Failure&) {
      return std::nullopt;
    }
  }

 private:
  // Per face, made on first use: a projector over the face's parameter box (its sample
  // grid is built once), and a classifier of parameters against the trimmed domain.
  struct Face {
    std::unique_ptr<GeomAPI_ProjectPointOnSurf> projector;
    std::unique_ptr<BRepTopAdaptor_FClass2d> classifier;
    gp_Trsf to_local, to_global;
    double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
    bool u_periodic = false, v_periodic = false;
  };
  Face& face(int id) {
    Face& f = by_id_[id];
    if (f.classifier) return f;
    const TopoDS_Face shape = TopoDS::Face(faces_(id));
    TopLoc_Location loc;
    const Handle(Geom_Surface) surface = BRep_Tool::Surface(shape, loc);
    f.to_global = loc.Transformation();
    f.to_local = f.to_global.Inverted();
    f.classifier = std::make_unique<BRepTopAdaptor_FClass2d>(shape, Precision::PConfusion());
    BRepTools::UVBounds(shape, f.u0, f.u1, f.v0, f.v1);
    if (!surface.IsNull()) {
      f.u_periodic = surface->IsUPeriodic();
      f.v_periodic = surface->IsVPeriodic();
      f.projector = std::make_unique<GeomAPI_ProjectPointOnSurf>();
      f.projector->Init(surface, f.u0, f.u1, f.v0, f.v1, Precision::Confusion());
    }
    return f;
  }
  TopTools_IndexedMapOfShape faces_;
  std::map<int, Face> by_id_;
};

// Projection onto the CAD edges: each edge of two faces or more, found by the faces it bounds.
class EdgeProjector {
 public:
  EdgeProjector(const TopoDS_Shape& shape, const TopTools_IndexedMapOfShape& faces) {
    TopTools_IndexedDataMapOfShapeListOfShape edge_faces;
    TopExp::MapShapesAndAncestors(shape, TopAbs_EDGE, TopAbs_FACE, edge_faces);
    for (int i = 1; i <= edge_faces.Extent(); ++i) {
      std::set<int> ids;
      for (TopTools_ListOfShape::Iterator it(edge_faces(i)); it.More(); it.Next())
        ids.insert(faces.FindIndex(it.Value()));
      for (auto a = ids.begin(); a != ids.end(); ++a)
        for (auto b = std::next(a); b != ids.end(); ++b)
          by_pair_[{*a, *b}].push_back({TopoDS::Edge(edge_faces.FindKey(i)), ids});
    }
  }

  // The point nearest p on the CAD edges that bound every face of `around` (two or more;
  // in an assembly an edge may bound three or four). nullopt when no edge bounds them all
  // (p is at a CAD vertex), or when OpenCASCADE fails (p then stays on the BRepMesh
  // triangulation, within the deflection).
  std::optional<geometry::Vec3> onto(const std::set<int>& around, const geometry::Vec3& p) const {
    if (around.size() < 2) return std::nullopt;
    const auto it = by_pair_.find({*around.begin(), *std::next(around.begin())});
    if (it == by_pair_.end()) return std::nullopt;
    const gp_Pnt q(p.x, p.y, p.z);
    double best = HUGE_VAL;
    gp_Pnt best_point = q;
    bool on_edge = false;
    try {
      for (const auto& [edge, of] : it->second) {
        if (!std::includes(of.begin(), of.end(), around.begin(), around.end())) continue;
        on_edge = true;
        TopLoc_Location loc;
        double first, last;
        const Handle(Geom_Curve) curve = BRep_Tool::Curve(edge, loc, first, last);
        if (curve.IsNull()) continue;
        GeomAPI_ProjectPointOnCurve proj(q.Transformed(loc.Transformation().Inverted()), curve, first, last);
        if (proj.NbPoints() > 0 && proj.LowerDistance() < best) {
          best = proj.LowerDistance();
          best_point = proj.NearestPoint().Transformed(loc.Transformation());
        }
      }
    } catch (const Standard_Failure&) {
      return std::nullopt;
    }
    if (!on_edge) return std::nullopt;
    return geometry::Vec3{best_point.X(), best_point.Y(), best_point.Z()};
  }

 private:
  std::map<std::pair<int, int>, std::vector<std::pair<TopoDS_Edge, std::set<int>>>> by_pair_;
};

// Puts every point back on its exact CAD geometry: a point inside one face onto the face's
// surface, a point on the border of faces that one CAD edge bounds (two, or in an assembly
// also three or four) onto that edge; other points (CAD vertices) stay.
void project_onto_cad(FaceProjector& projector, const EdgeProjector& edges, geometry::SurfaceMesh& mesh) {
  std::vector<std::set<int>> around(mesh.points.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (geometry::Index v : mesh.triangles[t]) around[v].insert(mesh.patch[t]);
  for (std::size_t v = 0; v < mesh.points.size(); ++v) {
    if (around[v].size() == 1) {
      if (const auto q = projector.onto(*around[v].begin(), mesh.points[v])) mesh.points[v] = *q;
      continue;
    }
    if (const auto q = edges.onto(around[v], mesh.points[v])) mesh.points[v] = *q;
  }
}

// A BRepMesh node of a curved face: where it is, the smaller principal radius of
// curvature there, and a third of the area of its triangles.
struct CurvatureNode {
  geometry::Vec3 point;
  double radius = 0.0, weight = 0.0;
};

// Samples the curvature of `face` over its BRepMesh triangles `tri` (with their
// parameters): at a barycentric grid in each triangle's parameter triangle, fine enough that
// no two samples are `spacing` apart (BRepMesh covers a cylinder with strips as long as
// the cylinder, whose corners alone would leave its middle unsampled), up to 32 by 32.
void sample_curvature(const TopoDS_Face& face, const Poly_Triangulation& tri, double spacing,
                      std::vector<CurvatureNode>& out) {
  const BRepAdaptor_Surface surface(face);
  BRepLProp_SLProps props(surface, 2, Precision::Confusion());
  for (int t = 1; t <= tri.NbTriangles(); ++t) {
    int a, b, c;
    tri.Triangle(t).Get(a, b, c);
    const gp_Pnt &pa = tri.Node(a), &pb = tri.Node(b), &pc = tri.Node(c);
    const double area = 0.5 * gp_Vec(pa, pb).Crossed(gp_Vec(pa, pc)).Magnitude();
    const double longest = std::max({pa.Distance(pb), pb.Distance(pc), pc.Distance(pa)});
    const int n = std::clamp(static_cast<int>(std::ceil(longest / spacing)), 1, 32);
    const gp_Pnt2d ua = tri.UVNode(a), ub = tri.UVNode(b), uc = tri.UVNode(c);
    const double weight = area / ((n + 1) * (n + 2) / 2);
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const double wa = static_cast<double>(n - i - j) / n, wb = static_cast<double>(i) / n,
                     wc = static_cast<double>(j) / n;
        props.SetParameters(wa * ua.X() + wb * ub.X() + wc * uc.X(), wa * ua.Y() + wb * ub.Y() + wc * uc.Y());
        if (!props.IsCurvatureDefined()) continue;
        const double k = std::max(std::fabs(props.MaxCurvature()), std::fabs(props.MinCurvature()));
        if (!(k > 0.0)) continue;
        const gp_Pnt q = props.Value().Transformed(face.Location().Transformation());
        out.push_back({{q.X(), q.Y(), q.Z()}, 1.0 / k, weight});
      }
  }
}

// The size each node's curvature allows, h <= R angle (Curvature) and h <= sqrt(8 R d)
// (Deflection: a chord of length h sags h^2 / (8 R) from its circle), as samples where it is
// below the node's face target; and each curved face's remeshing target lowered to the
// allowed size at its area-weighted median (a face of one radius gets that radius's size; a
// B-spline face with a tight spot keeps the size of most of its area, and the field refines
// around the spot). `min_size` bounds every sample from below.
std::vector<SizeSample> curvature_samples(const std::map<geometry::Index, std::vector<CurvatureNode>>& face_nodes,
                                          const std::function<double(geometry::Index)>& face_target, double angle,
                                          double deflection, double min_size,
                                          std::map<geometry::Index, double>& patch_size) {
  std::vector<SizeSample> samples;
  for (const auto& [face, nodes] : face_nodes) {
    const double target = face_target(face);
    std::vector<std::pair<double, double>> allowed;  // (size, area)
    double total = 0.0;
    for (const CurvatureNode& n : nodes) {
      const double by_angle = n.radius * angle, by_chord = std::sqrt(8.0 * n.radius * deflection);
      const double h = std::max(std::min(by_angle, by_chord), min_size);
      allowed.push_back({std::min(h, target), n.weight});
      total += n.weight;
      if (h < target)
        samples.push_back({n.point, h, by_angle <= by_chord ? SizeRule::Curvature : SizeRule::Deflection});
    }
    std::sort(allowed.begin(), allowed.end());
    double sum = 0.0;
    for (const auto& [h, weight] : allowed) {
      sum += weight;
      if (sum >= 0.5 * total) {
        patch_size[face] = std::min(patch_size[face], h);
        break;
      }
    }
  }
  return samples;
}

// Lowers the target of every patch of `remeshed` over most of whose area (the
// area-weighted median of its triangles' centroids) the field asks for less than 0.7 of it,
// to what the field asks there. Returns whether a target changed.
bool lower_targets(const geometry::SurfaceMesh& remeshed, const GradedSizes& field,
                   std::map<geometry::Index, double>& patch_size) {
  std::map<geometry::Index, std::vector<std::pair<double, double>>> by_patch;  // (size asked, area)
  for (geometry::Index t = 0; t < remeshed.nb_triangles(); ++t) {
    const geometry::Triangle& f = remeshed.triangles[t];
    const geometry::Vec3 &a = remeshed.points[f[0]], &b = remeshed.points[f[1]], &c = remeshed.points[f[2]];
    by_patch[remeshed.patch[t]].push_back(
        {field.at((1.0 / 3.0) * (a + b + c)).first, 0.5 * geometry::norm(geometry::cross(b - a, c - a))});
  }
  bool changed = false;
  for (auto& [patch, asked] : by_patch) {
    double total = 0.0;
    for (const auto& [h, area] : asked) total += area;
    std::sort(asked.begin(), asked.end());
    double sum = 0.0;
    for (const auto& [h, area] : asked) {
      sum += area;
      if (sum < 0.5 * total) continue;
      double& target = patch_size[patch];
      if (h < 0.7 * target) {
        target = h;
        changed = true;
      }
      break;
    }
  }
  return changed;
}

// Per CAD face: the triangles, the count the plain target would give (the face's area over
// that of an equilateral triangle of the target's edge), and which rule made each triangle:
// the field's rule (or the size function's) where they ask for less than 3/4 of the target
// at its centroid, else Border where the triangle is finer than 3/4 of what is asked (graded
// from short CAD edges and small faces), else Size.
TriangulationReport sizing_report(const geometry::SurfaceMesh& mesh,
                                  const std::function<double(geometry::Index)>& face_target, const GradedSizes& field,
                                  const std::function<double(const geometry::Vec3&)>& size_function) {
  TriangulationReport report;
  std::map<geometry::Index, FaceSizing> faces;
  for (geometry::Index t = 0; t < mesh.nb_triangles(); ++t) {
    const geometry::Triangle& f = mesh.triangles[t];
    const geometry::Vec3 &a = mesh.points[f[0]], &b = mesh.points[f[1]], &c = mesh.points[f[2]];
    const geometry::Vec3 centre = (1.0 / 3.0) * (a + b + c);
    const double target = face_target(mesh.patch[t]);
    const double area = 0.5 * geometry::norm(geometry::cross(b - a, c - a));
    const double edge = (geometry::distance(a, b) + geometry::distance(b, c) + geometry::distance(c, a)) / 3.0;
    std::pair<double, SizeRule> asked =
        field.empty() ? std::pair<double, SizeRule>{HUGE_VAL, SizeRule::Size} : field.at(centre);
    if (size_function) {
      const double h = size_function(centre);
      if (h < asked.first) asked = {h, SizeRule::SizeFunction};
    }
    SizeRule rule = SizeRule::Size;
    const double wanted = std::min(asked.first, target);
    if (asked.first < 0.75 * target) rule = asked.second;
    if (edge < 0.75 * wanted) rule = SizeRule::Border;
    FaceSizing& face = faces[mesh.patch[t]];
    face.face = static_cast<int>(mesh.patch[t]);
    face.target = target;
    ++face.triangles;
    face.plain_triangles += area / (std::sqrt(3.0) / 4.0 * target * target);
    ++face.by_rule[size_rule_name(rule)];
  }
  for (auto& [id, face] : faces) {
    report.triangles += face.triangles;
    report.plain_triangles += face.plain_triangles;
    for (const auto& [rule, count] : face.by_rule) report.by_rule[rule] += count;
    report.faces.push_back(std::move(face));
  }
  return report;
}

// Two CAD faces whose triangles cross, and a point where they do.
struct CrossingFaces {
  int a = 0, b = 0;
  geometry::Vec3 point;
};

// The pairs of faces with crossing triangles in `mesh` by its surface::check, by face pair.
std::vector<CrossingFaces> crossing_faces(const geometry::SurfaceMesh& mesh, const geometry::SurfaceCheck& checked) {
  std::map<std::pair<int, int>, geometry::Vec3> pairs;
  for (const geometry::SurfaceDefect& d : checked.defects) {
    if (d.kind != geometry::SurfaceDefectKind::SelfIntersection) continue;
    const int a = static_cast<int>(mesh.patch[d.triangle]), b = static_cast<int>(mesh.patch[d.other]);
    const geometry::Triangle& f = mesh.triangles[d.triangle];
    pairs.try_emplace({std::min(a, b), std::max(a, b)},
                      (1.0 / 3.0) * (mesh.points[f[0]] + mesh.points[f[1]] + mesh.points[f[2]]));
  }
  std::vector<CrossingFaces> out;
  for (const auto& [ab, p] : pairs) out.push_back({ab.first, ab.second, p});
  return out;
}

// "CAD face 13 "name" (cylinder)".
std::string describe_face(const TopoDS_Shape& shape, const CadInfo& info, int id) {
  static const char* const types[] = {"plane",
                                      "cylinder",
                                      "cone",
                                      "sphere",
                                      "torus",
                                      "Bezier surface",
                                      "B-spline surface",
                                      "surface of revolution",
                                      "extrusion",
                                      "offset surface",
                                      "surface"};
  TopTools_IndexedMapOfShape faces;
  TopExp::MapShapes(shape, TopAbs_FACE, faces);
  std::string out = "CAD face " + std::to_string(id);
  if (const auto it = info.face_names.find(id); it != info.face_names.end()) out += " \"" + it->second + "\"";
  if (id >= 1 && id <= faces.Extent()) {
    try {
      const int type = static_cast<int>(BRepAdaptor_Surface(TopoDS::Face(faces(id))).GetType());
      out += std::string(" (") + types[std::clamp(type, 0, 10)] + ")";
    } catch (const Standard_Failure&) {
    }
  }
  return out;
}

std::string describe_crossings(const TopoDS_Shape& shape, const CadInfo& info,
                               const std::vector<CrossingFaces>& crossings) {
  std::string out = "the triangles of ";
  for (std::size_t k = 0; k < crossings.size() && k < 3; ++k) {
    const CrossingFaces& c = crossings[k];
    char at[96];
    std::snprintf(at, sizeof at, " near (%g, %g, %g)", c.point.x, c.point.y, c.point.z);
    out += (k ? "; " : "") + describe_face(shape, info, c.a) +
           (c.a == c.b ? " cross each other" : " and " + describe_face(shape, info, c.b) + " cross") + at;
  }
  if (crossings.size() > 3) out += "; and " + std::to_string(crossings.size() - 3) + " more pairs of faces";
  return out + ", after remeshing them three times finer (a thin wall or a gap tighter than the deflection?)";
}

}  // namespace

geometry::SurfaceMesh triangulate(const CadModel& model, const TriangulationParams& params,
                                  TriangulationReport* report) {
  silence_occt();
  // Seconds by step, summed over the rounds (reported in that order).
  std::vector<std::pair<std::string, double>> seconds;
  const auto timed = [&seconds](const char* step, auto&& work) {
    const auto t0 = std::chrono::steady_clock::now();
    struct Lap {  // (also when `work` throws: the caller sees no report then anyway)
      std::vector<std::pair<std::string, double>>& seconds;
      const char* step;
      std::chrono::steady_clock::time_point t0;
      ~Lap() {
        const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        auto it = std::find_if(seconds.begin(), seconds.end(), [&](const auto& s) { return s.first == step; });
        if (it == seconds.end())
          seconds.emplace_back(step, dt);
        else
          it->second += dt;
      }
    } lap{seconds, step, t0};
    return work();
  };
  const CadInfo& info = model.info();
  const TopoDS_Shape& shape = model.impl().shape;
  double size = params.size > 0 ? params.size : info.box.diagonal() / 25.0;
  if (params.max_size > 0) size = std::min(size, params.max_size);
  if (params.min_size > 0) size = std::max(size, params.min_size);
  // The default chord deviation: a tenth of the size, and for BRepMesh's triangles as they
  // are no more than 0.008 V / A, for which their volume is within about 0.3% of the
  // model's (the error is about a third of the deviation times the area). Remeshing sizes
  // its faces by that bound itself; it starts from the coarser BRepMesh (given the finer,
  // it left thinner triangles where the demo bracket's fillet meets its sides tangentially:
  // 20 tets below alpha 0.1 after improvement instead of 4).
  // The chord deviation is absolute: the user's, or a tenth of the size (a stated rule,
  // reported with the sizes it made; never a fraction of the model's V / A).
  const double deflection = params.deflection > 0 ? params.deflection : size / 10.0;
  for (const auto& [id, h] : params.face_sizes) {
    if (id < 1 || id > info.faces)
      throw Error(ErrorCode::InvalidArgument, info.path + ": face_sizes names CAD face " + std::to_string(id) +
                                                  ", but the model's faces are 1 to " + std::to_string(info.faces));
    if (!(std::isfinite(h) && h > 0.0))
      throw Error(ErrorCode::InvalidArgument,
                  info.path + ": the size of CAD face " + std::to_string(id) + " must be a positive number");
  }
  // Each face's target: its face_sizes entry or the size, within min / max size.
  const auto face_target = [&](geometry::Index id) {
    const auto it = params.face_sizes.find(static_cast<int>(id));
    double h = it != params.face_sizes.end() ? it->second : size;
    if (params.min_size > 0) h = std::max(h, params.min_size);
    if (params.max_size > 0) h = std::min(h, params.max_size);
    return h;
  };
  geometry::SurfaceMesh mesh;
  std::vector<int> owner;  // per triangle: the solid whose shell it belongs to
  std::map<geometry::Index, std::vector<CurvatureNode>> face_nodes;  // BRepMesh nodes on curved faces
  std::set<geometry::Index> planar_faces;                            // meshed in their planes
  std::map<geometry::Index, Cylinder> cylinder_faces;                // meshed unrolled
  try {
    const FaultsAsExceptions faults;  // (put back when the block ends, before any catch)
    OCC_CATCH_SIGNALS
    // BRepMesh keeps a triangulation the faces already hold when it is finer than asked:
    // drop it, so that a model triangulated before (with other options) gives what a fresh
    // one would.
    BRepTools::Clean(shape);
    const bool meshed = timed("BRepMesh", [&] {
      // (Remeshing refines by the curvature rule itself, borders included: BRepMesh only
      // starts it. Its curves turn by half the angle asked per segment, a circle at 30 degrees
      // in 24; at twice the angle they turn by the angle the rule allows, and the borders no
      // longer grade their faces twice finer than asked.)
      const double angle = (params.remesh ? BREPMESH_ANGLE_FACTOR : 1.0) * params.angle_deg * M_PI / 180.0;
      return BRepMesh_IncrementalMesh(shape, deflection, false, std::min(angle, M_PI / 2), false).IsDone();
    });
    if (!meshed) throw Error(ErrorCode::MeshingFailed, info.path + ": BRepMesh failed");
    TopTools_IndexedMapOfShape faces, edges, vertices;
    TopExp::MapShapes(shape, TopAbs_FACE, faces);
    TopExp::MapShapes(shape, TopAbs_EDGE, edges);
    TopExp::MapShapes(shape, TopAbs_VERTEX, vertices);
    // Patch names: the face's name, numbered when several faces share it (x_min_1,
    // x_min_2), so that every patch has a set of its own in the outputs.
    std::vector<std::string> patch_name(faces.Extent() + 1);
    std::map<std::string, int> uses, seen;
    for (const auto& [id, name] : info.face_names) ++uses[name];
    for (int fi = 1; fi <= faces.Extent(); ++fi) {
      const auto it = info.face_names.find(fi);
      if (it == info.face_names.end())
        patch_name[fi] = "face_" + std::to_string(fi);
      else
        patch_name[fi] = uses[it->second] > 1 ? it->second + "_" + std::to_string(++seen[it->second]) : it->second;
    }
    // A face of two solids (an interface of an assembly, see join_touching_solids) is
    // triangulated once and enters the surface twice, wound outward from each solid.
    // (solid, the face's orientation in it), for the solids that have each face
    std::vector<std::vector<std::pair<int, TopAbs_Orientation>>> solids_of_face(faces.Extent() + 1);
    int solid_index = 0;
    for (TopExp_Explorer solid(shape, TopAbs_SOLID); solid.More(); solid.Next(), ++solid_index) {
      TopTools_IndexedMapOfShape own;
      TopExp::MapShapes(solid.Current(), TopAbs_FACE, own);
      for (int k = 1; k <= own.Extent(); ++k) {
        const int fi = faces.FindIndex(own(k));
        solids_of_face[fi].push_back({solid_index, own(k).Orientation()});
        if (solids_of_face[fi].size() > 2)
          throw Error(ErrorCode::FileFormat,
                      info.path + ": CAD face " + std::to_string(fi) + " belongs to more than two solids");
      }
    }
    std::vector<geometry::Index> vertex_id(vertices.Extent() + 1, geometry::NO_INDEX);
    std::vector<std::vector<geometry::Index>> edge_ids(edges.Extent() + 1);  // global ids along each edge
    for (int fi = 1; fi <= faces.Extent(); ++fi) {
      const TopoDS_Face face = TopoDS::Face(faces(fi));
      TopLoc_Location loc;
      const Handle(Poly_Triangulation) tri = BRep_Tool::Triangulation(face, loc);
      if (tri.IsNull())
        throw Error(ErrorCode::MeshingFailed, info.path + ": BRepMesh left CAD face " + std::to_string(fi) + " empty");
      const gp_Trsf trsf = loc.Transformation();
      std::vector<geometry::Index> local(tri->NbNodes() + 1, geometry::NO_INDEX);
      // Nodes on the face's edges take the ids of the edge (and of its end vertices).
      for (TopExp_Explorer ex(face, TopAbs_EDGE); ex.More(); ex.Next()) {
        const TopoDS_Edge& edge = TopoDS::Edge(ex.Current());
        const int ei = edges.FindIndex(edge);
        const Handle(Poly_PolygonOnTriangulation) poly = BRep_Tool::PolygonOnTriangulation(edge, tri, loc);
        if (poly.IsNull()) continue;
        const TColStd_Array1OfInteger& nodes = poly->Nodes();
        const int n = nodes.Length();
        auto& ids = edge_ids[ei];
        TopoDS_Vertex first, last;
        TopExp::Vertices(edge, first, last);
        if (ids.empty()) {
          ids.assign(n, geometry::NO_INDEX);
          const int vf = vertices.FindIndex(first), vl = vertices.FindIndex(last);
          for (int k = 0; k < n; ++k) {
            const int node = nodes(nodes.Lower() + k);
            geometry::Index* vertex = k == 0 ? &vertex_id[vf] : (k == n - 1 ? &vertex_id[vl] : nullptr);
            if (vertex && *vertex != geometry::NO_INDEX) {
              ids[k] = *vertex;
            } else {
              const gp_Pnt q = tri->Node(node).Transformed(trsf);
              ids[k] = mesh.nb_points();
              mesh.points.push_back({q.X(), q.Y(), q.Z()});
              if (vertex) *vertex = ids[k];
            }
          }
        }
        if (static_cast<int>(ids.size()) != n)
          throw Error(ErrorCode::MeshingFailed,
                      info.path + ": CAD edge " + std::to_string(ei) + " is discretised differently on its two faces");
        for (int k = 0; k < n; ++k) local[nodes(nodes.Lower() + k)] = ids[k];
      }
      for (int i = 1; i <= tri->NbNodes(); ++i)
        if (local[i] == geometry::NO_INDEX) {
          const gp_Pnt q = tri->Node(i).Transformed(trsf);
          local[i] = mesh.nb_points();
          mesh.points.push_back({q.X(), q.Y(), q.Z()});
        }
      if (params.remesh && tri->HasUVNodes()) sample_curvature(face, *tri, 0.5 * face_target(fi), face_nodes[fi]);
      if (params.remesh) {
        const BRepAdaptor_Surface surface(face, false);
        if (surface.GetType() == GeomAbs_Plane) planar_faces.insert(fi);
        if (surface.GetType() == GeomAbs_Cylinder) {
          const gp_Cylinder c = surface.Cylinder();
          const gp_Pnt o = c.Location();
          const gp_Dir d = c.Axis().Direction();
          cylinder_faces[fi] = {{o.X(), o.Y(), o.Z()}, {d.X(), d.Y(), d.Z()}, c.Radius()};
        }
      }
      const bool reversed = face.Orientation() == TopAbs_REVERSED;
      const std::size_t first_triangle = mesh.triangles.size();
      // The solid the triangles as wound here bound (the one that has the face as the map
      // does), and the other one, for the reversed copy.
      const auto& of = solids_of_face[fi];
      const int own_solid =
          of.empty() ? 0 : (of.size() == 2 && of[1].second == face.Orientation() ? of[1].first : of[0].first);
      const int other_solid = of.size() == 2 ? (own_solid == of[0].first ? of[1].first : of[0].first) : own_solid;
      for (int t = 1; t <= tri->NbTriangles(); ++t) {
        int a, b, c;
        tri->Triangle(t).Get(a, b, c);
        geometry::Triangle f{local[a], local[b], local[c]};
        if (reversed) std::swap(f[1], f[2]);
        if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) continue;  // collapsed on a degenerate edge
        mesh.triangles.push_back(f);
        mesh.patch.push_back(fi);
        mesh.patch_names[fi] = patch_name[fi];
        owner.push_back(own_solid);
      }
      if (of.size() == 2) {
        const std::size_t end = mesh.triangles.size();
        for (std::size_t t = first_triangle; t < end; ++t) {
          const geometry::Triangle& f = mesh.triangles[t];
          mesh.triangles.push_back({f[0], f[2], f[1]});
          mesh.patch.push_back(fi);
          owner.push_back(other_solid);
        }
      }
    }
  } catch (const OSD_Signal& e) {
    throw Error(ErrorCode::MeshingFailed, info.path + ": BRepMesh faulted on it (" +
                                              std::string(e.DynamicType()->Name()) + ": " + e.GetMessageString() + ")");
  } catch (const Standard_Failure& e) {
    throw Error(ErrorCode::MeshingFailed, info.path + ": BRepMesh failed: " + e.GetMessageString());
  }
  // Solid by solid (a shared face's second copy moves to its solid), so that the volume
  // mesh numbers its regions as the solids.
  if (!std::is_sorted(owner.begin(), owner.end())) {
    std::vector<std::size_t> order(owner.size());
    for (std::size_t t = 0; t < order.size(); ++t) order[t] = t;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return owner[a] < owner[b]; });
    geometry::SurfaceMesh sorted = mesh;
    std::vector<int> sorted_owner(owner.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
      sorted.triangles[k] = mesh.triangles[order[k]];
      sorted.patch[k] = mesh.patch[order[k]];
      sorted_owner[k] = owner[order[k]];
    }
    mesh = std::move(sorted);
    owner = std::move(sorted_owner);
  }
  if (!params.remesh) {
    if (report) {
      *report = sizing_report(
          mesh, [&](geometry::Index) { return size; }, {}, params.size_function);
      report->seconds = seconds;
    }
    return mesh;
  }
  // Step 1: each face's target, and the curvature samples of curved faces.
  const double grading = params.grading > 0 ? params.grading : 0.3;
  std::map<geometry::Index, double> patch_size;
  for (geometry::Index t = 0; t < mesh.nb_triangles(); ++t) patch_size[mesh.patch[t]] = face_target(mesh.patch[t]);
  std::vector<SizeSample> samples = curvature_samples(face_nodes, face_target, params.angle_deg * M_PI / 180.0,
                                                      deflection, params.min_size, patch_size);
  // Step 2: remesh each face to its target (CGAL), then lower the target of faces whose
  // thin walls ask for finer over most of their area and remesh again.
  const bool assembly = [&] {
    const geometry::SurfaceCheck shells = geometry::check_closed_surface(mesh);
    return shells.interface_pairs > 0 || shells.shared_edges > 0;
  }();
  std::optional<geometry::SurfaceMesh> first;  // the remeshing, when the targets stay
  if (!assembly) {
    first = timed("remesh", [&] { return remesh_patches(mesh, size, patch_size, planar_faces, cylinder_faces); });
    std::vector<SizeSample> walls = timed(
        "thin walls", [&] { return thin_wall_samples(*first, [&](geometry::Index p) { return patch_size[p]; }); });
    for (SizeSample& w : walls) w.size = std::max(w.size, params.min_size);
    if (!walls.empty()) {
      samples.insert(samples.end(), walls.begin(), walls.end());
      if (lower_targets(*first, GradedSizes(samples, grading), patch_size)) first.reset();
    }
  }
  const GradedSizes field(std::move(samples), grading);
  // Step 3: the size function of the cleanup: the field, and the user's (crack fronts).
  const auto size_at = [&](const geometry::Vec3& x) {
    const double h = field.empty() ? HUGE_VAL : field.at(x).first;
    return params.size_function ? std::min(h, params.size_function(x)) : h;
  };
  const SizeFunction cleanup_size = field.empty() && !params.size_function ? SizeFunction{} : SizeFunction(size_at);
  FaceProjector projector(shape);
  const EdgeProjector edges(shape, projector.faces());
  // A point off the face's domain has no place on it; where OpenCASCADE fails, the point
  // stays (on the BRepMesh facets, within the deflection).
  const auto onto_face = [&](geometry::Index face, const geometry::Vec3& p) -> std::optional<geometry::Vec3> {
    bool outside = false;
    const auto q = projector.onto(static_cast<int>(face), p, &outside);
    if (outside) return std::nullopt;
    return q.value_or(p);
  };
  // Onto the CAD geometry before the cleanup as well as after: a border point can move by
  // the sag of BRepMesh's chords of its CAD edge (0.08 on the rim of a screw's head), more
  // than the small triangles beside a finely meshed neighbour face can take unfolded; the
  // cleanup then sees, and mends, what the projection did to their angles. Points the
  // cleanup makes or moves inside a face go onto the face at once, so that its angle
  // decisions see the surface (midpoints of chords across a small cylinder lie far inside it).
  const auto project_and_clean = [&](geometry::SurfaceMesh& m, CleanupOptions options) {
    options.grading = grading;
    timed("cleanup", [&] {
      project_onto_cad(projector, edges, m);
      clean_up_triangles(m, patch_size, size, onto_face, options);
      project_onto_cad(projector, edges, m);
    });
  };
  // Step 4: remesh (an assembly, with shared faces or edges and so no single closed
  // manifold, solid by solid), grade and clean up on the CAD.
  const auto remesh_and_clean = [&]() {
    if (assembly)
      return remesh_assembly(
          mesh, owner, size, patch_size, [&](geometry::SurfaceMesh& m) { project_onto_cad(projector, edges, m); },
          [&](geometry::SurfaceMesh& shell, const std::set<geometry::Index>& frozen) {
            CleanupOptions options;
            options.frozen = frozen;
            options.size_at = cleanup_size;
            options.keep_unused_points = true;  // remesh_assembly follows the points by their ids
            // (No caps snapped onto borders: another solid may have the same border.)
            project_and_clean(shell, options);
          });
    geometry::SurfaceMesh m =
        first ? std::move(*first)
              : timed("remesh", [&] { return remesh_patches(mesh, size, patch_size, planar_faces, cylinder_faces); });
    first.reset();
    CleanupOptions options;
    options.size_at = cleanup_size;
    options.onto_border = [&](geometry::Index a, geometry::Index b, const geometry::Vec3& p) {
      return edges.onto({static_cast<int>(a), static_cast<int>(b)}, p);
    };
    project_and_clean(m, options);
    return m;
  };
  // Step 5: no crossing triangles handed on. Where two faces' triangles cross (a thin wall,
  // a tight gap, a cap over a curved border), both faces are remeshed finer, up to three
  // times; then the faces are named.
  geometry::SurfaceMesh remeshed;
  geometry::SurfaceCheck checked;
  for (int round = 0;; ++round) {
    remeshed = remesh_and_clean();
    checked = timed("crossings", [&] { return check(remeshed); });
    const std::vector<CrossingFaces> crossings = crossing_faces(remeshed, checked);
    if (crossings.empty()) break;
    if (round == 3)
      throw Error(ErrorCode::MeshingFailed, info.path + ": " + describe_crossings(shape, info, crossings));
    std::set<int> finer;
    for (const CrossingFaces& c : crossings) finer.insert({c.a, c.b});
    for (const int face : finer) patch_size[face] *= 0.7;
  }
  if (report) {
    *report = sizing_report(remeshed, face_target, field, params.size_function);
    report->seconds = seconds;
    report->check = std::move(checked);
    report->sharp_edges = sharp_edges(remeshed, geometry::SHARP_EDGE_DEG);
  }
  return remeshed;
}

}  // namespace crackmesh::surface
