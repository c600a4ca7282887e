// make_stress_parts OUTDIR: CAD parts that stress the surface stage, made with OpenCASCADE
// (a sibling of make_cad_samples). Sizes are for meshing at the bounding-box diagonal / 25
// (about 2 for the 40 mm parts):
//   thin_floor.step      a 40 x 40 x 10 tray whose floor is 0.1 thick (1/20 of the size)
//   tiny_step.step       a 40 x 30 x 10 block with a step 0.02 high across its top (an edge
//                        1/100 of the size, a sliver face)
//   fillet_chain.step    a 40 x 30 x 10 block with every edge rounded (radius 2): tangent
//                        fillet chains meeting at spherical corners
//   loft.step            a solid lofted through a circle, an ellipse and a smaller circle
//                        (B-spline faces with a seam)
//   sphere.step          a sphere of radius 10 (poles, a seam)
//   cone.step            a cone of radius 10, height 20 (an apex)
//   torus.step           a torus of radii 15 and 4 (periodic both ways)
//   near_coincident.step a block fused with a second whose top lies 1e-4 below the first's
//   knife.step           a prism 10 high over a triangle 20 long and 1 high: a knife edge
//                        where two faces meet at 2.9 degrees inside the solid
//   bracket_m.step       a filleted bracket in metres (0.04 m long)
//   bracket_in.igs       the same bracket in inches
#include <BRepAlgoAPI_Cut.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakePolygon.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepFilletAPI_MakeFillet.hxx>
#include <BRepOffsetAPI_ThruSections.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCone.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRepPrimAPI_MakeTorus.hxx>
#include <GC_MakeCircle.hxx>
#include <GC_MakeEllipse.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Writer.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_SequenceOfPrinters.hxx>
#include <STEPControl_Writer.hxx>
#include <Standard_Failure.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <filesystem>
#include <gp_Ax2.hxx>
#include <gp_Circ.hxx>
#include <gp_Elips.hxx>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "cad_writer.h"

namespace {

using crackmesh::samples::write_step;

TopoDS_Shape box(double x, double y, double z, double dx, double dy, double dz) {
  return BRepPrimAPI_MakeBox(gp_Pnt(x, y, z), dx, dy, dz).Shape();
}

TopoDS_Shape thin_floor() { return BRepAlgoAPI_Cut(box(0, 0, 0, 40, 40, 10), box(3, 3, 0.1, 34, 34, 10)).Shape(); }

TopoDS_Shape tiny_step() { return BRepAlgoAPI_Cut(box(0, 0, 0, 40, 30, 10), box(20, -1, 9.98, 21, 32, 1)).Shape(); }

TopoDS_Shape fillet_chain() {
  const TopoDS_Shape block = box(0, 0, 0, 40, 30, 10);
  BRepFilletAPI_MakeFillet fillet(block);
  for (TopExp_Explorer ex(block, TopAbs_EDGE); ex.More(); ex.Next()) fillet.Add(2.0, TopoDS::Edge(ex.Current()));
  return fillet.Shape();
}

TopoDS_Wire wire_of(const Handle(Geom_Curve) & curve) {
  return BRepBuilderAPI_MakeWire(BRepBuilderAPI_MakeEdge(curve).Edge()).Wire();
}

TopoDS_Shape loft() {
  BRepOffsetAPI_ThruSections sections(true, false);
  sections.AddWire(wire_of(GC_MakeCircle(gp_Ax2(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)), 10.0).Value()));
  sections.AddWire(wire_of(GC_MakeEllipse(gp_Elips(gp_Ax2(gp_Pnt(0, 0, 15), gp_Dir(0, 0, 1)), 14.0, 7.0)).Value()));
  sections.AddWire(wire_of(GC_MakeCircle(gp_Ax2(gp_Pnt(2, 0, 30), gp_Dir(0, 0, 1)), 5.0).Value()));
  sections.Build();
  return sections.Shape();
}

TopoDS_Shape near_coincident() {
  return BRepAlgoAPI_Fuse(box(0, 0, 0, 20, 20, 10), box(15, 5, 0, 20, 10, 10 - 1e-4)).Shape();
}

TopoDS_Shape knife() {
  BRepBuilderAPI_MakePolygon wire(gp_Pnt(0, 0, 0), gp_Pnt(20, 0, 0), gp_Pnt(20, 1, 0), true);
  return BRepPrimAPI_MakePrism(BRepBuilderAPI_MakeFace(wire.Wire()).Face(), gp_Vec(0, 0, 10)).Shape();
}

// An L-bracket 40 x 20 x 30 (model units), 5 thick, its inner edge rounded, with a hole.
TopoDS_Shape bracket(double unit) {
  const TopoDS_Shape l =
      BRepAlgoAPI_Fuse(box(0, 0, 0, 40 * unit, 20 * unit, 5 * unit), box(0, 0, 0, 5 * unit, 20 * unit, 30 * unit))
          .Shape();
  const TopoDS_Shape hole =
      BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(25 * unit, 10 * unit, -1 * unit), gp_Dir(0, 0, 1)), 4 * unit, 7 * unit)
          .Shape();
  return BRepAlgoAPI_Cut(l, hole).Shape();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_stress_parts OUTDIR\n";
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  crackmesh::samples::silence_occt();
  try {
    const std::vector<std::pair<std::string, TopoDS_Shape>> parts = {
        {"thin_floor.step", thin_floor()},
        {"tiny_step.step", tiny_step()},
        {"fillet_chain.step", fillet_chain()},
        {"loft.step", loft()},
        {"sphere.step", BRepPrimAPI_MakeSphere(10.0).Shape()},
        {"cone.step", BRepPrimAPI_MakeCone(10.0, 0.0, 20.0).Shape()},
        {"torus.step", BRepPrimAPI_MakeTorus(15.0, 4.0).Shape()},
        {"near_coincident.step", near_coincident()},
        {"knife.step", knife()}};
    for (const auto& [name, shape] : parts)
      if (!write_step(shape, dir / name)) {
        std::cerr << "make_stress_parts: writing " << name << " failed\n";
        return 1;
      }
    // The bracket in metres: the numbers of a 0.04 m part, written with the metre unit.
    if (!write_step(bracket(0.001), dir / "bracket_m.step", "M")) {
      std::cerr << "make_stress_parts: writing bracket_m.step failed\n";
      return 1;
    }
    IGESControl_Controller::Init();
    IGESControl_Writer iges("IN", 1);
    iges.AddShape(bracket(1.0));
    iges.ComputeModel();
    if (!iges.Write((dir / "bracket_in.igs").string().c_str())) {
      std::cerr << "make_stress_parts: writing bracket_in.igs failed\n";
      return 1;
    }
  } catch (const Standard_Failure& e) {
    std::cerr << "make_stress_parts: OpenCASCADE failed: " << e.GetMessageString() << '\n';
    return 1;
  }
  std::cout << "wrote 10 stress parts in " << dir.string() << '\n';
  return 0;
}
