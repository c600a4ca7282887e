// CAD import and triangulation on the shared corpus (skipped when ../shared/corpus is
// absent): every part imports, triangulates into a closed, manifold, outward surface
// tagged by CAD face, with no self-intersection (CGAL), whose enclosed volume matches the
// CAD volume (BRepGProp). Touching solids of an assembly are the one exception (see below).
#include "crackmesh/surface/cad.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <tuple>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/quality.h"
#include "crackmesh/surface/surface.h"
#include "crackmesh/volume/mesher.h"
#include "crackmesh/volume/validate.h"
#include "test_support.h"

using namespace crackmesh;
namespace fs = std::filesystem;

namespace {
std::vector<fs::path> corpus_parts() {
  std::vector<fs::path> out;
  const fs::path dir = fs::path(CRACKMESH_SHARED_DIR) / "corpus";
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".step" || ext == ".stp") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The chord deviation that puts a triangulation's volume within 0.5% of the model's: the
// volume lost between chords and surface is at most about 2/3 of the deviation times the
// area, so 0.008 V / A gives some 0.3-0.5%. (The default, a tenth of the size, gives what
// the size asks, not a volume.)
double volume_deflection(const surface::CadModel& model) {
  const geometry::SurfaceMesh coarse = surface::triangulate(model);
  double area = 0.0;
  for (const auto& f : coarse.triangles)
    area += 0.5 * geometry::norm(geometry::cross(coarse.points[f[1]] - coarse.points[f[0]],
                                                 coarse.points[f[2]] - coarse.points[f[0]]));
  return 0.008 * model.info().volume / area;
}

// The volume of each region of `tets`, by region id.
std::vector<double> region_volumes(const geometry::TetMesh& tets) {
  std::vector<double> out;
  for (geometry::Index t = 0; t < tets.nb_tets(); ++t) {
    const auto& k = tets.tets[t];
    if (static_cast<std::size_t>(tets.region[t]) >= out.size()) out.resize(tets.region[t] + 1, 0.0);
    out[tets.region[t]] +=
        geometry::signed_volume(tets.points[k[0]], tets.points[k[1]], tets.points[k[2]], tets.points[k[3]]);
  }
  return out;
}

}  // namespace

TEST(Cad, CorpusPartsTriangulateWatertight) {
  const auto parts = corpus_parts();
  if (parts.empty()) GTEST_SKIP() << "no ../shared/corpus";
  for (const auto& part : parts) {
    SCOPED_TRACE(part.filename().string());
    const surface::CadModel model = surface::import_cad(part);
    const surface::CadInfo& info = model.info();
    EXPECT_GE(info.solids, 1);
    EXPECT_GT(info.volume, 0.0);
    surface::TriangulationParams params;
    params.deflection = volume_deflection(model);
    const geometry::SurfaceMesh mesh = surface::triangulate(model, params);
    const geometry::SurfaceCheck check = surface::check(mesh);
    EXPECT_TRUE(check.ok()) << check.describe();
    EXPECT_NEAR(check.enclosed_volume, info.volume, 0.005 * info.volume);
    for (geometry::Index p : mesh.patch) {
      EXPECT_GE(p, 1);
      EXPECT_LE(p, info.faces);
    }
    // Every CAD face is triangulated.
    std::vector<char> seen(info.faces + 1, 0);
    for (geometry::Index p : mesh.patch) seen[p] = 1;
    EXPECT_EQ(std::count(seen.begin() + 1, seen.end(), 1), info.faces);
  }
}

TEST(Cad, InfoOfTheBlock) {
  const fs::path block = fs::path(CRACKMESH_SHARED_DIR) / "corpus/occt_bug31000_InSensitive.stp";
  if (!fs::exists(block)) GTEST_SKIP() << "no " << block;
  const surface::CadModel model = surface::import_cad(block);
  EXPECT_EQ(model.info().solids, 1);
  EXPECT_EQ(model.info().faces, 6);
  EXPECT_EQ(model.info().edges, 12);
  EXPECT_NEAR(model.info().volume, 6.0, 1e-9);
  EXPECT_EQ(model.info().units, "mm");
}

