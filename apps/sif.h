// crackmesh sif: stress-intensity factors along the crack fronts of a scenario, from a
// linear-elastic CalculiX solution on its quadratic (quarter-point) mesh by displacement
// correlation.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "pipeline.h"

namespace crackmesh::app {

struct SifOptions {
  std::filesystem::path work_dir;  // the CalculiX job's folder (made if needed); required
  bool quarter_point = true;       // quarter-point nodes on the edges leaving the fronts
  std::string ccx = "ccx";         // the CalculiX solver
};

struct FrontPointSif {
  geometry::Index point = geometry::NO_INDEX;
  geometry::Vec3 at;
  double s = 0.0;  // arc length along the front from its first point
  double k1 = 0.0, k2 = 0.0, k3 = 0.0;
  int edges = 0;  // crack-face node pairs the value is extrapolated from
  // At the free-surface ends of an open front: K extrapolated along the front from the
  // interior (see displacement_correlation); raw_k* keep the point's own values.
  bool extrapolated = false;
  double raw_k1 = 0.0, raw_k2 = 0.0, raw_k3 = 0.0;
};

struct FrontSif {
  std::string crack;
  bool closed = true;
  std::vector<FrontPointSif> points;
};

struct SifResult {
  RunSummary run;
  std::vector<FrontSif> fronts;
  double solve_seconds = 0.0;
  std::filesystem::path deck, csv, json;
};

// The CalculiX deck of a quadratic cracked mesh: C3D10 elements, the material, the loads
// of `analysis` as consistent nodal forces on the named faces' 6-node triangles (face
// names or CAD face ids as in the scenario), its supports (or, when it has none, the six
// rigid-body constraints on three far-apart boundary points), and the displacements of
// the crack faces' nodes printed. Throws geometry::Error{InvalidArgument} for a mesh that
// is not quadratic or a face that names nothing.
std::string calculix_deck(const RunResult& run, const AnalysisSpec& analysis);

// K_I, K_II, K_III at every front point by displacement correlation (extrapolation): for
// each pair of crack-face nodes (corners and edge points, upper and lower copies) in a band
// behind the point (r, the distance to the front, from 1.5 to 6 front edge lengths; within
// one edge length of the point along the front), the apparent values K_I = E / (8 (1 - nu^2)) sqrt(2 pi / r) d_n,
// K_II likewise from the sliding d_b and K_III = E / (8 (1 + nu)) sqrt(2 pi / r) d_t, where
// d is the upper minus the lower node's displacement in the front's frame (n the crack
// normal, b ahead of the front in the crack plane, t along it); then a least-squares line
// in r extrapolated to r = 0. `u` holds the displacement of every mesh point (NaN where
// unknown); a point without samples gets NaN. An open front ends on the free surface, where
// the crack tip's sqrt(r) field gives way to the surface's vertex singularity within about
// a front edge: the points closer to an end than 1.5 front edges take the value of the least-
// squares line through the next four front edge lengths of points, along the front
// (`extrapolated`, their own values in raw_k*).
std::vector<FrontSif> displacement_correlation(const RunResult& run, const std::vector<geometry::Vec3>& u, double young,
                                               double poisson);

// Runs the scenario (order 2, quarter points unless told otherwise), writes the deck to
// work_dir/<scenario>.inp, runs CalculiX there, reads the crack faces' displacements and
// writes K along every front as work_dir/<scenario>_sif.csv and _sif.json. Throws
// geometry::Error{InvalidArgument} when the scenario has no analysis or no crack,
// {MeshingFailed} naming the log when CalculiX is missing or fails.
SifResult run_sif(const Scenario& scenario, const RunOptions& options, const SifOptions& sif);

// The cracks of a volume mesh read from a file: each front is a line named <crack>_front,
// its faces the patches <crack>_upper and <crack>_lower, whose points off the front come in
// coincident pairs (the twins). Throws geometry::Error{InvalidArgument} "no open crack" when
// the mesh has no front with two such faces (a crack whose faces are glued, or none).
geometry::CrackedSurface cracks_of_mesh(const geometry::TetMesh& mesh, const std::string& name);

// crackmesh sif on a volume mesh file (.msh, .inp, .vtu with its fronts: .msh or .inp),
// made quadratic with quarter points when it is linear; loads and supports name its patches.
// Writes like run_sif, the job and results named after the mesh file.
SifResult run_sif_on_mesh(const std::filesystem::path& mesh_file, const AnalysisSpec& analysis, const SifOptions& sif);

}  // namespace crackmesh::app
