// crackmesh volume SURFACE -o OUT: fill a closed surface with tets (advancing front).
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.h"
#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "crackmesh/geometry/predicates.h"
#include "crackmesh/geometry/quality.h"
#include "crackmesh/geometry/surface_check.h"
#include "crackmesh/surface/cad.h"
#include "crackmesh/volume/improve.h"
#include "crackmesh/volume/mesher.h"
#include "crackmesh/volume/validate.h"

namespace crackmesh::app {

// The alpha histograms before and after improvement side by side (the paper's Figs 16-18).
void print_histograms(const geometry::QualityStats& before, const geometry::QualityStats& after) {
  std::printf("  alpha histogram      generated     improved\n");
  for (int b = 0; b < 10; ++b)
    std::printf("  [%.1f, %.1f%c  %10.3f%%  %10.3f%%\n", b / 10.0, (b + 1) / 10.0, b == 9 ? ']' : ')',
                100.0 * before.alpha_histogram[b] / std::max<double>(1, before.tets),
                100.0 * after.alpha_histogram[b] / std::max<double>(1, after.tets));
}

void print_quality_row(const char* label, const geometry::QualityStats& q) {
  std::printf(
      "  %-10s %9lld tets  alpha avg %.4f min %.4f max %.4f  <0.1 %.3f%%  <0.2 %.3f%%  dihedral %.2f-%.2f deg\n", label,
      static_cast<long long>(q.tets), q.alpha_mean, q.alpha_min, q.alpha_max,
      100.0 * q.alpha_below_01 / std::max<double>(1, q.tets), 100.0 * q.alpha_below_02 / std::max<double>(1, q.tets),
      q.dihedral_min, q.dihedral_max);
}

void print_improve_stats(const char* prefix, const volume::ImproveStats& s) {
  std::printf(
      "  %s%.3f s: %lld smoothing moves, %lld optimised points, %lld edge removals, %lld face flips, "
      "%lld multi-face removals, %lld points removed, %lld cavities refilled (%lld of %lld by the front)\n",
      prefix, s.seconds, static_cast<long long>(s.smoothing_moves), static_cast<long long>(s.optimisation_moves),
      static_cast<long long>(s.edge_removals), static_cast<long long>(s.face_flips),
      static_cast<long long>(s.face_removals), static_cast<long long>(s.point_removals),
      static_cast<long long>(s.cavity_refills), static_cast<long long>(s.front_refills),
      static_cast<long long>(s.front_refill_attempts));
}

void print_limited_tets(std::int64_t count, const std::vector<LimitedTet>& worst) {
  if (count == 0) return;
  std::printf("  %lld tets below alpha 0.1 remain; the worst, with the boundary triangle that limits each:\n",
              static_cast<long long>(count));
  for (const LimitedTet& t : worst) {
    std::printf("    alpha %.4f at (%g, %g, %g)", t.alpha, t.centre.x, t.centre.y, t.centre.z);
    if (t.boundary_triangle < 0)
      std::printf(": away from the boundary\n");
    else
      std::printf(": boundary triangle %lld (%s, smallest angle %.1f deg)%s",
                  static_cast<long long>(t.boundary_triangle), t.patch.c_str(), t.triangle_min_angle,
                  t.fixed ? ", all four points on the boundary" : "");
    if (t.sharp_edge_angle > 0.0 && t.on_sharp_edge)
      std::printf("; on an edge where %s and %s meet at %.2g deg inside the solid (no tet there can be good)",
                  t.sharp_edge_patches[0].c_str(), t.sharp_edge_patches[1].c_str(), t.sharp_edge_angle);
    else if (t.sharp_edge_angle > 0.0)
      std::printf(
          "; between %s and %s, which face each other across the solid at %.2g deg (a wedge or a sheet "
          "thinner than the triangles)",
          t.sharp_edge_patches[0].c_str(), t.sharp_edge_patches[1].c_str(), t.sharp_edge_angle);
    if (t.boundary_triangle >= 0) std::printf("\n");
  }
}

void print_face_sizing(const surface::TriangulationReport& report, std::size_t faces) {
  const std::vector<const surface::FaceSizing*> order = faces_by_excess(report);
  for (std::size_t k = 0; k < order.size() && k < faces; ++k) {
    const surface::FaceSizing& f = *order[k];
    if (static_cast<double>(f.triangles) <= 1.2 * f.plain_triangles) break;
    std::printf("    CAD face %d: %lld triangles, plain size %.0f (target %g); finer by %s\n", f.face,
                static_cast<long long>(f.triangles), f.plain_triangles, f.target, finer_rules(f.by_rule).c_str());
  }
}

void print_bad_tets(const geometry::TetMesh& mesh) {
  std::int64_t count = 0;
  const std::vector<LimitedTet> worst = limited_tets(mesh, &count);
  print_limited_tets(count, worst);
}

void add_volume(CLI::App& app, Command& run) {
  auto* cmd = app.add_subcommand("volume", "Fill a closed surface mesh with tetrahedra (advancing front)");
  struct Options {
    std::string input, output;
    double size = 0.0, max_size = 0.0;
    double angle_deg = surface::TriangulationParams{}.angle_deg, deflection = 0.0;  // CAD input only
    surface::ImportParams import;
    bool quiet = false;
    bool improve = true;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("SURFACE", opt->input,
                  "Closed surface (.stl .obj .off .mesh), normals out of the solid, or a CAD model (.step .stp .igs "
                  ".iges .brep), triangulated and remeshed to --size first")
      ->required();
  cmd->add_option("-o,--output", opt->output, "Tet mesh to write (.msh .vtu .inp .mesh)")->required();
  cmd->add_option("--size", opt->size, "Target edge length: the CAD model's surface at it, the volume graded from the surface up to it (model units)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-size", opt->max_size, "Largest edge length inside the volume (model units)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--angle", opt->angle_deg,
                  "CAD input: largest angle an element spans on a curved face (degrees; 30 = 12 per 2 pi)")
      ->check(CLI::Range(1.0, 90.0));
  cmd->add_option("--deflection", opt->deflection,
                  "CAD input: largest distance of a triangle from its CAD face (model units; default size / 10)")
      ->check(CLI::PositiveNumber);
  add_assembly_option(cmd, opt->import);
  cmd->add_flag("-q,--quiet", opt->quiet, "No progress and no summary");
  cmd->add_flag("--improve,!--no-improve", opt->improve,
                "Smooth, flip and remesh bad tets after generation (default on)");
  cmd->callback([&run, opt] {
    run = [opt] {
      if (!geometry::is_volume_format(opt->output))
        throw geometry::Error(geometry::ErrorCode::UnsupportedFormat,
                              opt->output + ": the output must be .msh, .vtu, .inp or .mesh");
      // A CAD model is triangulated first (remeshed to --size, as `crackmesh surface --remesh`).
      geometry::SurfaceMesh surface;
      std::optional<surface::TriangulationReport> sizing;
      if (surface::is_cad_file(opt->input)) {
        surface::TriangulationParams tp;
        tp.size = opt->size;
        tp.max_size = opt->max_size;
        tp.angle_deg = opt->angle_deg;
        tp.deflection = opt->deflection;
        tp.remesh = true;
        sizing.emplace();
        const surface::CadModel cad = surface::import_cad(opt->input, opt->import);
        if (opt->size > 0) check_tet_estimate("--size", cad.info().volume, opt->size, {}, 0.0);
        surface = surface::triangulate(cad, tp, &*sizing);
      } else {
        surface = geometry::read_surface(opt->input);
        if (opt->size > 0) check_tet_estimate("--size", geometry::enclosed_volume(surface), opt->size, {}, 0.0);
      }
      volume::MesherParams params;
      params.max_tets = max_tets();
      if (opt->size > 0) params.max_size = opt->size;
      if (opt->max_size > 0)
        params.max_size = params.max_size > 0 ? std::min(params.max_size, opt->max_size) : opt->max_size;
      const bool tty = !opt->quiet && isatty(fileno(stderr));
      if (tty)
        params.progress = [](std::int64_t tets, std::int64_t faces) {
          std::fprintf(stderr, "\r  advancing front: %lld tets, %lld front faces   ", static_cast<long long>(tets),
                       static_cast<long long>(faces));
        };
      volume::MesherStats stats;
      geometry::TetMesh mesh;
      try {
        mesh = volume::generate(surface, params, &stats);
      } catch (const geometry::Error& e) {
        if (tty) std::fprintf(stderr, "\n");
        throw geometry::Error(e.code(), opt->input + ": " + e.what());
      }
      if (tty) std::fprintf(stderr, "\r%70s\r", "");
      // The quality before improvement is only for the summary.
      const geometry::QualityStats before = opt->quiet ? geometry::QualityStats{} : geometry::quality_stats(mesh);
      volume::ImproveStats istats;
      if (opt->improve) volume::improve(mesh, {}, &istats);
      const volume::ValidationReport report = volume::validate(mesh, surface);
      if (!report.ok())
        throw geometry::Error(geometry::ErrorCode::MeshingFailed,
                              opt->input + ": the mesh fails validation, nothing written:\n" + report.describe());
      geometry::write_volume(mesh, opt->output);
      if (!opt->quiet) {
        const geometry::QualityStats q = geometry::quality_stats(mesh);
        std::printf("crackmesh volume: %s -> %s\n", opt->input.c_str(), opt->output.c_str());
        if (sizing) {
          std::printf("  surface: %s\n  surface steps: %s\n", describe_sizing(*sizing).c_str(),
                      describe_surface_seconds(*sizing).c_str());
          if (!sizing->sharp_edges.empty()) std::printf("  %s\n", describe_sharp_edges(*sizing).c_str());
        }
        std::printf("  %lld tets, %lld points (%lld inserted), %lld regions\n", static_cast<long long>(stats.tets),
                    static_cast<long long>(mesh.points.size()), static_cast<long long>(stats.inserted_points),
                    static_cast<long long>(
                        mesh.region.empty() ? 0 : *std::max_element(mesh.region.begin(), mesh.region.end()) + 1));
        std::printf("  octree %.3f s (%lld cells), front %.3f s: %.0f tets/s\n", stats.seconds_octree,
                    static_cast<long long>(stats.octree_cells), stats.seconds_front,
                    stats.seconds_front > 0 ? static_cast<double>(stats.tets) / stats.seconds_front : 0.0);
        std::printf("  phases: geometry %lld tets, topology %lld, back-tracking %lld (%lld steps, %lld tets deleted)\n",
                    static_cast<long long>(stats.geometry_tets), static_cast<long long>(stats.topology_tets),
                    static_cast<long long>(stats.backtracking_tets), static_cast<long long>(stats.backtracks),
                    static_cast<long long>(stats.deleted_tets));
        std::printf("  candidate tets tested: %lld (%.1f per tet); base faces tried: %lld geometry, %lld topology\n",
                    static_cast<long long>(stats.candidate_tests),
                    static_cast<double>(stats.candidate_tests) / std::max<double>(1, stats.tets),
                    static_cast<long long>(stats.geometry_attempts), static_cast<long long>(stats.topology_attempts));
        print_quality_row("generated", before);
        if (opt->improve) {
          print_quality_row("improved", q);
          print_histograms(before, q);
          print_improve_stats("improvement ", istats);
          print_bad_tets(mesh);
        }
        std::printf("  validated: exact boundary conformity, positive orientation, volume error %.2e\n",
                    report.relative_volume_error);
        const auto ps = geometry::predicate_stats();
        std::printf("  exact predicate fallbacks: orient3d %llu, orient2d %llu\n",
                    static_cast<unsigned long long>(ps.orient3d_exact),
                    static_cast<unsigned long long>(ps.orient2d_exact));
      }
      return 0;
    };
  });
}

}  // namespace crackmesh::app
