// Writes the project's own CAD sample parts as STEP, made with OpenCASCADE primitives and
// booleans: make_cad_samples OUTDIR
//   bracket.step  an L-bracket (base 80 x 40 x 10, wall 10 x 40 x 50) with a 6 mm fillet on the
//                 inner edge and two 10 mm bolt holes through the base
//   housing.step  a flanged housing: a tube (outer radius 20, bore 14, height 40) on a flange
//                 (radius 35, 8 thick) with four 6 mm bolt holes on a 27.5 mm circle
//   gear.step     a gear portion: a 60 degree sector of a rim (radii 40 to 50, 12 thick) with
//                 three trapezoidal teeth (8 high, 7 wide at the root, 3 at the tip, a 1 mm
//                 fillet at each tooth root), where tooth-root cracks start
//   hub.step      a hub portion: a half hub (radius 25, bore 10, 30 long) with a keyway
//                 (6 wide, 3 deep) in the bore and a half flange (radius 45, 8 thick) with two
//                 8 mm holes
//   joint.step    an assembly of four solids in contact, not fused: a plate 60 x 40 x 6, on
//                 it a block 20 x 20 x 15 and a pin (radius 5, 15 high), and a second block
//                 10 x 10 x 10 on the plate that touches the first along a vertical edge
// With --bad OUTDIR it writes instead inputs that must be refused (the first unless
// fragmented or fused, see surface::AssemblyMode):
//   overlapping_boxes.step  two boxes sharing a volume
//   wire_only.step          a closed polygon wire, no face
//   open_box.step           five faces of a box (an open shell no healing closes)
//   flat_solid.step         a box whose void is the box itself (zero volume)
//   faulting.step           a box whose DIRECTION entities have no ratios ("$"), on which
//                           OpenCASCADE 7.6's STEP reader faults (a null dereference in
//                           StepGeom_Direction::NbDirectionRatios)
// With --units OUTDIR it writes a box 10 x 20 x 30 in other length units:
//   box_m.step   the numbers 10, 20, 30 in metres
//   box_in.igs   the box of 10 x 20 x 30 mm, written in inches
#include <BRepAdaptor_Curve.hxx>
#include <BRepAlgoAPI_Cut.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakePolygon.hxx>
#include <BRepFilletAPI_MakeFillet.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <BRep_Builder.hxx>
#include <GeomAbs_CurveType.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Writer.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_SequenceOfPrinters.hxx>
#include <STEPControl_Writer.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shell.hxx>
#include <TopoDS_Solid.hxx>
#include <TopoDS_Wire.hxx>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <gp_Ax2.hxx>
#include <iostream>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cad_writer.h"

namespace {

using crackmesh::samples::write_step;

TopoDS_Shape cylinder(double x, double y, double z, double r, double h) {
  return BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(x, y, z), gp_Dir(0, 0, 1)), r, h).Shape();
}

TopoDS_Shape bracket() {
  TopoDS_Shape base = BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), 80, 40, 10).Shape();
  TopoDS_Shape wall = BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), 10, 40, 60).Shape();
  TopoDS_Shape body = BRepAlgoAPI_Fuse(base, wall).Shape();
  // Fillet the inner re-entrant edge along y at x = 10, z = 10.
  BRepFilletAPI_MakeFillet fillet(body);
  for (TopExp_Explorer ex(body, TopAbs_EDGE); ex.More(); ex.Next()) {
    const TopoDS_Edge& e = TopoDS::Edge(ex.Current());
    BRepAdaptor_Curve c(e);
    const gp_Pnt a = c.Value(c.FirstParameter()), b = c.Value(c.LastParameter());
    if (std::fabs(a.X() - 10) < 1e-9 && std::fabs(b.X() - 10) < 1e-9 && std::fabs(a.Z() - 10) < 1e-9 &&
        std::fabs(b.Z() - 10) < 1e-9 && std::fabs(a.Y() - b.Y()) > 39)
      fillet.Add(6.0, e);
  }
  body = fillet.Shape();
  body = BRepAlgoAPI_Cut(body, cylinder(45, 20, -1, 5, 12)).Shape();
  body = BRepAlgoAPI_Cut(body, cylinder(65, 20, -1, 5, 12)).Shape();
  return body;
}

TopoDS_Shape housing() {
  TopoDS_Shape body = BRepAlgoAPI_Fuse(cylinder(0, 0, 0, 35, 8), cylinder(0, 0, 0, 20, 40)).Shape();
  body = BRepAlgoAPI_Cut(body, cylinder(0, 0, -1, 14, 42)).Shape();
  for (int k = 0; k < 4; ++k) {
    const double t = M_PI / 4 + k * M_PI / 2;
    body = BRepAlgoAPI_Cut(body, cylinder(27.5 * std::cos(t), 27.5 * std::sin(t), -1, 3, 10)).Shape();
  }
  return body;
}