TEST(Cad, BadInput) {
  test::TempDir d;
  auto error_of = [](const fs::path& p) -> std::string {
    try {
      surface::import_cad(p);
    } catch (const geometry::Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error_of(d / "missing.step").find("missing.step: no such file"), std::string::npos);
  test::write_text(d / "text.step", "this is not STEP\n");
  EXPECT_NE(error_of(d / "text.step").find("text.step: not a readable STEP file"), std::string::npos);
  test::write_text(d / "part.x_t", "whatever\n");
  EXPECT_NE(error_of(d / "part.x_t").find("unknown CAD format \".x_t\""), std::string::npos);
  test::write_text(d / "empty.brep", "");
  EXPECT_NE(error_of(d / "empty.brep").find("empty.brep: not a readable BREP file"), std::string::npos);
}

// The project's own parts (samples/make_cad_samples writes samples/parts/*.step).
TEST(Cad, SampleParts) {
  const fs::path dir = fs::path(CRACKMESH_SOURCE_DIR) / "samples/parts";
  for (const auto& [name, faces, volume] :
       {std::tuple{"bracket.step", 17, 50738.23032}, std::tuple{"housing.step", 11, 45465.12888},
        std::tuple{"gear.step", 38, 7041.554036}, std::tuple{"hub.step", 15, 40961.33653}}) {
    SCOPED_TRACE(name);
    const surface::CadModel model = surface::import_cad(dir / name);
    EXPECT_EQ(model.info().solids, 1);
    EXPECT_EQ(model.info().faces, faces);
    EXPECT_NEAR(model.info().volume, volume, 1e-3 * volume);
    const geometry::SurfaceMesh mesh = surface::triangulate(model);
    const geometry::SurfaceCheck check = surface::check(mesh);
    EXPECT_TRUE(check.ok()) << check.describe();
    EXPECT_NEAR(check.enclosed_volume, volume, 0.01 * volume);
  }
}

// Remeshed to size, the sample parts stay watertight and on their CAD volume, and the
// volume mesher fills them with a valid mesh (raw BRepMesh triangles are too long for it).
TEST(Cad, RemeshedSamplePartsVolumeMesh) {
  const fs::path dir = fs::path(CRACKMESH_SOURCE_DIR) / "samples/parts";
  for (const char* name : {"bracket.step", "housing.step"}) {
    SCOPED_TRACE(name);
    const surface::CadModel model = surface::import_cad(dir / name);
    surface::TriangulationParams params;
    params.remesh = true;
    const geometry::SurfaceMesh mesh = surface::triangulate(model, params);
    const geometry::SurfaceCheck check = surface::check(mesh);
    ASSERT_TRUE(check.ok()) << check.describe();
    EXPECT_NEAR(check.enclosed_volume, model.info().volume, 0.01 * model.info().volume);
    const geometry::TetMesh tets = volume::generate(mesh);
    const auto report = volume::validate(tets, mesh);
    EXPECT_TRUE(report.ok()) << report.describe();
  }
}

namespace {
// The smallest angle of each triangle, in degrees.
std::vector<double> min_angles(const geometry::SurfaceMesh& mesh) {
  std::vector<double> out;
  for (const auto& t : mesh.triangles) {
    double m = 180.0;
    for (int k = 0; k < 3; ++k) {
      const geometry::Vec3 u = mesh.points[t[(k + 1) % 3]] - mesh.points[t[k]];
      const geometry::Vec3 v = mesh.points[t[(k + 2) % 3]] - mesh.points[t[k]];
      m = std::min(m, std::acos(std::clamp(geometry::dot(u, v) / (geometry::norm(u) * geometry::norm(v)), -1.0, 1.0)) *
                          180.0 / M_PI);
    }
    out.push_back(m);
  }
  return out;
}

// The fraction of triangles with an angle below `limit` degrees that the CAD does not force:
// none of their points is a corner of their face narrower than twice the limit, and not all
// three lie on face borders (a strip between two close CAD edges).
double free_small_angles(const geometry::SurfaceMesh& mesh, double limit) {
  auto angle = [&](geometry::Index at, geometry::Index b, geometry::Index c) {
    const geometry::Vec3 u = mesh.points[b] - mesh.points[at], v = mesh.points[c] - mesh.points[at];
    return std::acos(std::clamp(geometry::dot(u, v) / (geometry::norm(u) * geometry::norm(v)), -1.0, 1.0)) * 180.0 / M_PI;
  };
  std::map<std::pair<geometry::Index, geometry::Index>, double> corner;  // (point, patch) -> angle sum
  std::map<geometry::Index, std::set<geometry::Index>> patches;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& f = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      corner[{f[k], mesh.patch[t]}] += angle(f[k], f[(k + 1) % 3], f[(k + 2) % 3]);
      patches[f[k]].insert(mesh.patch[t]);
    }
  }
  const std::vector<double> smallest = min_angles(mesh);
  std::size_t free = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (smallest[t] >= limit) continue;
    bool forced = false, all_border = true;
    for (geometry::Index v : mesh.triangles[t]) {
      forced = forced || (patches[v].size() >= 2 && corner[{v, mesh.patch[t]}] < 2 * limit);
      all_border = all_border && patches[v].size() >= 2;
    }
    free += !forced && !all_border;
  }
  return static_cast<double>(free) / static_cast<double>(mesh.triangles.size());
}
}  // namespace

