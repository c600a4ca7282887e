// The pipeline of `crackmesh run` (see pipeline.h).
#include "pipeline.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>

#include "crackmesh/cracks/insert.h"
#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "crackmesh/geometry/quadratic.h"
#include "crackmesh/geometry/stop.h"
#include "crackmesh/surface/cad.h"
#include "crackmesh/volume/improve.h"
#include "crackmesh/volume/mesher.h"
#include "crackmesh/volume/validate.h"
#include "json_out.h"
#include "report.h"

namespace crackmesh::app {

using geometry::Error;
using geometry::ErrorCode;

namespace {

using Clock = std::chrono::steady_clock;

// Runs the stages in order: a live line while one runs (progress), its time when it ends,
// and errors prefixed with the stage's name.
class Stages {
 public:
  Stages(const RunOptions& options, RunSummary& summary, int count)
      : options_(options), summary_(summary), count_(count) {}

  template <class Work>
  void run(const char* name, Work&& work) {
    geometry::check_stop();
    ++index_;
    current_ = name;
    if (options_.progress) {
      std::fprintf(stderr, "\r  [%d/%d] %-12s ...%30s", index_, count_, name, "");
      std::fflush(stderr);
    }
    const auto t0 = Clock::now();
    std::string detail;
    try {
      detail = work();
    } catch (const Error& e) {
      if (options_.progress) std::fprintf(stderr, "\r%72s\r", "");
      throw Error(e.code(), std::string(name) + ": " + e.what());
    }
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    summary_.stages.push_back({name, seconds});
    if (options_.progress) std::fprintf(stderr, "\r%72s\r", "");
    if (!options_.quiet) {
      std::printf("  [%d/%d] %-12s %8.3f s  %s\n", index_, count_, name, seconds, detail.c_str());
      std::fflush(stdout);
    }
  }

  // A live line inside the current stage (terminal only).
  void progress(const std::string& text) const {
    if (!options_.progress) return;
    std::fprintf(stderr, "\r  [%d/%d] %-12s %-40s", index_, count_, current_, text.c_str());
    std::fflush(stderr);
  }

 private:
  const RunOptions& options_;
  RunSummary& summary_;
  int count_;
  int index_ = 0;
  const char* current_ = "";
};

std::string fmt(const char* format, auto... args) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer, format, args...);
  return buffer;
}

// Every output's folder exists (made when missing) and takes a file, before any work.
void prepare_outputs(const Scenario& s) {
  std::vector<std::pair<std::filesystem::path, std::string>> files;
  for (std::size_t i = 0; i < s.outputs.size(); ++i)
    files.push_back({s.outputs[i], "outputs[" + std::to_string(i) + "]"});
  if (s.report) files.push_back({*s.report, "report"});
  for (const auto& [path, key] : files) {
    const std::filesystem::path dir = path.parent_path().empty() ? "." : path.parent_path();
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir))
      throw Error(ErrorCode::FileWrite, s.file.string() + ": " + key + ": cannot make the folder " + dir.string() +
                                            (ec ? ": " + ec.message() : ""));
    if (access(dir.c_str(), W_OK) != 0)
      throw Error(ErrorCode::FileWrite,
                  s.file.string() + ": " + key + ": the folder " + dir.string() + " is not writable");
  }
}

