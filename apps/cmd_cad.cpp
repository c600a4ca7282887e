// crackmesh info MODEL and crackmesh surface MODEL -o OUT: CAD import and triangulation.
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>

#include "commands.h"
#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "crackmesh/surface/cad.h"
#include "crackmesh/surface/surface.h"

namespace crackmesh::app {

void add_assembly_option(CLI::App* cmd, surface::ImportParams& params) {
  static const std::map<std::string, surface::AssemblyMode> modes = {{"fragment", surface::AssemblyMode::Fragment},
                                                                     {"separate", surface::AssemblyMode::Separate},
                                                                     {"fuse", surface::AssemblyMode::Fuse}};
  cmd->add_option("--assembly", params.assembly,
                  "Solids that overlap: fragment (default; the overlap a region of its own), separate (refused), "
                  "fuse (united)")
      ->transform(CLI::CheckedTransformer(modes, CLI::ignore_case));
}

void print_overlaps(const surface::CadInfo& info) {
  for (const surface::CadInfo::Overlap& o : info.overlaps)
    std::printf("  overlap solids %d and %d share a volume of %.6g\n", o.a, o.b, o.volume);
}

void add_info(CLI::App& app, Command& run) {
  auto* cmd = app.add_subcommand("info", "Describe a CAD model: solids, faces, edges, bounding box, units, volume");
  auto path = std::make_shared<std::string>();
  auto import = std::make_shared<surface::ImportParams>();
  cmd->add_option("MODEL", *path, "CAD model (.step .stp .igs .iges .brep)")->required();
  add_assembly_option(cmd, *import);
  cmd->callback([&run, path, import] {
    run = [path, import] {
      const surface::CadModel model = surface::import_cad(*path, *import);
      const surface::CadInfo& i = model.info();
      std::printf("%s\n  units   %s\n  solids  %d (shells %d)\n  faces   %d\n  edges   %d\n", i.path.c_str(),
                  i.units.c_str(), i.solids, i.shells, i.faces, i.edges);
      std::printf("  box     [%g, %g, %g] - [%g, %g, %g]\n  volume  %.10g\n", i.box.min.x, i.box.min.y, i.box.min.z,
                  i.box.max.x, i.box.max.y, i.box.max.z, i.volume);
      print_overlaps(i);
      return 0;
    };
  });
}

void add_surface(CLI::App& app, Command& run) {
  auto* cmd = app.add_subcommand("surface", "Triangulate a CAD model into a closed, tagged surface mesh");
  struct Options {
    std::string input, output;
    surface::TriangulationParams params;
    surface::ImportParams import;
    double curvature = 0.0;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("MODEL", opt->input, "CAD model (.step .stp .igs .iges .brep)")->required();
  cmd->add_option("-o,--output", opt->output, "Surface mesh (.stl .obj .off .mesh)")->required();
  cmd->add_option("--size", opt->params.size, "Target edge length (model units; default diagonal / 25)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--deflection", opt->params.deflection, "Largest chord deviation (model units; default size / 10)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--angle", opt->params.angle_deg, "Largest angle between neighbouring normals (degrees)")
      ->check(CLI::Range(1.0, 90.0));
  cmd->add_option("--min-size", opt->params.min_size, "With --remesh: no face finer than this (model units)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-size", opt->params.max_size, "With --remesh: no face coarser than this (model units)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--curvature", opt->curvature,
                  "Largest chord deviation as a fraction of the size on curved faces (sets --deflection)")
      ->check(CLI::PositiveNumber);
  add_assembly_option(cmd, opt->import);
  cmd->add_flag("--remesh", opt->params.remesh,
                "Remesh isotropically to --size with CGAL, faces graded from their borders, CAD borders kept, "
                "points back on the CAD");
  cmd->callback([&run, opt] {
    run = [opt] {
      if (!geometry::is_surface_format(opt->output))
        throw geometry::Error(geometry::ErrorCode::UnsupportedFormat,
                              opt->output + ": the output must be .stl, .obj, .off or .mesh");
      const auto t0 = std::chrono::steady_clock::now();
      const surface::CadModel model = surface::import_cad(opt->input, opt->import);
      if (opt->curvature > 0) {
        const double size = opt->params.size > 0 ? opt->params.size : model.info().box.diagonal() / 25.0;
        opt->params.deflection = opt->curvature * size;
      }
      const auto t1 = std::chrono::steady_clock::now();
      surface::TriangulationReport sizing;
      const geometry::SurfaceMesh mesh = surface::triangulate(model, opt->params, &sizing);
      const auto t2 = std::chrono::steady_clock::now();
      const geometry::SurfaceCheck check = sizing.check ? *sizing.check : surface::check(mesh);
      const auto t3 = std::chrono::steady_clock::now();
      if (!check.ok())
        throw geometry::Error(
            geometry::ErrorCode::MeshingFailed,
            opt->input +
                ": the triangulation is not the boundary of a solid (closed, outward, free of self-intersections):\n" +
                check.describe());
      geometry::write_surface(mesh, opt->output);
      const double cad_volume = model.info().volume;
      std::printf("crackmesh surface: %s -> %s\n  %d faces, %lld triangles, %lld points\n", opt->input.c_str(),
                  opt->output.c_str(), model.info().faces, static_cast<long long>(mesh.triangles.size()),
                  static_cast<long long>(mesh.points.size()));
      print_overlaps(model.info());
      std::printf("  %s\n", describe_sizing(sizing).c_str());
      print_face_sizing(sizing, 5);
      if (!sizing.sharp_edges.empty()) std::printf("  %s\n", describe_sharp_edges(sizing).c_str());
      std::printf(
          "  enclosed volume %.10g (CAD %.10g, %+.3f%%)\n  import %.3f s, triangulation %.3f s (%s), check %.3f s\n",
          check.enclosed_volume, cad_volume, 100.0 * (check.enclosed_volume - cad_volume) / cad_volume,
          std::chrono::duration<double>(t1 - t0).count(), std::chrono::duration<double>(t2 - t1).count(),
          describe_surface_seconds(sizing).c_str(), std::chrono::duration<double>(t3 - t2).count());
      return 0;
    };
  });
}

}  // namespace crackmesh::app
