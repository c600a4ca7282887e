// Writes the project's own CAD sample parts as STEP, made with OpenCASCADE primitives and
// booleans: make_cad_samples OUTDIR
//   bracket.step  an L-bracket (base 80 x 40 x 10, wall 10 x 40 x 50) with a 6 mm fillet on the
//                 inner edge and two 10 mm bolt holes through the base
//   housing.step  a flanged housing: a tube (outer radius 20, bore 14, height 40) on a flange
//                 (radius 35, 8 thick) with four 6 mm bolt holes on a 27.5 mm circle
#include <BRepAlgoAPI_Cut.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepFilletAPI_MakeFillet.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <Interface_Static.hxx>
#include <STEPControl_Writer.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <BRepAdaptor_Curve.hxx>
#include <gp_Ax2.hxx>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>

namespace {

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

bool write(const TopoDS_Shape& shape, const std::filesystem::path& path) {
  STEPControl_Writer writer;
  Interface_Static::SetCVal("write.step.unit", "MM");
  if (writer.Transfer(shape, STEPControl_AsIs) != IFSelect_RetDone) return false;
  return writer.Write(path.string().c_str()) == IFSelect_RetDone;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: make_cad_samples OUTDIR\n";
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  try {
    if (!write(bracket(), dir / "bracket.step") || !write(housing(), dir / "housing.step")) {
      std::cerr << "make_cad_samples: writing STEP failed\n";
      return 1;
    }
  } catch (const Standard_Failure& e) {
    std::cerr << "make_cad_samples: OpenCASCADE failed: " << e.GetMessageString() << '\n';
    return 1;
  }
  std::cout << "wrote " << (dir / "bracket.step").string() << " and " << (dir / "housing.step").string() << '\n';
  return 0;
}