// The patch ids a load or support names: numbers are CAD face ids, words patch names.
void check_face_names(const Scenario& s, const geometry::SurfaceMesh& surface, const surface::CadModel* cad) {
  if (!s.analysis) return;
  std::set<std::string> known;
  std::set<geometry::Index> ids(surface.patch.begin(), surface.patch.end());
  for (const auto& [id, name] : surface.patch_names) known.insert(name);
  if (cad)
    for (const auto& [id, name] : cad->info().face_names) known.insert(name);  // x_min for x_min_1 and x_min_2
  std::vector<std::string> names(known.begin(), known.end());
  auto check = [&](const std::vector<std::string>& faces, const Where& where) {
    for (const std::string& f : faces) {
      const bool numeric =
          !f.empty() && std::all_of(f.begin(), f.end(), [](unsigned char c) { return std::isdigit(c); });
      if (numeric ? ids.count(std::stoi(f)) > 0 : known.count(f) > 0) continue;
      const std::string near = closest_word(f, names);
      throw Error(ErrorCode::InvalidArgument, where.at() + ".faces: the model has no face \"" + f + "\"" +
                                                  (near.empty() ? std::string() : "; did you mean \"" + near + "\"?"));
    }
  };
  for (const LoadSpec& l : s.analysis->loads) check(l.faces, l.where);
  for (const SupportSpec& l : s.analysis->supports) check(l.faces, l.where);
}

// Each crack's front and the mesh around it.
std::vector<CrackSummary> crack_summaries(const Scenario& s, const geometry::CrackedSurface& c,
                                          const geometry::TetMesh& mesh) {
  std::vector<CrackSummary> out;
  std::vector<int> front_of(mesh.points.size(), -1);
  for (std::size_t k = 0; k < c.fronts.size(); ++k)
    for (geometry::Index v : c.fronts[k].points) front_of[v] = static_cast<int>(k);
  std::vector<double> edge_sum(c.fronts.size(), 0.0);
  std::vector<std::int64_t> edge_count(c.fronts.size(), 0), tets(c.fronts.size(), 0);
  for (const geometry::Tet& t : mesh.tets) {
    std::set<int> touched;
    for (int i = 0; i < 4; ++i) {
      const int k = front_of[t[i]];
      if (k < 0) continue;
      touched.insert(k);
      for (int j = 0; j < 4; ++j)
        if (j != i) {
          edge_sum[k] += geometry::distance(mesh.points[t[i]], mesh.points[t[j]]);
          ++edge_count[k];
        }
    }
    for (int k : touched) ++tets[k];
  }
  for (std::size_t k = 0; k < c.fronts.size(); ++k) {
    const cracks::CrackSpec& spec = s.cracks[k];
    CrackSummary cs;
    cs.name = spec.name;
    cs.type = cracks::type_name(spec.shape);
    if (const auto* p = std::get_if<cracks::PennyCrack>(&spec.shape)) {
      cs.center = p->center;
      cs.normal = geometry::normalized(p->normal);
      cs.extent = p->radius;
    } else if (const auto* e = std::get_if<cracks::EllipticalCrack>(&spec.shape)) {
      cs.center = e->center;
      cs.normal = geometry::normalized(e->normal);
      cs.extent = std::max(e->a, e->c);
    }
    // The crack's upper faces (the lower ones are at the same place).
    std::vector<std::size_t> upper;
    for (std::size_t t = 0; t < c.surface.triangles.size(); ++t)
      if (c.crack[t] == static_cast<geometry::Index>(k) && c.side[t] > 0) upper.push_back(t);
    const auto& P = c.surface.points;
    if (cs.extent == 0.0) {
      // From the surface (read from a file, or clipped by the body): its centroid,
      // area-weighted normal and reach.
      geometry::Vec3 centre{}, normal{};
      for (std::size_t t : upper) {
        const auto& tri = c.surface.triangles[t];
        normal -= geometry::cross(P[tri[1]] - P[tri[0]], P[tri[2]] - P[tri[0]]);  // upper faces face away from it
        for (geometry::Index v : tri) centre += P[v];
      }
      cs.center = centre / static_cast<double>(std::max<std::size_t>(3 * upper.size(), 1));
      cs.normal = geometry::normalized(normal);
      for (std::size_t t : upper)
        for (geometry::Index v : c.surface.triangles[t])
          cs.extent = std::max(cs.extent, geometry::distance(P[v], cs.center));
    }
    cs.front_size = spec.front_size;
    const geometry::CrackFront& f = c.fronts[k];
    cs.front_points = static_cast<std::int64_t>(f.points.size());
    cs.closed = f.closed;
    cs.crack_triangles = static_cast<std::int64_t>(upper.size());
    std::set<geometry::Index> twinned;  // upper points off the front
    for (std::size_t t : upper)
      for (geometry::Index v : c.surface.triangles[t])
        if (c.twin[v] != geometry::NO_INDEX) twinned.insert(v);
    cs.twins = static_cast<std::int64_t>(twinned.size());
    const std::size_t n = f.points.size(), edges = f.closed ? n : n - 1;
    cs.front_edge_min = HUGE_VAL;
    for (std::size_t i = 0; i < edges; ++i) {
      const double l = geometry::distance(mesh.points[f.points[i]], mesh.points[f.points[(i + 1) % n]]);
      cs.front_edges.push_back(l);
      cs.front_edge_min = std::min(cs.front_edge_min, l);
      cs.front_edge_max = std::max(cs.front_edge_max, l);
      cs.front_edge_mean += l / static_cast<double>(edges);
    }
    cs.front_tets = tets[k];
    cs.front_element_size = edge_count[k] ? edge_sum[k] / static_cast<double>(edge_count[k]) : 0.0;
    out.push_back(cs);
  }
  return out;
}

}  // namespace