// A prism of height h along z over the polygon (x, y) pairs, base at z = z0.
TopoDS_Shape prism(const std::vector<std::pair<double, double>>& polygon, double z0, double h) {
  BRepBuilderAPI_MakePolygon wire;
  for (const auto& [x, y] : polygon) wire.Add(gp_Pnt(x, y, z0));
  wire.Close();
  const TopoDS_Face face = BRepBuilderAPI_MakeFace(wire.Wire()).Face();
  return BRepPrimAPI_MakePrism(face, gp_Vec(0, 0, h)).Shape();
}

TopoDS_Shape gear() {
  const double r_in = 40, r_root = 50, thick = 12, sector = M_PI / 3;
  // The rim sector: the annulus cut by two half-planes.
  TopoDS_Shape rim = BRepAlgoAPI_Cut(cylinder(0, 0, 0, r_root, thick), cylinder(0, 0, -1, r_in, thick + 2)).Shape();
  const double big = 200;
  rim = BRepAlgoAPI_Cut(rim, prism({{-big, -big}, {big, -big}, {big, 0}, {-big, 0}}, -1, thick + 2)).Shape();
  rim = BRepAlgoAPI_Cut(rim, prism({{0, 0}, {big * std::cos(sector), big * std::sin(sector)}, {-big, big}, {-big, 0}},
                                   -1, thick + 2))
            .Shape();
  // Three teeth on the rim, centred at 10, 30 and 50 degrees.
  for (int k = 0; k < 3; ++k) {
    const double t = (10.0 + 20.0 * k) * M_PI / 180.0;
    const double c = std::cos(t), s = std::sin(t);
    auto at = [&](double radial, double tangential) {
      return std::pair{radial * c - tangential * s, radial * s + tangential * c};
    };
    const TopoDS_Shape tooth =
        prism({at(r_root - 1, -3.5), at(r_root - 1, 3.5), at(r_root + 8, 1.5), at(r_root + 8, -1.5)}, 0, thick);
    rim = BRepAlgoAPI_Fuse(rim, tooth).Shape();
  }
  // Fillets at the tooth roots: the straight edges along z on the root circle.
  BRepFilletAPI_MakeFillet fillet(rim);
  for (TopExp_Explorer ex(rim, TopAbs_EDGE); ex.More(); ex.Next()) {
    const TopoDS_Edge& e = TopoDS::Edge(ex.Current());
    BRepAdaptor_Curve curve(e);
    const gp_Pnt a = curve.Value(curve.FirstParameter()), b = curve.Value(curve.LastParameter());
    const double ra = std::hypot(a.X(), a.Y()), rb = std::hypot(b.X(), b.Y());
    if (curve.GetType() == GeomAbs_Line && std::fabs(ra - r_root) < 1e-6 && std::fabs(rb - r_root) < 1e-6 &&
        std::fabs(std::fabs(a.Z() - b.Z()) - thick) < 1e-6)
      fillet.Add(1.0, e);
  }
  return fillet.Shape();
}

TopoDS_Shape hub() {
  TopoDS_Shape body = BRepAlgoAPI_Fuse(cylinder(0, 0, 0, 45, 8), cylinder(0, 0, 0, 25, 30)).Shape();
  body = BRepAlgoAPI_Cut(body, cylinder(0, 0, -1, 10, 32)).Shape();
  // The keyway: 6 wide, from the bore 3 deep, along the whole length.
  body = BRepAlgoAPI_Cut(body, BRepPrimAPI_MakeBox(gp_Pnt(-3, 9, -1), 6, 4, 32).Shape()).Shape();
  for (double x : {-35.0, 35.0}) body = BRepAlgoAPI_Cut(body, cylinder(x, 20, -1, 4, 10)).Shape();
  // The half with y >= 0 (the keyway and both holes in it).
  return BRepAlgoAPI_Cut(body, BRepPrimAPI_MakeBox(gp_Pnt(-100, -100, -10), 200, 100, 60).Shape()).Shape();
}

TopoDS_Shape compound_of(const std::vector<TopoDS_Shape>& solids) {
  TopoDS_Compound c;
  BRep_Builder b;
  b.MakeCompound(c);
  for (const TopoDS_Shape& s : solids) b.Add(c, s);
  return c;
}

