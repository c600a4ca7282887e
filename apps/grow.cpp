// crackmesh grow (grow.h): the step loop, and what each step writes.
#include "grow.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "crackmesh/fracture/growth.h"
#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "crackmesh/geometry/quadratic.h"

namespace crackmesh::app {
namespace {

using geometry::Error;
using geometry::ErrorCode;
using geometry::Index;
using geometry::NO_INDEX;
using geometry::Vec3;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string step_tag(int step) {
  char tmp[16];
  std::snprintf(tmp, sizeof tmp, "_step%03d", step);
  return tmp;
}

// A live line for what a step is doing (terminal only), cleared by the next line.
void live(const RunOptions& options, int step, const char* what) {
  if (!options.progress) return;
  std::fprintf(stderr, "\r  step %3d: %-50s", step, what);
  std::fflush(stderr);
}
void clear_live(const RunOptions& options) {
  if (options.progress) std::fprintf(stderr, "\r%66s\r", "");
}

void check_scenario(const Scenario& s) {
  const std::string f = s.file.string();
  if (!s.growth) throw Error(ErrorCode::InvalidArgument, f + ": no growth: section (crackmesh grow needs one)");
  if (!s.analysis)
    throw Error(ErrorCode::InvalidArgument, f + ": growth: needs an analysis: section (K drives the growth)");
  if (s.cracks.empty()) throw Error(ErrorCode::InvalidArgument, f + ": growth: needs a crack to grow");
}

// The quadratic quarter-point model of a linear cracked mesh, for the solver.
fracture::Model quadratic_model(const geometry::TetMesh& linear, const geometry::CrackedSurface& state,
                                const std::map<int, std::string>& face_names) {
  fracture::Model m;
  m.mesh = linear;
  m.cracked = state;
  m.face_names = face_names;
  geometry::QuadraticParams qp;
  for (const geometry::CrackFront& f : m.cracked.fronts)
    qp.quarter_point_at.insert(qp.quarter_point_at.end(), f.points.begin(), f.points.end());
  geometry::make_quadratic(m.mesh, qp);
  m.cracked.twin.resize(m.mesh.points.size(), NO_INDEX);
  m.cracked.point_side.resize(m.mesh.points.size(), 0);
  return m;
}

double front_size_of(const Scenario& s, const std::string& crack) {
  for (const cracks::CrackSpec& k : s.cracks)
    if (k.name == crack) return k.front_size;
  return s.cracks.front().front_size;
}

fracture::GrowthLaw law_of(const Scenario& s) {
  fracture::GrowthLaw law;
  law.da_max = s.growth->da_max;
  law.paris_c = s.growth->paris_c;
  law.paris_m = s.growth->paris_m;
  law.load_ratio = s.growth->load_ratio;
  law.direction = s.growth->plane ? fracture::GrowthDirection::Plane : fracture::GrowthDirection::Mts;
  law.poisson = s.analysis->poisson;
  return law;
}

// K along the fronts of `linear` by CalculiX, as the step's cracks (points and K).
std::vector<fracture::FrontSif> solve_k(const geometry::TetMesh& linear, const geometry::CrackedSurface& state,
                                        const RunResult& first, const Scenario& s,
                                        const fracture::CalculixJob& job, GrowthStep& st) {
  const auto t = Clock::now();
  const fracture::Model model = quadratic_model(linear, state, first.face_names);
  const fracture::CalculixSolution sol = fracture::run_calculix(model, fe_analysis(*s.analysis), job);
  std::vector<fracture::FrontSif> fronts =
      fracture::displacement_correlation(model, sol.u, s.analysis->young, s.analysis->poisson);
  for (const fracture::FrontSif& f : fronts) {
    GrowthCrack c{f.crack, f.closed, {}};
    for (const fracture::FrontPointSif& p : f.points) c.points.push_back({p.at, p.k1, p.k2, p.k3});
    st.cracks.push_back(std::move(c));
  }
  st.seconds_solve = since(t);
  return fronts;
}

// The step's mesh as the scenario asks it written: linear, or with mesh.order: 2 quadratic
// (quarter points at the fronts with mesh.quarter_point), the edge points after the corners.
geometry::TetMesh output_mesh(const geometry::TetMesh& mesh, const geometry::CrackedSurface& state,
                              const Scenario& s) {
  if (s.mesh.order != 2) return mesh;
  geometry::TetMesh q = mesh;
  geometry::QuadraticParams qp;
  if (s.mesh.quarter_point)
    for (const geometry::CrackFront& f : state.fronts)
      qp.quarter_point_at.insert(qp.quarter_point_at.end(), f.points.begin(), f.points.end());
  geometry::make_quadratic(q, qp);
  return q;
}

// The step's files: its meshes, SIF CSV and point map (new id -> previous id).
void write_step(const geometry::TetMesh& mesh, const geometry::CrackedSurface& state, const Scenario& s,
                const std::filesystem::path& dir,
                const std::vector<Index>& previous, GrowthStep& st) {
  const std::string tag = step_tag(st.step);
  const geometry::TetMesh written = output_mesh(mesh, state, s);
  for (const std::filesystem::path& out : s.outputs) {
    const std::filesystem::path p = dir / (out.stem().string() + tag + out.extension().string());
    geometry::write_volume(written, p);
    st.files.push_back(p.string());
  }
  std::ostringstream csv;
  csv << "crack,index,x,y,z,K_I,K_II,K_III\n";
  for (const GrowthCrack& c : st.cracks)
    for (std::size_t i = 0; i < c.points.size(); ++i) {
      const GrowthPoint& p = c.points[i];
      char row[400];
      std::snprintf(row, sizeof row, "%s,%zu,%.10g,%.10g,%.10g,%.8g,%.8g,%.8g\n", c.name.c_str(), i, p.at.x, p.at.y,
                    p.at.z, p.k1, p.k2, p.k3);
      csv << row;
    }
  const std::string name = s.file.stem().string();
  geometry::write_text(dir / (name + tag + "_sif.csv"), csv.str());
  st.files.push_back((dir / (name + tag + "_sif.csv")).string());
  if (!previous.empty()) {
    geometry::write_text(dir / (name + tag + "_points.csv"), point_map_csv(previous));
    st.files.push_back((dir / (name + tag + "_points.csv")).string());
  }
}

// The largest K_eff of the step (over every front point).
double k_eff_max(const GrowthStep& st, double poisson) {
  double k = 0.0;
  for (const GrowthCrack& c : st.cracks)
    for (const GrowthPoint& p : c.points) k = std::max(k, fracture::k_eff(p.k1, p.k2, p.k3, poisson));
  return k;
}

struct Grown {
  geometry::TetMesh mesh;
  std::vector<Index> previous;
  double cycles = 0.0;
};

// One step's mesh part: the fronts advanced, the cracks extended, the zone remeshed.
Grown grow_step(const geometry::TetMesh& mesh, const geometry::CrackedSurface& state,
                const std::vector<fracture::FrontSif>& fronts, const Scenario& s,
                const std::filesystem::path& fronts_file, GrowthStep& st, GrowthStep& next) {
  const fracture::GrowthLaw law = law_of(s);
  std::vector<cracks::FrontExtension> ext(state.crack_names.size());
  double cycles = HUGE_VAL;
  for (const fracture::FrontSif& f : fronts) {
    const auto k = std::find(state.crack_names.begin(), state.crack_names.end(), f.crack) - state.crack_names.begin();
    const double h = front_size_of(s, f.crack);
    const fracture::FrontAdvance adv = fracture::advance_front(f, law, h);
    ext[k] = {adv.front, h};
    cycles = std::min(cycles, adv.cycles);
    for (GrowthCrack& c : st.cracks)
      if (c.name == f.crack)
        for (std::size_t i = 0; i < c.points.size() && i < adv.points.size(); ++i) {
          c.points[i].dk_eff = adv.points[i].dk_eff;
          c.points[i].da = adv.points[i].da;
          c.points[i].kink = adv.points[i].kink;
        }
  }
  // The new fronts, before the remesh (crackmesh remesh takes them, to redo a step that failed).
  std::ostringstream csv;
  csv << "crack,index,x,y,z\n";
  for (std::size_t k = 0; k < ext.size(); ++k)
    for (std::size_t i = 0; i < ext[k].front.size(); ++i) {
      char row[256];
      const Vec3& p = ext[k].front[i];
      std::snprintf(row, sizeof row, "%s,%zu,%.17g,%.17g,%.17g\n", state.crack_names[k].c_str(), i, p.x, p.y, p.z);
      csv << row;
    }
  geometry::write_text(fronts_file, csv.str());
  st.files.push_back(fronts_file.string());

  RemeshParams rp;
  rp.zone = s.growth->zone;
  rp.zone_params.mesher.min_size = s.mesh.min_size;
  rp.zone_params.mesher.max_tets = max_tets();
  rp.zone_params.mesher.max_size = s.mesh.max_size;
  if (s.mesh.grading > 0) rp.zone_params.mesher.grading = rp.zone_params.front_grading = s.mesh.grading;
  rp.zone_params.improve = s.mesh.improve;
  FrontRemesh fr = remesh_fronts(mesh, state, ext, rp);
  const volume::ZoneStats& zs = fr.result.stats;
  next.zone_tets = zs.zone_tets;
  next.zone_share = static_cast<double>(zs.zone_tets) / static_cast<double>(std::max<Index>(1, mesh.nb_tets()));
  next.zone_widened = fr.widened;
  next.zone_quality = zs.quality;
  next.seconds_extend = fr.seconds_extend;
  next.seconds_zone = fr.seconds_zone;
  next.seconds_refill = zs.seconds_refill;
  next.seconds_improve = zs.seconds_improve;
  next.seconds_validate = zs.seconds_validate;
  next.seconds_mesh = fr.seconds_total;
  return {std::move(fr.result.mesh), std::move(fr.result.previous), std::isfinite(cycles) ? cycles : 0.0};
}

nlohmann::json step_json(const GrowthStep& st) {
  nlohmann::json cracks = nlohmann::json::array();
  for (const GrowthCrack& c : st.cracks) {
    nlohmann::json points = nlohmann::json::array();
    for (const GrowthPoint& p : c.points)
      points.push_back({{"x", p.at.x},
                        {"y", p.at.y},
                        {"z", p.at.z},
                        {"K_I", p.k1},
                        {"K_II", p.k2},
                        {"K_III", p.k3},
                        {"dK_eff", p.dk_eff},
                        {"da", p.da},
                        {"kink_deg", p.kink * 180.0 / M_PI}});
    cracks.push_back({{"crack", c.name}, {"closed", c.closed}, {"points", points}});
  }
  return {{"step", st.step},
          {"cycles", st.cycles},
          {"points", st.points},
          {"tets", st.tets},
          {"zone_tets", st.zone_tets},
          {"zone_share", st.zone_share},
          {"zone_widened", st.zone_widened},
          {"zone_alpha_min", st.zone_tets ? st.zone_quality.alpha_min : 0.0},
          {"zone_alpha_mean", st.zone_tets ? st.zone_quality.alpha_mean : 0.0},
          {"seconds",
           {{"solve", st.seconds_solve},
            {"extend", st.seconds_extend},
            {"zone", st.seconds_zone},
            {"refill", st.seconds_refill},
            {"improve", st.seconds_improve},
            {"validate", st.seconds_validate},
            {"mesh", st.seconds_mesh}}},
          {"files", st.files},
          {"cracks", cracks}};
}

void write_results(const Scenario& s, const std::filesystem::path& dir, GrowthResult& r) {
  const std::string name = s.file.stem().string();
  nlohmann::json steps = nlohmann::json::array();
  std::ostringstream csv;
  csv << "step,cycles,crack,index,x,y,z,K_I,K_II,K_III,dK_eff,da,kink_deg,tets,zone_tets,zone_share\n";
  for (const GrowthStep& st : r.steps) {
    steps.push_back(step_json(st));
    for (const GrowthCrack& c : st.cracks)
      for (std::size_t i = 0; i < c.points.size(); ++i) {
        const GrowthPoint& p = c.points[i];
        char row[600];
        std::snprintf(row, sizeof row, "%d,%.10g,%s,%zu,%.10g,%.10g,%.10g,%.8g,%.8g,%.8g,%.8g,%.8g,%.6g,%lld,%lld,%.6g\n",
                      st.step, st.cycles, c.name.c_str(), i, p.at.x, p.at.y, p.at.z, p.k1, p.k2, p.k3, p.dk_eff, p.da,
                      p.kink * 180.0 / M_PI, static_cast<long long>(st.tets), static_cast<long long>(st.zone_tets),
                      st.zone_share);
        csv << row;
      }
  }
  r.json = dir / (name + "_growth.json");
  r.csv = dir / (name + "_growth.csv");
  geometry::write_text(r.json, nlohmann::json{{"scenario", s.file.string()},
                                              {"report", (dir / (name + "_growth.html")).string()},
                                              {"stop", r.stop},
                                              {"failed", r.failed},
                                              {"steps", steps}}
                                       .dump(2) +
                                   "\n");
  geometry::write_text(r.csv, csv.str());
  r.report = dir / (name + "_growth.html");
  geometry::write_text(r.report, growth_report(s, r));
}

void print_step(const GrowthStep& st, double poisson) {
  double kmin = HUGE_VAL, kmax = 0.0;
  for (const GrowthCrack& c : st.cracks)
    for (const GrowthPoint& p : c.points) {
      kmin = std::min(kmin, p.k1);
      kmax = std::max(kmax, p.k1);
    }
  std::printf("step %3d: %lld tets, K_I %.4g..%.4g, K_eff max %.4g, cycles %.4g", st.step,
              static_cast<long long>(st.tets), kmin, kmax, k_eff_max(st, poisson), st.cycles);
  if (st.zone_tets)
    std::printf("; zone %lld tets (%.1f%%), alpha min %.3f mean %.3f, mesh %.2f s", static_cast<long long>(st.zone_tets),
                100.0 * st.zone_share, st.zone_quality.alpha_min, st.zone_quality.alpha_mean, st.seconds_mesh);
  if (st.zone_widened) std::printf(" (zone widened %d x after a failed refill)", st.zone_widened);
  std::printf("; solve %.2f s\n", st.seconds_solve);
  std::fflush(stdout);
}

}  // namespace

std::string point_map_csv(const std::vector<Index>& previous) {
  std::ostringstream map;
  map << "id,previous_id\n";
  for (std::size_t v = 0; v < previous.size(); ++v) map << v << ',' << previous[v] << '\n';
  return map.str();
}

FrontRemesh remesh_fronts(const geometry::TetMesh& mesh, const geometry::CrackedSurface& state,
                          const std::vector<cracks::FrontExtension>& fronts, const RemeshParams& params) {
  const auto t0 = Clock::now();
  FrontRemesh out;
  const cracks::CrackExtension extended = cracks::extend_cracks(state, fronts);
  out.seconds_extend = since(t0);
  double widest = 0.0;
  for (const cracks::FrontExtension& f : fronts)
    if (!f.front.empty()) widest = std::max(widest, f.front_size);
  if (extended.band.empty()) throw Error(ErrorCode::InvalidArgument, "no crack has a new front: nothing to remesh");
  const auto t1 = Clock::now();
  // The zone: the tets around the band, and ahead of it those too coarse for the new
  // front's grading (a front grown out of the region graded from where it started).
  volume::ZoneGrading grading;
  grading.size = widest;
  grading.grading = params.zone_params.front_grading > 0 ? params.zone_params.front_grading : 0.3;
  std::vector<char> zone = volume::zone_tets(mesh, state, extended.band, params.zone * widest, &grading);
  out.seconds_zone = since(t1);
  // A cavity the advancing front cannot close is tried again one layer of tets wider (other
  // walls), twice at most; the first failure's message is the one reported.
  for (std::string first_failure;; ++out.widened) {
    try {
      out.result = volume::remesh_zone(mesh, zone, extended.boundary, params.zone_params);
      break;
    } catch (const Error& e) {
      if (e.code() != ErrorCode::MeshingFailed) throw;
      if (first_failure.empty()) first_failure = e.what();
      if (out.widened == 2) throw Error(ErrorCode::MeshingFailed, first_failure + " (and with the zone widened twice)");
      zone = volume::widen_zone(mesh, state, zone);
    }
  }
  out.seconds_total = since(t0);
  return out;
}

GrowthResult run_growth(const Scenario& scenario, const RunOptions& options, const GrowOptions& grow) {
  check_scenario(scenario);
  const int steps = grow.steps > 0 ? grow.steps : scenario.growth->steps;
  const std::filesystem::path dir =
      grow.out_dir.empty() ? std::filesystem::path("out") / scenario.file.stem() / "growth" : grow.out_dir;
  fracture::CalculixJob job{dir / "job", scenario.file.stem().string(), grow.ccx};
  fracture::check_calculix(job);

  // Step 0: the scenario's mesh, linear (each step makes its quadratic copy for the solver).
  Scenario first = scenario;
  first.mesh.order = 1;
  first.mesh.quarter_point = false;
  first.outputs.clear();
  first.report.reset();
  RunResult run;
  run_scenario(first, options, &run);

  GrowthResult result;
  geometry::TetMesh mesh = std::move(run.mesh);
  std::vector<Index> previous;
  GrowthStep st;
  double cycles = 0.0;
  for (int step = 0;; ++step) {
    st.step = step;
    st.cycles = cycles;
    st.points = mesh.nb_points();
    st.tets = mesh.nb_tets();
    // The mesh's cracks, once a step: the solver's model, the written mesh and the growth use them.
    const geometry::CrackedSurface state = volume::crack_state(mesh);
    std::vector<fracture::FrontSif> fronts;
    try {
      live(options, step, "K along the fronts (CalculiX) ...");
      fronts = solve_k(mesh, state, run, scenario, job, st);
      clear_live(options);
      write_step(mesh, state, scenario, dir, previous, st);
    } catch (const Error& e) {
      clear_live(options);
      if (e.code() == ErrorCode::Stopped) throw;
      result.failed = true;
      result.stop = "step " + std::to_string(step) + ": " + e.what();
      break;
    }
    if (!options.quiet) print_step(st, scenario.analysis->poisson);
    GrowthStep next;
    if (step == steps) {
      result.stop = "steps";
    } else if (scenario.growth->k_c > 0 && k_eff_max(st, scenario.analysis->poisson) >= scenario.growth->k_c) {
      result.stop = "K_c";
    } else {
      try {
        live(options, step + 1, "fronts advanced, cracks extended, zone remeshed ...");
        const std::filesystem::path fronts_file =
            dir / (scenario.file.stem().string() + step_tag(step) + "_fronts.csv");
        Grown g = grow_step(mesh, state, fronts, scenario, fronts_file, st, next);
        mesh = std::move(g.mesh);
        previous = std::move(g.previous);
        cycles += g.cycles;
      } catch (const Error& e) {
        if (e.code() == ErrorCode::Stopped) throw;
        result.failed = true;
        result.stop = "step " + std::to_string(step + 1) + ": " + e.what();
      }
      clear_live(options);
    }
    result.steps.push_back(std::move(st));
    if (!result.stop.empty()) break;
    st = std::move(next);
  }
  write_results(scenario, dir, result);
  return result;
}

}  // namespace crackmesh::app
