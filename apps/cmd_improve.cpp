// crackmesh improve MESH -o OUT: improve any tet mesh whose boundary the file gives.
#include <cstdio>
#include <memory>

#include "commands.h"
#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "crackmesh/geometry/quality.h"
#include "crackmesh/volume/improve.h"
#include "crackmesh/volume/validate.h"

namespace crackmesh::app {

void add_improve(CLI::App& app, Command& run) {
  auto* cmd = app.add_subcommand("improve",
                                 "Improve a tet mesh: smoothing, flips and local remeshing of bad tets "
                                 "(boundary points and faces never move)");
  struct Options {
    std::string input, output;
    int rounds = 5;
    double alpha_target = 0.5;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("MESH", opt->input, "Tet mesh with its boundary triangles (.msh .vtu .inp .mesh)")->required();
  cmd->add_option("-o,--output", opt->output, "Improved mesh (.msh .vtu .inp .mesh)")->required();
  cmd->add_option("--rounds", opt->rounds, "Smoothing / improvement interleavings (paper: 5)")
      ->check(CLI::Range(1, 50));
  cmd->add_option("--alpha-target", opt->alpha_target, "Radius ratio below which a tet is bad")
      ->check(CLI::Range(0.0, 0.9));
  cmd->callback([&run, opt] {
    run = [opt] {
      if (!geometry::is_volume_format(opt->output))
        throw geometry::Error(geometry::ErrorCode::UnsupportedFormat,
                              opt->output + ": the output must be .msh, .vtu, .inp or .mesh");
      geometry::TetMesh mesh = geometry::read_volume(opt->input);
      if (mesh.boundary.empty())
        throw geometry::Error(geometry::ErrorCode::InvalidMesh,
                              opt->input + ": the file has no boundary triangles, so the boundary to keep is unknown");
      const volume::ValidationReport in = volume::validate(mesh);
      if (!in.ok())
        throw geometry::Error(geometry::ErrorCode::InvalidMesh,
                              opt->input + ": the input mesh is not valid:\n" + in.describe());
      const geometry::QualityStats before = geometry::quality_stats(mesh);
      const std::vector<geometry::Triangle> boundary = mesh.boundary;
      volume::ImproveParams params;
      params.rounds = opt->rounds;
      params.alpha_target = opt->alpha_target;
      volume::ImproveStats stats;
      volume::improve(mesh, params, &stats);
      const volume::ValidationReport out = volume::validate(mesh);
      if (!out.ok() || mesh.boundary != boundary)
        throw geometry::Error(geometry::ErrorCode::MeshingFailed,
                              opt->input + ": improvement broke the mesh, nothing written:\n" + out.describe());
      geometry::write_volume(mesh, opt->output);
      std::printf("crackmesh improve: %s -> %s\n", opt->input.c_str(), opt->output.c_str());
      print_quality_row("before", before);
      print_quality_row("after", geometry::quality_stats(mesh));
      print_improve_stats("", stats);
      print_bad_tets(mesh);
      return 0;
    };
  });
}

}  // namespace crackmesh::app