namespace {

// The length of a crack's front (0 when the shape does not tell: a through crack's depends
// on the body, a surface from a file's on its border).
double front_length(const cracks::CrackShape& shape) {
  auto ellipse = [](double a, double c) {  // Ramanujan's perimeter
    const double h = (a - c) * (a - c) / ((a + c) * (a + c));
    return M_PI * (a + c) * (1.0 + 3.0 * h / (10.0 + std::sqrt(4.0 - 3.0 * h)));
  };
  if (const auto* p = std::get_if<cracks::PennyCrack>(&shape)) return 2.0 * M_PI * p->radius;
  if (const auto* e = std::get_if<cracks::EllipticalCrack>(&shape)) return ellipse(e->a, e->c);
  if (const auto* e = std::get_if<cracks::SemiEllipticalCrack>(&shape)) return 0.5 * ellipse(e->a, e->c);
  if (const auto* e = std::get_if<cracks::QuarterEllipticalCrack>(&shape)) return 0.25 * ellipse(e->a, e->c);
  return 0.0;
}

}  // namespace

double estimated_tets(double volume, double size, const std::vector<cracks::CrackSpec>& cracks, double grading) {
  double n = size > 0 ? 2.5 * volume / (size * size * size) : 0.0;
  const double g = grading > 0 ? grading : 0.3;
  for (const cracks::CrackSpec& c : cracks)
    if (c.front_size > 0) n += 3.0 * front_length(c.shape) / (g * g * c.front_size);
  return n;
}

void check_tet_estimate(const std::string& where, double volume, double size,
                        const std::vector<cracks::CrackSpec>& cracks, double grading) {
  const double n = estimated_tets(volume, size, cracks, grading);
  if (!(n > static_cast<double>(max_tets()))) return;
  throw Error(ErrorCode::InvalidArgument,
              fmt("%s: the mesh would have at least %.3g tets (volume %.6g at size %g%s), above --max-tets %lld; "
                  "raise the size or --max-tets",
                  where.c_str(), n, volume, size, cracks.empty() ? "" : ", and the crack fronts",
                  static_cast<long long>(max_tets())));
}

