// Stress-intensity factors through CalculiX (see sif.h).
#include "sif.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <tuple>
#include <unordered_map>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "crackmesh/geometry/quadratic.h"
#include "crackmesh/volume/zone.h"
#include "report.h"

namespace crackmesh::app {
namespace {

using geometry::Error;
using geometry::ErrorCode;
using geometry::Index;
using geometry::NO_INDEX;

// CalculiX is there and the job's folder exists.
void prepare_job(const SifOptions& sif) { fracture::check_calculix({sif.work_dir, "", sif.ccx}); }

}  // namespace

fracture::Analysis fe_analysis(const AnalysisSpec& spec) {
  fracture::Analysis a;
  a.young = spec.young;
  a.poisson = spec.poisson;
  for (const LoadSpec& l : spec.loads) a.loads.push_back({l.faces, l.traction, l.where.at()});
  for (const SupportSpec& s : spec.supports) a.supports.push_back({s.faces, s.fix, s.where.at()});
  return a;
}

// Writes the deck, runs CalculiX in sif.work_dir, reads the crack faces' displacements and
// correlates them; fills result (fronts, curves, files).
void solve_and_correlate(const RunResult& run, const AnalysisSpec& analysis, const SifOptions& sif,
                         const std::string& job, const std::string& source, SifResult& result) {
  const fracture::Analysis fe = fe_analysis(analysis);
  const fracture::CalculixSolution solution = fracture::run_calculix(run, fe, {sif.work_dir, job, sif.ccx});
  result.deck = solution.deck;
  result.solve_seconds = solution.seconds;
  result.fronts = fracture::displacement_correlation(run, solution.u, analysis.young, analysis.poisson);

  // CSV and JSON, one row per front point.
  std::ostringstream csv;
  csv << "crack,index,x,y,z,s,K_I,K_II,K_III,samples,extrapolated,raw_K_I,raw_K_II,raw_K_III\n";
  nlohmann::json fronts = nlohmann::json::array();
  for (const FrontSif& f : result.fronts) {
    nlohmann::json points = nlohmann::json::array();
    for (std::size_t i = 0; i < f.points.size(); ++i) {
      const FrontPointSif& p = f.points[i];
      char row[512];
      std::snprintf(row, sizeof row, "%s,%zu,%.10g,%.10g,%.10g,%.10g,%.8g,%.8g,%.8g,%d,%d,%.8g,%.8g,%.8g\n",
                    f.crack.c_str(), i, p.at.x, p.at.y, p.at.z, p.s, p.k1, p.k2, p.k3, p.edges, p.extrapolated ? 1 : 0,
                    p.raw_k1, p.raw_k2, p.raw_k3);
      csv << row;
      auto value = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
      points.push_back({{"at", {p.at.x, p.at.y, p.at.z}},
                        {"s", p.s},
                        {"K_I", value(p.k1)},
                        {"K_II", value(p.k2)},
                        {"K_III", value(p.k3)},
                        {"samples", p.edges},
                        {"extrapolated", p.extrapolated},
                        {"raw", {{"K_I", value(p.raw_k1)}, {"K_II", value(p.raw_k2)}, {"K_III", value(p.raw_k3)}}}});
    }
    fronts.push_back({{"crack", f.crack}, {"closed", f.closed}, {"points", points}});
  }
  // The report gets the curves.
  for (const FrontSif& f : result.fronts) {
    SifCurve c;
    c.crack = f.crack;
    for (const FrontPointSif& p : f.points) {
      c.s.push_back(p.s);
      c.k1.push_back(p.k1);
      c.k2.push_back(p.k2);
      c.k3.push_back(p.k3);
    }
    result.run.sif.push_back(std::move(c));
  }
  result.csv = sif.work_dir / (job + "_sif.csv");
  result.json = sif.work_dir / (job + "_sif.json");
  geometry::write_text(result.csv, csv.str());
  geometry::write_text(result.json, nlohmann::json{{"input", source},
                                                   {"solver", "CalculiX"},
                                                   {"solve_seconds", result.solve_seconds},
                                                   {"E", analysis.young},
                                                   {"nu", analysis.poisson},
                                                   {"fronts", fronts}}
                                            .dump(2) +
                                        "\n");
}

SifResult run_sif(const Scenario& scenario, const RunOptions& options, const SifOptions& sif) {
  if (!scenario.analysis)
    throw Error(ErrorCode::InvalidArgument,
                scenario.file.string() + ": no analysis: section (material and loads are needed for crackmesh sif)");
  if (scenario.cracks.empty())
    throw Error(ErrorCode::InvalidArgument, scenario.file.string() +
                                                ": the scenario has no crack, so no front to "
                                                "compute stress-intensity factors along");
  prepare_job(sif);

  Scenario s = scenario;
  s.mesh.order = 2;
  s.mesh.quarter_point = sif.quarter_point;
  SifResult result;
  RunResult run;
  result.run = run_scenario(s, options, &run);
  bool open = false;
  for (std::size_t b = 0; b < run.mesh.boundary.size(); ++b)
    open |= run.cracked.side.size() == run.mesh.boundary.size() && run.cracked.side[b] != 0;
  if (!open) throw Error(ErrorCode::InvalidArgument, scenario.file.string() + ": no open crack in the mesh");

  solve_and_correlate(run, *s.analysis, sif, scenario.file.stem().string(), scenario.file.string(), result);
  if (s.report) geometry::write_text(*s.report, html_report(result.run, run.mesh));
  return result;
}

geometry::CrackedSurface cracks_of_mesh(const geometry::TetMesh& mesh, const std::string& name) {
  geometry::CrackedSurface c = volume::crack_state(mesh);
  if (c.crack_names.empty())
    throw Error(ErrorCode::InvalidArgument,
                name +
                    ": no open crack (no front line <crack>_front with faces <crack>_upper and <crack>_lower "
                    "whose points come in coincident pairs)");
  return c;
}

SifResult run_sif_on_mesh(const std::filesystem::path& mesh_file, const AnalysisSpec& analysis, const SifOptions& sif) {
  prepare_job(sif);
  RunResult run;
  run.mesh = geometry::read_volume(mesh_file);
  run.cracked = cracks_of_mesh(run.mesh, mesh_file.string());
  if (!run.mesh.quadratic()) {
    geometry::QuadraticParams qp;
    if (sif.quarter_point)
      for (const geometry::CrackFront& f : run.cracked.fronts)
        qp.quarter_point_at.insert(qp.quarter_point_at.end(), f.points.begin(), f.points.end());
    geometry::make_quadratic(run.mesh, qp);
    run.cracked.twin.resize(run.mesh.points.size(), NO_INDEX);
    run.cracked.point_side.resize(run.mesh.points.size(), 0);
  }
  SifResult result;
  result.run.scenario = mesh_file.string();
  solve_and_correlate(run, analysis, sif, mesh_file.stem().string(), mesh_file.string(), result);
  return result;
}

}  // namespace crackmesh::app
