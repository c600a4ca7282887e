// CAD import and triangulation on the shared corpus (skipped when ../shared/corpus is
// absent): every part imports, triangulates into a closed, manifold, outward surface
// tagged by CAD face, whose enclosed volume matches the CAD volume (BRepGProp).
#include "crackmesh/surface/cad.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <tuple>

#include "crackmesh/geometry/error.h"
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
    const geometry::SurfaceMesh mesh = surface::triangulate(model);
    const geometry::SurfaceCheck check = surface::check(mesh);
    EXPECT_TRUE(check.ok()) << check.describe();
    EXPECT_NEAR(check.enclosed_volume, info.volume, 0.01 * info.volume);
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
  for (const auto& [name, faces, volume] : {std::tuple{"bracket.step", 17, 50738.23032},
                                            std::tuple{"housing.step", 11, 45465.12888}}) {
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