RunSummary run_scenario(const Scenario& s, const RunOptions& options, RunResult* result) {
  RunSummary sum;
  sum.scenario = s.file.string();
  sum.units = s.units;
  sum.improve = s.mesh.improve;
  // What cannot be written is refused before any work.
  if (s.mesh.order == 2)
    for (const auto& out : s.outputs)
      if (out.extension() == ".mesh")
        throw Error(ErrorCode::InvalidArgument, s.mesh.where.at() + ".order: " + out.string() +
                                                    ": Medit .mesh holds linear tets only; write .msh, .vtu or .inp "
                                                    "for order 2");
  prepare_outputs(s);

  Stages stages(options, sum, s.mesh.order == 2 ? 8 : 7);
  std::optional<surface::CadModel> cad;
  geometry::SurfaceMesh surface;
  stages.run("import", [&] {
    if (s.model.primitive) {
      cad = surface::make_primitive(*s.model.primitive);
      sum.model = s.model.primitive_name + " primitive";
    } else if (surface::is_cad_file(s.model.file)) {
      surface::ImportParams ip;
      ip.assembly = s.mesh.assembly;
      cad = surface::import_cad(s.model.file, ip);
      sum.model = s.model.file.string();
    } else {
      surface = geometry::read_surface(s.model.file);
      sum.model = s.model.file.string();
      return fmt("%s: surface mesh, %zu points, %zu triangles", sum.model.c_str(), surface.points.size(),
                 surface.triangles.size());
    }
    const surface::CadInfo& info = cad->info();
    sum.cad_faces = info.faces;
    // Lengths are in the model's units: a scenario that names others would be off by their
    // ratio. Without `units`, the model's are reported.
    if (!s.model.primitive && info.units.find(' ') == std::string::npos) {
      if (!s.units_where)
        sum.units = info.units;
      else if (s.units != info.units)
        throw Error(ErrorCode::InvalidArgument, s.units_where->at() + ": " + s.units + ", but " + sum.model +
                                                    " is in " + info.units +
                                                    " (the scenario's lengths are in the model's units)");
    }
    sum.overlaps = info.overlaps;
    std::string overlaps;
    for (const surface::CadInfo::Overlap& o : info.overlaps)
      overlaps += fmt("%s solids %d and %d share %.6g", overlaps.empty() ? "; overlaps:" : ",", o.a, o.b, o.volume);
    return fmt("%s: %d solids, %d faces, %d edges, volume %.6g%s", sum.model.c_str(), info.solids, info.faces,
               info.edges, info.volume, overlaps.c_str());
  });

  if (cad) check_tet_estimate(s.mesh.where.at() + ".size", cad->info().volume, s.mesh.size, s.cracks, s.mesh.grading);

  stages.run("triangulate", [&] {
    if (!cad) {
      if (!s.mesh.face_sizes.empty())
        throw Error(
            ErrorCode::InvalidArgument,
            s.mesh.where.at() + ".face_sizes: per-face sizes need a CAD model or primitive, not a surface mesh");
      return std::string("kept the model's own triangles");
    }
    surface::TriangulationParams tp;
    tp.size = s.mesh.size;
    tp.deflection =
        s.mesh.deflection > 0 ? s.mesh.deflection : (s.mesh.curvature > 0 ? s.mesh.curvature * s.mesh.size : 0.0);
    if (s.mesh.angle > 0) tp.angle_deg = s.mesh.angle;
    tp.remesh = true;  // the scenario's sizes are edge lengths, which only remeshing controls
    tp.face_sizes = s.mesh.face_sizes;
    tp.min_size = s.mesh.min_size;
    tp.max_size = s.mesh.max_size;
    if (s.mesh.grading > 0) tp.grading = s.mesh.grading;
    sum.sizing.emplace();
    surface = surface::triangulate(*cad, tp, &*sum.sizing);
    return fmt("%zu points, %s (size %g)", surface.points.size(), describe_sizing(*sum.sizing).c_str(), s.mesh.size);
  });
  sum.surface_points = static_cast<std::int64_t>(surface.points.size());
  sum.surface_triangles = static_cast<std::int64_t>(surface.triangles.size());
  for (const auto& [id, name] : surface.patch_names) sum.patches.push_back({std::to_string(id), name});
  check_face_names(s, surface, cad ? &*cad : nullptr);

  geometry::CrackedSurface cracked;
  stages.run("cracks", [&] {
    if (s.cracks.empty()) return std::string("none");
    cracks::CrackMeshParams cp;
    cp.far_size = s.mesh.size;
    if (s.mesh.grading > 0) cp.growth = s.mesh.grading;
    cracked = cracks::insert(surface, s.cracks, cp, cad ? &*cad : nullptr);
    std::size_t twins = 0;
    for (geometry::Index t : cracked.twin) twins += t != geometry::NO_INDEX;
    std::size_t crack_triangles = 0;
    for (std::int8_t side : cracked.side) crack_triangles += side > 0;
    return fmt("%zu cracks, %zu crack triangles per side, %zu twin points", s.cracks.size(), crack_triangles,
               twins / 2);
  });
  const bool has_cracks = cracked.has_cracks();
  if (has_cracks) {
    sum.surface_points = cracked.surface.nb_points();
    sum.surface_triangles = cracked.surface.nb_triangles();
    sum.patches.clear();
    for (const auto& [id, name] : cracked.surface.patch_names) sum.patches.push_back({std::to_string(id), name});
  }

  geometry::TetMesh mesh;
  volume::MesherStats ms;
  stages.run("volume", [&] {
    volume::MesherParams mp;
    mp.min_size = s.mesh.min_size;
    mp.max_size = s.mesh.max_size;
    mp.max_tets = max_tets();
    if (s.mesh.grading > 0) mp.grading = s.mesh.grading;
    mp.progress = [&](std::int64_t tets, std::int64_t faces) {
      stages.progress(fmt("%lld tets, %lld front faces", static_cast<long long>(tets), static_cast<long long>(faces)));
    };
    mesh = has_cracks ? volume::generate(cracked, mp, &ms) : volume::generate(surface, mp, &ms);
    return fmt("%lld tets, %lld points; octree %.3f s, front %.3f s (%.0f tets/s)", static_cast<long long>(ms.tets),
               static_cast<long long>(mesh.points.size()), ms.seconds_octree, ms.seconds_front,
               ms.seconds_front > 0 ? static_cast<double>(ms.tets) / ms.seconds_front : 0.0);
  });
  sum.inserted_points = ms.inserted_points;
  sum.geometry_tets = ms.geometry_tets;
  sum.topology_tets = ms.topology_tets;
  sum.backtracking_tets = ms.backtracking_tets;
  sum.backtracks = ms.backtracks;
  sum.generated = geometry::quality_stats(mesh);

  stages.run("improve", [&] {
    if (!s.mesh.improve) {
      sum.improved = sum.generated;
      return std::string("off (mesh.improve: false)");
    }
    volume::ImproveStats is;
    volume::ImproveParams ip;
    if (has_cracks) ip.point_side = cracked.point_side;
    volume::improve(mesh, ip, &is);
    sum.improved = geometry::quality_stats(mesh);
    sum.worst_tets = limited_tets(mesh, &sum.limited_tets);
    return fmt("alpha min %.3f -> %.3f, mean %.3f -> %.3f, below 0.1: %lld -> %lld", sum.generated.alpha_min,
               sum.improved.alpha_min, sum.generated.alpha_mean, sum.improved.alpha_mean,
               static_cast<long long>(sum.generated.alpha_below_01),
               static_cast<long long>(sum.improved.alpha_below_01));
  });

  stages.run("validate", [&] {
    const volume::ValidationReport report =
        has_cracks ? volume::validate(mesh, cracked) : volume::validate(mesh, surface);
    if (!report.ok())
      throw Error(ErrorCode::MeshingFailed, "the mesh fails validation, nothing written:\n" + report.describe());
    sum.volume_error = report.relative_volume_error;
    return fmt("boundary kept exactly, all tets positive, volume error %.2e%s", report.relative_volume_error,
               has_cracks ? ", every crack opens (no tet joins its sides)" : "");
  });
  if (has_cracks) {
    sum.cracks = crack_summaries(s, cracked, mesh);
    // Each front as a named polyline (a curve in .msh, an ordered node set in .inp).
    for (std::size_t k = 0; k < cracked.fronts.size(); ++k)
      mesh.lines.push_back({cracked.crack_names[k] + "_front", cracked.fronts[k].points, cracked.fronts[k].closed});
  }
  if (s.mesh.order == 2)
    stages.run("quadratic", [&] {
      geometry::QuadraticParams qp;
      std::map<geometry::Index, std::optional<surface::FaceMap>> maps;
      if (cad)
        qp.place_boundary = [&](geometry::Index patch, geometry::Index other, const geometry::Vec3& a,
                                const geometry::Vec3& b, const geometry::Vec3& mid) {
          auto map_of = [&](geometry::Index id) -> const surface::FaceMap* {
            if (id < 1 || id > cad->info().faces) return nullptr;  // a crack face: planar
            auto& map = maps[id];
            if (!map) map = surface::face_map(*cad, id);
            return &*map;
          };
          const surface::FaceMap* first = map_of(patch);
          const surface::FaceMap* second = other == geometry::NO_INDEX ? nullptr : map_of(other);
          auto onto = [&](const surface::FaceMap* map, const geometry::Vec3& q) {
            const surface::FaceMap::UV ua = map->uv(a);
            return map->point(map->uv(q, &ua));
          };
          geometry::Vec3 p = mid;
          if (first && second) {
            // On the CAD edge between two faces: alternate projections meet on it.
            for (int k = 0; k < 8; ++k) p = onto(k % 2 ? second : first, p);
          } else if (first || second) {
            p = onto(first ? first : second, p);
          }
          // A projection far off the chord failed: keep the midpoint.
          return geometry::distance(p, mid) < 0.25 * geometry::distance(a, b) ? p : mid;
        };
      if (s.mesh.quarter_point)
        for (const geometry::CrackFront& f : cracked.fronts)
          qp.quarter_point_at.insert(qp.quarter_point_at.end(), f.points.begin(), f.points.end());
      const geometry::QuadraticStats qs = geometry::make_quadratic(mesh, qp);
      return fmt("10-node tets: %lld edge points, %lld on CAD faces (%lld kept straight), %lld quarter points",
                 static_cast<long long>(qs.edge_points), static_cast<long long>(qs.curved - qs.straightened),
                 static_cast<long long>(qs.straightened), static_cast<long long>(qs.quarter_points));
    });
  sum.points = mesh.nb_points();
  sum.tets = mesh.nb_tets();
  sum.regions = mesh.region.empty() ? 0 : *std::max_element(mesh.region.begin(), mesh.region.end()) + 1;

  stages.run("write", [&] {
    std::string list;
    for (const auto& out : s.outputs) {
      geometry::write_volume(mesh, out);
      sum.outputs.push_back(out.string());
      list += (list.empty() ? "" : ", ") + out.string();
    }
    if (s.report) {
      sum.report = s.report->string();
      geometry::write_text(*s.report, html_report(sum, mesh));
      list += ", " + s.report->string();
    }
    return list;
  });
  if (result) {
    result->mesh = std::move(mesh);
    result->cracked = std::move(cracked);
    if (cad) result->face_names = cad->info().face_names;
  }
  return sum;
}

