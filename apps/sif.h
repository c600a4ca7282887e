// crackmesh sif: stress-intensity factors along the crack fronts of a scenario, from a
// linear-elastic CalculiX solution on its quadratic (quarter-point) mesh by displacement
// correlation.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "crackmesh/fracture/sif.h"
#include "pipeline.h"

namespace crackmesh::app {

struct SifOptions {
  std::filesystem::path work_dir;  // the CalculiX job's folder (made if needed); required
  bool quarter_point = true;       // quarter-point nodes on the edges leaving the fronts
  std::string ccx = "ccx";         // the CalculiX solver
};

using fracture::FrontPointSif;
using fracture::FrontSif;

struct SifResult {
  RunSummary run;
  std::vector<FrontSif> fronts;
  double solve_seconds = 0.0;
  std::filesystem::path deck, csv, json;
};

// The scenario's analysis as the fracture stage takes it (each entry labelled with where
// it was given).
fracture::Analysis fe_analysis(const AnalysisSpec& spec);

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
