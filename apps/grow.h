// crackmesh grow: fatigue crack growth from a scenario with growth: (shared/SCENARIO.md).
// Each step solves K along every front (CalculiX on the quadratic quarter-point mesh),
// advances the fronts by the Paris law, extends the cracks by the band between the fronts
// and remeshes only the zone around them, conforming to the kept tets.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "crackmesh/cracks/extend.h"
#include "crackmesh/volume/zone.h"
#include "pipeline.h"
#include "sif.h"

namespace crackmesh::app {

struct GrowOptions {
  std::filesystem::path out_dir;  // default out/<scenario>/growth
  int steps = 0;                  // 0: the scenario's growth.steps
  std::string ccx = "ccx";
};

struct GrowthPoint {
  geometry::Vec3 at;
  double k1 = 0, k2 = 0, k3 = 0, dk_eff = 0, da = 0, kink = 0;  // da and kink: toward the next step
};

struct GrowthCrack {
  std::string name;
  bool closed = true;
  std::vector<GrowthPoint> points;
};

struct GrowthStep {
  int step = 0;
  double cycles = 0.0;  // accumulated up to this step's mesh
  std::int64_t points = 0, tets = 0;
  std::int64_t zone_tets = 0;  // tets remeshed to make this step's mesh (0 at step 0)
  double zone_share = 0.0;     // of the previous mesh
  int zone_widened = 0;        // layers the zone was widened by after failed refills
  geometry::QualityStats zone_quality;
  std::vector<GrowthCrack> cracks;
  double seconds_solve = 0, seconds_extend = 0, seconds_zone = 0, seconds_refill = 0, seconds_improve = 0,
         seconds_validate = 0, seconds_mesh = 0;  // seconds_mesh: the mesh part (extend .. validate) that made it
  std::vector<std::string> files;
};

struct GrowthResult {
  std::vector<GrowthStep> steps;
  std::string stop;  // why it stopped: "steps", "K_c", or the error of the step that failed
  bool failed = false;
  std::filesystem::path json, csv, report;
};

// The growth's HTML report: the fronts of all steps overlaid (normal to the crack and along
// it), K_I along the front per step, crack size against cycles, the zone's share per step.
std::string growth_report(const Scenario& scenario, const GrowthResult& result);

// The mesh part of a step, for crackmesh grow and crackmesh remesh: each crack of `state`
// (volume::crack_state(mesh)) with a new front in `fronts` (by crack index; empty: not grown)
// extended to it by a band of `front_size` rows, and the tets within zone x front size of
// the band remeshed, with the tets next to them that are more than 1.5 times as coarse as
// the front size graded at the refill's front grading (volume::ZoneGrading); a zone whose
// refill fails is widened by a layer of tets (volume::widen_zone) and refilled again, twice
// at most. Throws geometry::Error like cracks::extend_cracks and volume::remesh_zone.
struct RemeshParams {
  double zone = 3.0;  // front sizes
  volume::ZoneParams zone_params;
};
struct FrontRemesh {
  volume::ZoneRemesh result;
  int widened = 0;  // times the zone was widened by a layer after a refill failed (at most 2)
  double seconds_extend = 0.0, seconds_zone = 0.0, seconds_total = 0.0;
};
FrontRemesh remesh_fronts(const geometry::TetMesh& mesh, const geometry::CrackedSurface& state,
                          const std::vector<cracks::FrontExtension>& fronts, const RemeshParams& params);

// A point map as CSV: id,previous_id per point (previous_id -1 for a new point).
std::string point_map_csv(const std::vector<geometry::Index>& previous);

// Runs the growth; writes each step's meshes (<output stem>_stepNNN.<ext>), SIF CSV and
// point map, and <scenario>_growth.json, .csv and .html (the report) in the folder, even when a step fails
// (then failed is set and stop names the step). Throws geometry::Error before step 0 for a
// scenario without growth:, analysis: or cracks, or when the first mesh fails.
GrowthResult run_growth(const Scenario& scenario, const RunOptions& options, const GrowOptions& grow);

}  // namespace crackmesh::app