std::vector<LimitedTet> limited_tets(const geometry::TetMesh& mesh, std::int64_t* count) {
  std::size_t n = 0;
  std::vector<LimitedTet> out;
  for (const volume::BadTet& b : volume::bad_tets(mesh, 0.1, 5, &n)) {
    LimitedTet t;
    t.alpha = b.alpha;
    t.centre = b.centre;
    if (b.boundary_triangle != geometry::NO_INDEX) {
      t.boundary_triangle = b.boundary_triangle;
      t.patch = geometry::patch_name(mesh.patch_names, b.patch, "patch");
    }
    t.triangle_min_angle = b.triangle_min_angle;
    t.fixed = b.fixed;
    t.sharp_edge_angle = b.sharp_edge_angle;
    t.on_sharp_edge = b.sharp_edge_on_tet;
    for (int s = 0; s < 2 && b.sharp_edge_angle > 0.0; ++s)
      t.sharp_edge_patches[s] = geometry::patch_name(mesh.patch_names, b.sharp_edge_patches[s], "patch");
    out.push_back(std::move(t));
  }
  *count = static_cast<std::int64_t>(n);
  return out;
}

std::string describe_sizing(const surface::TriangulationReport& report) {
  const auto count = [](double n) {
    std::string digits = std::to_string(static_cast<long long>(std::llround(n))), out;
    for (std::size_t i = 0; i < digits.size(); ++i) {
      if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
      out += digits[i];
    }
    return out;
  };
  std::string out = count(static_cast<double>(report.triangles)) + " triangles";
  if (report.plain_triangles > 0)
    out += fmt(", %.2fx the %s of the plain size", static_cast<double>(report.triangles) / report.plain_triangles,
               count(report.plain_triangles).c_str());
  std::vector<std::pair<std::int64_t, std::string>> finer;
  for (const auto& [rule, n] : report.by_rule)
    if (rule != "size" && n > 0) finer.push_back({n, rule});
  std::sort(finer.begin(), finer.end(), std::greater<>());
  for (std::size_t k = 0; k < finer.size(); ++k)
    out += (k == 0 ? "; finer by " : ", ") + finer[k].second + " " + count(static_cast<double>(finer[k].first));
  return out;
}