// Every corpus part, remeshed as the pipeline does, is a sound boundary (closed, outward,
// no self-intersection) within 0.5% of the CAD volume, fills with validated tets, and has
// at most 0.2% of its triangles below 25 degrees where the CAD does not force them (measured:
// 0 to 0.16%, gmsh_part the most, at a CAD edge a tenth as long as the triangles beside it
// (0.09% when BRepMesh's borders started twice as fine as the angle rule asks); most parts
// have none. The M6 screw's thread has 0.4% more, in the strips between its close CAD edges).
TEST(Cad, RemeshedCorpusPartsVolumeMesh) {
  const auto parts = corpus_parts();
  if (parts.empty()) GTEST_SKIP() << "no ../shared/corpus";
  for (const auto& part : parts) {
    const std::string name = part.filename().string();
    SCOPED_TRACE(name);
    const surface::CadModel model = surface::import_cad(part);
    surface::TriangulationParams params;
    params.remesh = true;
    params.deflection = volume_deflection(model);
    const geometry::SurfaceMesh mesh = surface::triangulate(model, params);
    const geometry::SurfaceCheck check = surface::check(mesh);
    ASSERT_TRUE(check.ok()) << check.describe();
    EXPECT_NEAR(check.enclosed_volume, model.info().volume, 0.005 * model.info().volume);
    EXPECT_LE(free_small_angles(mesh, 25.0), 0.002);
    try {
      const geometry::TetMesh tets = volume::generate(mesh);
      const auto report = volume::validate(tets, mesh);
      EXPECT_TRUE(report.ok()) << report.describe();
    } catch (const geometry::Error& e) {
      ADD_FAILURE() << e.what();
    }
  }
}

// An assembly (samples/parts/joint.step: a plate with a block, a pin and a second block on
// it, the blocks touching along an edge): the solids share the faces where they touch,
// each shared face comes twice (once per solid), and the volume mesh has one region per
// solid, numbered as the solids, each of the solid's volume.
TEST(Cad, AssemblyMeshesOneRegionPerSolid) {
  const surface::CadModel model = surface::import_cad(fs::path(CRACKMESH_SOURCE_DIR) / "samples/parts/joint.step");
  EXPECT_EQ(model.info().solids, 4);
  // 24 faces, three of them (the bottoms of the blocks and of the pin) shared with the plate
  EXPECT_EQ(model.info().faces, 21);
  const double volumes[4] = {60 * 40 * 6, 20 * 20 * 15, M_PI * 25 * 15, 10 * 10 * 10};
  EXPECT_NEAR(model.info().volume, volumes[0] + volumes[1] + volumes[2] + volumes[3], 1e-6 * model.info().volume);
  for (const bool remesh : {false, true}) {
    SCOPED_TRACE(remesh ? "remeshed" : "BRepMesh");
    surface::TriangulationParams params;
    params.remesh = remesh;
    const geometry::SurfaceMesh mesh = surface::triangulate(model, params);
    const geometry::SurfaceCheck check = surface::check(mesh);
    ASSERT_TRUE(check.ok()) << check.describe();
    EXPECT_GT(check.interface_pairs, 0);
    EXPECT_GT(check.shared_edges, 0);
    EXPECT_NEAR(check.enclosed_volume, model.info().volume, 0.005 * model.info().volume);
    const geometry::TetMesh tets = volume::generate(mesh);
    const auto report = volume::validate(tets, mesh);
    ASSERT_TRUE(report.ok()) << report.describe();
    ASSERT_EQ(*std::max_element(tets.region.begin(), tets.region.end()), 3);
    const std::vector<double> region_volume = region_volumes(tets);
    // Region r is solid r (the plate, the block, the pin, the small block): the boxes to
    // rounding; the pin within what the angle rule allows (an element spans at most 20
    // degrees of its circle: an inscribed 18-gon, 2.0% less area), and below its volume.
    const double step = surface::TriangulationParams{}.angle_deg * M_PI / 180.0;
    for (int r = 0; r < 4; ++r) {
      const double allowed = r == 2 ? (1.0 - std::sin(step) / step) * volumes[r] : 1e-9 * volumes[r];
      EXPECT_NEAR(region_volume[r], volumes[r], allowed) << r;
      EXPECT_LE(region_volume[r], volumes[r] * (1.0 + 1e-9)) << r;
    }
    if (remesh) {
      const auto angles = min_angles(mesh);
      EXPECT_GE(*std::min_element(angles.begin(), angles.end()), 25.0);
    }
  }
}

