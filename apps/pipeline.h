// The pipeline of `crackmesh run`: import -> triangulate -> insert cracks -> volume ->
// improve -> validate -> write, driven by a Scenario.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "crackmesh/fracture/sif.h"
#include "crackmesh/geometry/mesh.h"
#include "crackmesh/geometry/quality.h"
#include "crackmesh/surface/cad.h"
#include "scenario.h"

namespace crackmesh::app {

// The most tets any command may make (--max-tets, default 50 million): a run whose
// estimate is above it is refused before its heavy work, and the advancing front stops
// there in any case (volume::MesherParams::max_tets).
inline std::int64_t& max_tets() {
  static std::int64_t limit = 50'000'000;
  return limit;
}

// A low estimate of the tets meshing `volume` at element size `size` makes (2.5 per size^3:
// measured 4.0 on a cube at 20 elements a side, 3.0 at 130), with each crack's front graded
// from its front size at `grading` (about 3 L / (grading^2 h) for a front of length L at
// size h, half of what the graded tube around it holds). Low so that a run it refuses is
// well beyond the limit.
double estimated_tets(double volume, double size, const std::vector<cracks::CrackSpec>& cracks, double grading);

// Throws geometry::Error{InvalidArgument} at `where` when estimated_tets is above
// max_tets(), naming the estimate, its terms and the option.
void check_tet_estimate(const std::string& where, double volume, double size,
                        const std::vector<cracks::CrackSpec>& cracks, double grading);

struct RunOptions {
  bool progress = false;  // a live line per stage (for a terminal)
  bool quiet = false;     // no stage lines and no summary
};

struct StageTime {
  std::string name;
  double seconds = 0.0;
};

struct CrackSummary {
  std::string name, type;
  geometry::Vec3 center, normal;
  double extent = 0.0;                                            // the largest semi-axis
  double front_size = 0.0;                                        // asked for
  std::int64_t front_points = 0, twins = 0, crack_triangles = 0;  // triangles per side
  bool closed = true;
  double front_edge_min = 0.0, front_edge_mean = 0.0, front_edge_max = 0.0;
  std::vector<double> front_edges;  // along the front, in order
  std::int64_t front_tets = 0;      // tets touching the front
  double front_element_size = 0.0;  // mean length of the tet edges at front points
};

// K along one crack front (crackmesh sif), for the report.
struct SifCurve {
  std::string crack;
  std::vector<double> s, k1, k2, k3;  // arc length along the front, K_I, K_II, K_III
};

// A tet left below alpha 0.1 after improvement and the boundary triangle that limits it
// (volume::bad_tets).
struct LimitedTet {
  double alpha = 0.0;
  geometry::Vec3 centre;
  std::int64_t boundary_triangle = -1;  // -1: away from the boundary
  std::string patch;
  double triangle_min_angle = 0.0;  // degrees
  bool fixed = false;               // all four points on the boundary
  // On a boundary edge sharper than geometry::SHARP_EDGE_DEG (`on_sharp_edge`), or between
  // two boundary triangles that face each other across the solid within that angle: the
  // angle (degrees; 0: neither) and the patches.
  double sharp_edge_angle = 0.0;
  std::string sharp_edge_patches[2];
  bool on_sharp_edge = false;
};

// The tets of `mesh` below alpha 0.1, the worst five with their limiting boundary
// triangles; `count` receives how many there are in all.
std::vector<LimitedTet> limited_tets(const geometry::TetMesh& mesh, std::int64_t* count);

struct RunSummary {
  std::string scenario;
  std::string model;  // the file, or "box primitive", ...
  std::string units;
  std::vector<StageTime> stages;
  std::int64_t cad_faces = 0;                       // 0 for a surface-mesh model
  std::vector<surface::CadInfo::Overlap> overlaps;  // solids of the file that shared volume
  std::int64_t surface_points = 0, surface_triangles = 0;
  std::optional<surface::TriangulationReport> sizing;  // a CAD model's: triangles against the plain size
  std::int64_t points = 0, tets = 0, regions = 0;
  std::int64_t inserted_points = 0, geometry_tets = 0, topology_tets = 0, backtracking_tets = 0, backtracks = 0;
  geometry::QualityStats generated, improved;  // improved == generated without improvement
  std::int64_t limited_tets = 0;               // tets below alpha 0.1 in the final mesh
  std::vector<LimitedTet> worst_tets;          // the worst of them (up to 5)
  bool improve = true;
  double volume_error = 0.0;  // |mesh volume - enclosed volume| / enclosed volume
  std::vector<std::string> outputs;
  std::optional<std::string> report;
  std::vector<std::pair<std::string, std::string>> patches;  // (id, name) of the boundary patches
  std::vector<CrackSummary> cracks;
  std::vector<SifCurve> sif;  // filled by crackmesh sif
};

// What a run made, for the stages that go on from it (crackmesh sif): the mesh as written,
// the boundary with its cracks (no cracks: empty) and the CAD face names by id.
using RunResult = fracture::Model;

// Runs `scenario` end to end. Every output is written only after the mesh validated, each
// through a temporary file renamed at the end (parent folders are made). Throws
// geometry::Error naming the stage and the cause ("volume: ..."); nothing is written then.
// With `result`, also hands back the mesh and the cracked boundary.
RunSummary run_scenario(const Scenario& scenario, const RunOptions& options, RunResult* result = nullptr);

// The summary as one JSON document.
std::string summary_json(const RunSummary& summary);

// One line: "6,812 triangles, 2.31x the 2,950 of the plain size; finer by curvature 2,901,
// border 611" (the rules that made more than the plain size, most first).
std::string describe_sizing(const surface::TriangulationReport& report);
// The CAD faces that meet at knife edges (up to `pairs` of them), one line; empty when none.
std::string describe_sharp_edges(const surface::TriangulationReport& report, std::size_t pairs = 3);
// "BRepMesh 0.012 s, remesh 1.2 s, ...": the surface stage's steps and their times.
std::string describe_surface_seconds(const surface::TriangulationReport& report);

// The CAD faces by how many triangles they have beyond the plain size's count, most first;
// and "curvature 120, border 30": the counts of the rules other than "size".
std::vector<const surface::FaceSizing*> faces_by_excess(const surface::TriangulationReport& report);
std::string finer_rules(const std::map<std::string, std::int64_t>& by_rule);

// The sizing as JSON: triangles, plain_size_triangles, by_rule, and per CAD face (face,
// name, target, triangles, plain_size_triangles, by_rule).
nlohmann::json sizing_json(const surface::TriangulationReport& report, const std::map<int, std::string>& face_names);

}  // namespace crackmesh::app