std::string describe_sharp_edges(const surface::TriangulationReport& report, std::size_t pairs) {
  if (report.sharp_edges.empty()) return {};
  std::string out =
      fmt("knife edges (CAD faces meeting at less than %g deg inside the solid; no tet on them can be good):",
          geometry::SHARP_EDGE_DEG);
  for (std::size_t k = 0; k < report.sharp_edges.size() && k < pairs; ++k) {
    const surface::SharpEdge& e = report.sharp_edges[k];
    out += fmt("%s faces %d and %d at %.2g deg near (%g, %g, %g)", k == 0 ? "" : ";", e.faces[0], e.faces[1],
               e.angle_deg, e.at.x, e.at.y, e.at.z);
  }
  if (report.sharp_edges.size() > pairs) out += fmt("; %zu more pairs", report.sharp_edges.size() - pairs);
  return out;
}

std::string describe_surface_seconds(const surface::TriangulationReport& report) {
  std::string out;
  for (const auto& [step, seconds] : report.seconds)
    out += fmt("%s%s %.3f s", out.empty() ? "" : ", ", step.c_str(), seconds);
  return out;
}

std::vector<const surface::FaceSizing*> faces_by_excess(const surface::TriangulationReport& report) {
  std::vector<const surface::FaceSizing*> order;
  for (const surface::FaceSizing& f : report.faces) order.push_back(&f);
  std::stable_sort(order.begin(), order.end(), [](const auto* a, const auto* b) {
    return static_cast<double>(a->triangles) - a->plain_triangles >
           static_cast<double>(b->triangles) - b->plain_triangles;
  });
  return order;
}