// Two boxes of 10 that share a cube of 5 (make_cad_samples --bad overlapping_boxes.step):
// by default fragmented into three solids (box 1 less the cube, the cube, box 2 less the
// cube), the cube's volume listed as the overlap, meshed as three regions joined node for
// node; `fuse` gives one solid of the union; `separate` refuses them, naming both.
TEST(Cad, OverlappingSolidsAreFragmentedFusedOrRefused) {
  test::TempDir d;
  ASSERT_EQ(std::system((std::string(CRACKMESH_MAKE_CAD_SAMPLES) + " --bad " + d.path().string() + " > /dev/null").c_str()), 0);
  const fs::path file = d / "overlapping_boxes.step";
  const double union_volume = 2 * 1000.0 - 125.0;

  const surface::CadModel fragments = surface::import_cad(file);
  EXPECT_EQ(fragments.info().file_solids, 2);
  EXPECT_EQ(fragments.info().solids, 3);
  ASSERT_EQ(fragments.info().overlaps.size(), 1u);
  EXPECT_EQ(fragments.info().overlaps[0].a, 1);
  EXPECT_EQ(fragments.info().overlaps[0].b, 2);
  EXPECT_NEAR(fragments.info().overlaps[0].volume, 125.0, 1e-6);
  EXPECT_NEAR(fragments.info().volume, union_volume, 1e-6);
  surface::TriangulationParams params;
  params.remesh = true;
  params.size = 2.0;
  const geometry::SurfaceMesh mesh = surface::triangulate(fragments, params);
  const geometry::SurfaceCheck check = surface::check(mesh);
  ASSERT_TRUE(check.ok()) << check.describe();
  EXPECT_GT(check.interface_pairs, 0);
  const geometry::TetMesh tets = volume::generate(mesh);
  const auto report = volume::validate(tets, mesh);
  ASSERT_TRUE(report.ok()) << report.describe();
  ASSERT_EQ(*std::max_element(tets.region.begin(), tets.region.end()), 2);
  std::vector<double> region_volume = region_volumes(tets);
  std::sort(region_volume.begin(), region_volume.end());
  EXPECT_NEAR(region_volume[0], 125.0, 1e-6);
  EXPECT_NEAR(region_volume[1], 875.0, 1e-6);
  EXPECT_NEAR(region_volume[2], 875.0, 1e-6);

  surface::ImportParams fuse;
  fuse.assembly = surface::AssemblyMode::Fuse;
  const surface::CadModel united = surface::import_cad(file, fuse);
  EXPECT_EQ(united.info().solids, 1);
  EXPECT_EQ(united.info().faces, 12);  // the union's faces, coplanar pieces merged
  EXPECT_NEAR(united.info().volume, union_volume, 1e-6);

  surface::ImportParams separate;
  separate.assembly = surface::AssemblyMode::Separate;
  try {
    surface::import_cad(file, separate);
    ADD_FAILURE() << "accepted";
  } catch (const geometry::Error& e) {
    EXPECT_NE(std::string(e.what()).find("overlapping_boxes.step: solid 1 overlaps solid 2"), std::string::npos)
        << e.what();
  }
  const fs::path out = d / "refused.msh";
  const test::CommandResult r = test::run_command(std::string(CRACKMESH_BIN) + " volume " + file.string() + " -o " +
                                                  out.string() + " --assembly separate");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("solid 1 overlaps solid 2"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

// Models that are no solid to mesh (make_cad_samples --bad) are refused with the file and
// the problem named, by the library and by the command (non-zero exit, no output file);
// faulting.step crashes OpenCASCADE's own reader (a null dereference, found by fuzzing),
// which must end in the refusal too.
TEST(Cad, BadModelsAreRefused) {
  test::TempDir d;
  ASSERT_EQ(std::system((std::string(CRACKMESH_MAKE_CAD_SAMPLES) + " --bad " + d.path().string() + " > /dev/null").c_str()), 0);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"wire_only.step", "wire_only.step: the file holds no solid and no face"},
      {"open_box.step", "open_box.step: the file holds no solid, and its 5 faces do not close into one"},
      {"flat_solid.step", "flat_solid.step: solid 1 has zero volume"},
      {"faulting.step", "faulting.step: the file holds no shape: OpenCASCADE could not translate its root entity"}};
  for (const auto& [file, message] : cases) {
    SCOPED_TRACE(file);
    try {
      surface::import_cad(d / file);
      ADD_FAILURE() << "accepted";
    } catch (const geometry::Error& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
    const fs::path out = d / (file + ".stl");
    const test::CommandResult r =
        test::run_command(std::string(CRACKMESH_BIN) + " surface " + (d / file).string() + " -o " + out.string());
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
  }
}

// The model keeps the file's length unit, which info reports: a STEP file in metres and an
// IGES file in inches (make_cad_samples --units) are not converted to mm.
TEST(Cad, KeepsTheFileUnits) {
  test::TempDir d;
  ASSERT_EQ(std::system((std::string(CRACKMESH_MAKE_CAD_SAMPLES) + " --units " + d.path().string() + " > /dev/null").c_str()), 0);
  const surface::CadModel metres = surface::import_cad(d / "box_m.step");
  EXPECT_EQ(metres.info().units, "m");
  EXPECT_NEAR(metres.info().volume, 6000.0, 1e-6);
  EXPECT_NEAR(metres.info().box.max.z, 30.0, 1e-5);
  const surface::CadModel inches = surface::import_cad(d / "box_in.igs");
  EXPECT_EQ(inches.info().units, "in");
  EXPECT_NEAR(inches.info().volume, 6000.0 / (25.4 * 25.4 * 25.4), 1e-6);
  EXPECT_NEAR(inches.info().box.max.z, 30.0 / 25.4, 1e-5);
  // The triangulation is in those units too.
  const geometry::SurfaceMesh mesh = surface::triangulate(metres, {});
  double top = 0.0;
  for (const auto& p : mesh.points) top = std::max(top, p.z);
  EXPECT_NEAR(top, 30.0, 1e-9);
}

// Remeshing grades each face from its borders and cleans up small angles: on the housing
// and the hub no angle is below 25 degrees (30.3 and 27.8 measured); on the gear at most
// 0.3% of the triangles are below 25 where the CAD does not force them (0.15% measured);
// on the bracket fewer than 0.1% are below 20 (2 of 7,596), where the fillet's arc meets
// the side faces tangentially (both below 10 degrees, at the tips of the thin horns
// between the arc and the straight edge it touches).
TEST(Cad, RemeshedSamplePartsHaveGoodAngles) {
  const fs::path dir = fs::path(CRACKMESH_SOURCE_DIR) / "samples/parts";
  surface::TriangulationParams params;
  params.remesh = true;
  params.size = 3.0;
  const auto housing = min_angles(surface::triangulate(surface::import_cad(dir / "housing.step"), params));
  EXPECT_GE(*std::min_element(housing.begin(), housing.end()), 25.0);
  const auto hub = min_angles(surface::triangulate(surface::import_cad(dir / "hub.step"), params));
  EXPECT_GE(*std::min_element(hub.begin(), hub.end()), 25.0);
  EXPECT_LE(free_small_angles(surface::triangulate(surface::import_cad(dir / "gear.step"), params), 25.0), 0.003);
  const auto bracket = min_angles(surface::triangulate(surface::import_cad(dir / "bracket.step"), params));
  const auto below = std::count_if(bracket.begin(), bracket.end(), [](double a) { return a < 20.0; });
  EXPECT_LT(below, static_cast<long>(bracket.size() / 1000)) << below << " of " << bracket.size();
  EXPECT_LE(std::count_if(bracket.begin(), bracket.end(), [](double a) { return a < 10.0; }), 2);
}

// Same model, same options, same triangulation, bit for bit (CGAL's remeshing of a mesh
// with a border was not: its result followed the addresses of the memory it was given).
TEST(Cad, RemeshingIsDeterministic) {
  std::vector<fs::path> models = {fs::path(CRACKMESH_SOURCE_DIR) / "samples/parts/bracket.step",
                                  fs::path(CRACKMESH_SOURCE_DIR) / "samples/parts/joint.step"};
  const fs::path bolt = fs::path(CRACKMESH_SHARED_DIR) / "corpus/occt_xr1-tc-blt.stp";
  if (fs::exists(bolt)) models.push_back(bolt);
  surface::TriangulationParams params;
  params.remesh = true;
  for (const auto& path : models) {
    SCOPED_TRACE(path.filename().string());
    const surface::CadModel model = surface::import_cad(path);
    const geometry::SurfaceMesh a = surface::triangulate(model, params);
    std::vector<std::unique_ptr<char[]>> noise;  // other addresses for the second run
    for (int i = 1; i < 64; ++i) noise.push_back(std::make_unique<char[]>(977 * i));
    const geometry::SurfaceMesh b = surface::triangulate(model, params);
    ASSERT_EQ(a.points.size(), b.points.size());
    ASSERT_EQ(a.triangles.size(), b.triangles.size());
    for (std::size_t v = 0; v < a.points.size(); ++v) {
      ASSERT_EQ(a.points[v].x, b.points[v].x) << v;
      ASSERT_EQ(a.points[v].y, b.points[v].y) << v;
      ASSERT_EQ(a.points[v].z, b.points[v].z) << v;
    }
    EXPECT_EQ(a.triangles, b.triangles);
    EXPECT_EQ(a.patch, b.patch);
  }
}

// A size function refines the remeshed surface locally, borders included: near a point on
// the edge where the cylinder's side meets its top, the edges follow the size it asks,
// and the surface stays closed, outward and well shaped, and fills with valid tets.
TEST(Cad, SizeFunctionRefinesLocally) {
  surface::Primitive cylinder;
  cylinder.kind = surface::Primitive::Kind::Cylinder;
  cylinder.radius = 10.0;
  cylinder.height = 20.0;
  const surface::CadModel model = surface::make_primitive(cylinder);
  const geometry::Vec3 focus{10.0, 0.0, 20.0};
  const auto wanted = [&](const geometry::Vec3& p) { return std::min(3.0, 0.3 + 0.25 * geometry::distance(p, focus)); };
  surface::TriangulationParams params;
  params.remesh = true;
  params.size = 3.0;
  const geometry::SurfaceMesh plain = surface::triangulate(model, params);
  params.size_function = wanted;
  const geometry::SurfaceMesh mesh = surface::triangulate(model, params);
  const geometry::SurfaceCheck check = surface::check(mesh);
  ASSERT_TRUE(check.ok()) << check.describe();
  // (Size 3 on radius 10: 21 chords a turn, their polygon 1.5% short of the circle.)
  EXPECT_NEAR(check.enclosed_volume, model.info().volume, 0.012 * model.info().volume);
  // Edges near the focus: no longer than 4/3 of the size asked (at their middle), up to
  // the few a split would have spoilt; and many more of them than without the function.
  std::size_t near = 0, near_plain = 0, long_edges = 0;
  for (const auto* m : {&plain, &mesh})
    for (const auto& f : m->triangles)
      for (int k = 0; k < 3; ++k) {
        const geometry::Vec3 a = m->points[f[k]], b = m->points[f[(k + 1) % 3]];
        const geometry::Vec3 middle = 0.5 * (a + b);
        if (geometry::distance(middle, focus) > 4.0) continue;
        if (m == &plain) {
          ++near_plain;
          continue;
        }
        ++near;
        long_edges += geometry::distance(a, b) > (4.0 / 3.0) * wanted(middle) * 1.05;
      }
  EXPECT_GT(near, 3 * near_plain);  // 616 and 140 measured
  EXPECT_LE(long_edges, near / 100);  // none measured
  const std::vector<double> angles = min_angles(mesh);
  EXPECT_GE(*std::min_element(angles.begin(), angles.end()), 25.0);  // 31.3 measured
  // And it fills: the volume mesh keeps the refined boundary.
  const geometry::TetMesh tets = volume::generate(mesh);
  const auto report = volume::validate(tets, mesh);
  EXPECT_TRUE(report.ok()) << report.describe();
}

// Cylinder faces are meshed unrolled (frontal insertion in the plane of angle and height,
// the border kept): a cylinder's side, a tube between its two circles, is cut open along a
// line from circle to circle first. Its points stay on the cylinder, its count is close to
// the plain size's, its triangles are near equilateral (the isotropic remeshing gives a
// mean smallest angle of some 47 degrees on cylinders), and the surface is closed and
// outward, the same twice over.
TEST(Cad, CylinderFacesAreMeshedUnrolled) {
  surface::Primitive cylinder;
  cylinder.kind = surface::Primitive::Kind::Cylinder;
  cylinder.radius = 10.0;
  cylinder.height = 20.0;
  const surface::CadModel model = surface::make_primitive(cylinder);
  surface::TriangulationParams params;
  params.remesh = true;
  params.size = 1.0;
  surface::TriangulationReport report;
  const geometry::SurfaceMesh mesh = surface::triangulate(model, params, &report);
  ASSERT_TRUE(report.check.has_value());
  ASSERT_TRUE(report.check->ok()) << report.check->describe();
  EXPECT_NEAR(report.check->enclosed_volume, model.info().volume, 0.002 * model.info().volume);
  geometry::Index side = -1;
  for (const auto& [id, name] : mesh.patch_names)
    if (name == "side") side = id;
  ASSERT_GE(side, 0);
  // Its points on the cylinder, its angles.
  const std::vector<double> angles = min_angles(mesh);
  double worst_radius = 0.0, angle_sum = 0.0, smallest = 180.0;
  std::int64_t count = 0;
  for (geometry::Index t = 0; t < mesh.nb_triangles(); ++t) {
    if (mesh.patch[t] != side) continue;
    ++count;
    angle_sum += angles[t];
    smallest = std::min(smallest, angles[t]);
    for (geometry::Index v : mesh.triangles[t]) {
      const geometry::Vec3& p = mesh.points[v];
      worst_radius = std::max(worst_radius, std::fabs(std::hypot(p.x, p.y) - cylinder.radius));
    }
  }
  EXPECT_LE(worst_radius, 1e-9 * cylinder.radius);  // 1.8e-15 measured
  EXPECT_GE(angle_sum / count, 54.0);                // 56.3 measured
  EXPECT_GE(smallest, 30.0);                         // 35.5 measured
  bool sized = false;
  for (const surface::FaceSizing& f : report.faces)
    if (f.face == side) {
      sized = true;
      EXPECT_GE(static_cast<double>(count), 1.0 * f.plain_triangles);  // 2,970 for 2,901 measured
      EXPECT_LE(static_cast<double>(count), 1.12 * f.plain_triangles);
    }
  EXPECT_TRUE(sized);
  EXPECT_EQ(surface::triangulate(model, params).triangles, mesh.triangles);
}

TEST(Cad, PrimitivesAreBuiltWithNamedFaces) {
  surface::Primitive box;
  box.size = {4, 2, 1};
  const surface::CadModel b = surface::make_primitive(box);
  EXPECT_EQ(b.info().faces, 6);
  EXPECT_NEAR(b.info().volume, 8.0, 1e-9);
  std::set<std::string> names;
  for (const auto& [id, name] : b.info().face_names) names.insert(name);
  EXPECT_EQ(names, (std::set<std::string>{"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"}));

  surface::Primitive cyl;
  cyl.kind = surface::Primitive::Kind::Cylinder;
  cyl.radius = 2;
  cyl.height = 5;
  const surface::CadModel c = surface::make_primitive(cyl);
  EXPECT_NEAR(c.info().volume, M_PI * 4 * 5, 1e-6);
  names.clear();
  for (const auto& [id, name] : c.info().face_names) names.insert(name);
  EXPECT_EQ(names, (std::set<std::string>{"bottom", "top", "side"}));

  surface::Primitive ct;
  ct.kind = surface::Primitive::Kind::CtSpecimen;
  ct.width = 50;
  ct.thickness = 25;
  const surface::CadModel s = surface::make_primitive(ct);
  // Body minus two holes minus the notch (width W/16 from x = -0.25 W to 0.45 W).
  const double w = 50, expected = (1.25 * w * 1.2 * w - 2 * M_PI * std::pow(0.125 * w, 2) - (w / 16) * 0.7 * w) * 25;
  EXPECT_NEAR(s.info().volume, expected, 1e-6 * expected);
  std::map<std::string, int> count;
  for (const auto& [id, name] : s.info().face_names) ++count[name];
  EXPECT_EQ(count["load_holes"], 2);
  EXPECT_EQ(count["notch"], 3);
  EXPECT_EQ(count["x_min"], 2);  // the front face, cut in two by the notch
  surface::TriangulationParams params;
  params.size = 3.0;
  params.remesh = true;
  const geometry::SurfaceMesh mesh = surface::triangulate(s, params);
  std::set<std::string> patch_names;
  for (const auto& [id, name] : mesh.patch_names) patch_names.insert(name);
  EXPECT_TRUE(patch_names.count("load_holes_1") && patch_names.count("load_holes_2") && patch_names.count("notch_3"));
  EXPECT_TRUE(surface::check(mesh).ok());

  surface::Primitive bad;
  bad.size = {1, -1, 1};
  try {
    surface::make_primitive(bad);
    FAIL() << "no error";
  } catch (const geometry::Error& e) {
    EXPECT_EQ(e.code(), geometry::ErrorCode::InvalidArgument);
    EXPECT_EQ(std::string(e.what()), "primitive: size y must be a positive number, got -1.000000");
  }
}

// Large planar faces are meshed in their plane (frontal-Delaunay insertion, border kept):
// the CT specimen's two sides at size 0.5, each some 31,000 triangles of its size with two
// load holes and the notch cut into it. Their points stay on their plane exactly, the
// count is close to the plain size's, the triangles near equilateral, and the
// surface is closed, outward and free of crossings, the same twice over.
TEST(Cad, LargePlanarFacesAreMeshedInTheirPlane) {
  surface::Primitive ct;
  ct.kind = surface::Primitive::Kind::CtSpecimen;
  ct.width = 50.0;
  ct.thickness = 10.0;
  const surface::CadModel model = surface::make_primitive(ct);
  surface::TriangulationParams params;
  params.remesh = true;
  params.size = 0.5;
  surface::TriangulationReport report;
  const geometry::SurfaceMesh mesh = surface::triangulate(model, params, &report);
  ASSERT_TRUE(report.check.has_value());
  ASSERT_TRUE(report.check->ok()) << report.check->describe();
  EXPECT_NEAR(report.check->enclosed_volume, model.info().volume, 0.002 * model.info().volume);
  // The sides: the faces whose points all have z = 0 or z = B.
  std::map<geometry::Index, std::set<double>> heights;
  for (geometry::Index t = 0; t < mesh.nb_triangles(); ++t)
    for (geometry::Index v : mesh.triangles[t]) heights[mesh.patch[t]].insert(mesh.points[v].z);
  const std::vector<double> angles = min_angles(mesh);
  int sides = 0;
  for (const surface::FaceSizing& f : report.faces) {
    const std::set<double>& z = heights[f.face];
    if (z.size() != 1 || (*z.begin() != 0.0 && *z.begin() != ct.thickness)) continue;
    ++sides;
    SCOPED_TRACE("CAD face " + std::to_string(f.face));
    EXPECT_GT(f.plain_triangles, 25000.0);
    // 1.05x measured (frontal insertion; 1.23x with CGAL's Delaunay refinement)
    EXPECT_GE(static_cast<double>(f.triangles), 1.0 * f.plain_triangles);
    EXPECT_LE(static_cast<double>(f.triangles), 1.15 * f.plain_triangles);
    double sum = 0.0;
    std::int64_t count = 0;
    for (geometry::Index t = 0; t < mesh.nb_triangles(); ++t)
      if (mesh.patch[t] == f.face) sum += angles[t], ++count;
    EXPECT_GE(sum / count, 55.0);  // 57.1 and 56.7 measured (49.6 with the Delaunay refinement)
  }
  EXPECT_EQ(sides, 2);
  EXPECT_GE(*std::min_element(angles.begin(), angles.end()), 25.0);
  EXPECT_EQ(surface::triangulate(model, params).triangles, mesh.triangles);
}