TopoDS_Shape joint() {
  return compound_of({BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), 60, 40, 6).Shape(),
                      BRepPrimAPI_MakeBox(gp_Pnt(10, 10, 6), 20, 20, 15).Shape(), cylinder(45, 20, 6, 5, 15),
                      BRepPrimAPI_MakeBox(gp_Pnt(30, 30, 6), 10, 10, 10).Shape()});
}

TopoDS_Shape wire_only() {
  BRepBuilderAPI_MakePolygon polygon(gp_Pnt(0, 0, 0), gp_Pnt(10, 0, 0), gp_Pnt(10, 10, 0), gp_Pnt(0, 10, 0), true);
  return polygon.Wire();
}

TopoDS_Shape open_box() {
  std::vector<TopoDS_Shape> faces;
  int k = 0;
  for (TopExp_Explorer ex(BRepPrimAPI_MakeBox(10, 10, 10).Shape(), TopAbs_FACE); ex.More(); ex.Next())
    if (k++ != 5) faces.push_back(ex.Current());
  return compound_of(faces);
}

// A box with a void that is the box itself: an outer shell and the same shell reversed.
TopoDS_Shape flat_solid() {
  const TopoDS_Shape box = BRepPrimAPI_MakeBox(10, 10, 10).Shape();
  TopExp_Explorer ex(box, TopAbs_SHELL);
  const TopoDS_Shell shell = TopoDS::Shell(ex.Current());
  TopoDS_Solid solid;
  BRep_Builder builder;
  builder.MakeSolid(solid);
  builder.Add(solid, shell);
  builder.Add(solid, shell.Reversed());
  return solid;
}

// Writes a box as STEP, then its DIRECTIONs' ratios as "$" (unset).
bool write_faulting(const std::filesystem::path& path) {
  if (!write_step(BRepPrimAPI_MakeBox(10, 10, 10).Shape(), path)) return false;
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  in.close();
  const std::string faulting =
      std::regex_replace(text.str(), std::regex(R"(DIRECTION\('([^']*)',\([^)]*\)\))"), "DIRECTION('$1',$$)");
  std::ofstream out(path);
  out << faulting;
  return static_cast<bool>(out);
}

TopoDS_Shape overlapping_boxes() {
  return compound_of({BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), 10, 10, 10).Shape(),
                      BRepPrimAPI_MakeBox(gp_Pnt(5, 5, 5), 10, 10, 10).Shape()});
}

}  // namespace

int main(int argc, char** argv) {
  const bool bad = argc == 3 && std::string(argv[1]) == "--bad";
  const bool units = argc == 3 && std::string(argv[1]) == "--units";
  if (argc != 2 && !bad && !units) {
    std::cerr << "usage: make_cad_samples [--bad | --units] OUTDIR\n";
    return 2;
  }
  const std::filesystem::path dir = argv[argc - 1];
  std::filesystem::create_directories(dir);
  crackmesh::samples::silence_occt();
  try {
    if (units) {
      const TopoDS_Shape box = BRepPrimAPI_MakeBox(10, 20, 30).Shape();
      IGESControl_Controller::Init();
      IGESControl_Writer iges("IN", 1);
      iges.AddShape(box);
      iges.ComputeModel();
      if (!write_step(box, dir / "box_m.step", "M") || !iges.Write((dir / "box_in.igs").string().c_str())) {
        std::cerr << "make_cad_samples: writing failed\n";
        return 1;
      }
      std::cout << "wrote box_m.step and box_in.igs in " << dir.string() << '\n';
      return 0;
    }
    if (bad) {
      if (!write_step(overlapping_boxes(), dir / "overlapping_boxes.step") ||
          !write_step(wire_only(), dir / "wire_only.step") || !write_step(open_box(), dir / "open_box.step") ||
          !write_step(flat_solid(), dir / "flat_solid.step") || !write_faulting(dir / "faulting.step")) {
        std::cerr << "make_cad_samples: writing STEP failed\n";
        return 1;
      }
      std::cout << "wrote overlapping_boxes.step, wire_only.step, open_box.step, flat_solid.step and faulting.step in "
                << dir.string() << '\n';
      return 0;
    }
    if (!write_step(bracket(), dir / "bracket.step") || !write_step(housing(), dir / "housing.step") ||
        !write_step(gear(), dir / "gear.step") || !write_step(hub(), dir / "hub.step") ||
        !write_step(joint(), dir / "joint.step")) {
      std::cerr << "make_cad_samples: writing STEP failed\n";
      return 1;
    }
  } catch (const Standard_Failure& e) {
    std::cerr << "make_cad_samples: OpenCASCADE failed: " << e.GetMessageString() << '\n';
    return 1;
  }
  std::cout << "wrote bracket.step, housing.step, gear.step, hub.step and joint.step in " << dir.string() << '\n';
  return 0;
}