std::string finer_rules(const std::map<std::string, std::int64_t>& by_rule) {
  std::string rules;
  for (const auto& [rule, n] : by_rule)
    if (rule != "size" && n > 0) rules += (rules.empty() ? "" : ", ") + rule + " " + std::to_string(n);
  return rules;
}

nlohmann::json sizing_json(const surface::TriangulationReport& report, const std::map<int, std::string>& face_names) {
  nlohmann::json faces = nlohmann::json::array();
  for (const surface::FaceSizing& f : report.faces) {
    const auto it = face_names.find(f.face);
    faces.push_back({{"face", f.face},
                     {"name", it != face_names.end() ? it->second : "face_" + std::to_string(f.face)},
                     {"target", f.target},
                     {"triangles", f.triangles},
                     {"plain_size_triangles", f.plain_triangles},
                     {"by_rule", f.by_rule}});
  }
  nlohmann::json sharp = nlohmann::json::array();
  for (const surface::SharpEdge& e : report.sharp_edges)
    sharp.push_back({{"faces", {e.faces[0], e.faces[1]}},
                     {"inner_angle_deg", e.angle_deg},
                     {"at", {e.at.x, e.at.y, e.at.z}},
                     {"edges", e.edges}});
  return {{"triangles", report.triangles},
          {"plain_size_triangles", report.plain_triangles},
          {"by_rule", report.by_rule},
          {"faces", faces},
          {"sharp_edges", sharp}};
}

std::string summary_json(const RunSummary& s) {
  nlohmann::json j;
  j["scenario"] = s.scenario;
  j["model"] = s.model;
  j["units"] = s.units;
  nlohmann::json stages = nlohmann::json::array();
  double total = 0.0;
  for (const StageTime& t : s.stages) {
    stages.push_back({{"name", t.name}, {"seconds", t.seconds}});
    total += t.seconds;
  }
  j["stages"] = stages;
  j["seconds"] = total;
  nlohmann::json overlaps = nlohmann::json::array();
  for (const surface::CadInfo::Overlap& o : s.overlaps)
    overlaps.push_back({{"solids", {o.a, o.b}}, {"volume", o.volume}});
  j["overlaps"] = overlaps;
  j["surface"] = {{"points", s.surface_points}, {"triangles", s.surface_triangles}, {"cad_faces", s.cad_faces}};
  nlohmann::json patches = nlohmann::json::object();
  for (const auto& [id, name] : s.patches) patches[id] = name;
  j["surface"]["patches"] = patches;
  if (s.sizing) {
    std::map<int, std::string> names;
    for (const auto& [id, name] : s.patches) names[std::atoi(id.c_str())] = name;
    j["surface"]["sizing"] = sizing_json(*s.sizing, names);
  }
  j["mesh"] = {{"points", s.points},
               {"tets", s.tets},
               {"regions", s.regions},
               {"inserted_points", s.inserted_points},
               {"volume_error", s.volume_error},
               {"phases",
                {{"geometry_tets", s.geometry_tets},
                 {"topology_tets", s.topology_tets},
                 {"backtracking_tets", s.backtracking_tets},
                 {"backtracks", s.backtracks}}}};
  j["quality"] = {{"generated", quality_json(s.generated)}, {"improved", quality_json(s.improved)}};
  nlohmann::json worst = nlohmann::json::array();
  for (const LimitedTet& t : s.worst_tets)
    worst.push_back(
        {{"alpha", t.alpha},
         {"centre", {t.centre.x, t.centre.y, t.centre.z}},
         {"boundary_triangle", t.boundary_triangle},
         {"patch", t.patch},
         {"triangle_min_angle", t.triangle_min_angle},
         {"all_points_on_boundary", t.fixed},
         {"sharp_edge", t.sharp_edge_angle > 0.0
                            ? nlohmann::json{{"inner_angle_deg", t.sharp_edge_angle},
                                             {"patches", {t.sharp_edge_patches[0], t.sharp_edge_patches[1]}},
                                             {"on_edge", t.on_sharp_edge}}
                            : nlohmann::json()}});
  j["below_alpha_01"] = {{"count", s.limited_tets}, {"worst", worst}};
  j["improve"] = s.improve;
  j["cracks"] = nlohmann::json::array();
  for (const CrackSummary& c : s.cracks)
    j["cracks"].push_back({{"name", c.name},
                           {"type", c.type},
                           {"front_size", c.front_size},
                           {"front",
                            {{"points", c.front_points},
                             {"closed", c.closed},
                             {"edge_min", c.front_edge_min},
                             {"edge_mean", c.front_edge_mean},
                             {"edge_max", c.front_edge_max},
                             {"tets", c.front_tets},
                             {"element_size", c.front_element_size}}},
                           {"twins", c.twins},
                           {"triangles_per_side", c.crack_triangles}});
  j["outputs"] = s.outputs;
  j["report"] = s.report ? nlohmann::json(*s.report) : nlohmann::json(nullptr);
  return j.dump(2) + "\n";
}

}  // namespace crackmesh::app
