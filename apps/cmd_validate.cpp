// crackmesh validate MESH [--surface SURF]: the mesh invariants of DESIGN.md.
#include <iostream>
#include <memory>

#include "commands.h"
#include "crackmesh/geometry/io.h"
#include "crackmesh/volume/validate.h"

namespace crackmesh::app {

void add_validate(CLI::App& app, Command& run) {
  auto* cmd = app.add_subcommand("validate", "Check a tet mesh: orientation, conformity to its boundary, volume");
  struct Options {
    std::string mesh, surface;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("MESH", opt->mesh, "Tet mesh (.msh .vtu .inp .mesh)")->required();
  cmd->add_option("--surface", opt->surface,
                  "The boundary surface the mesh was made from (its points are the mesh's first points)");
  cmd->callback([&run, opt] {
    run = [opt] {
      const geometry::TetMesh mesh = geometry::read_volume(opt->mesh);
      const volume::ValidationReport r =
          opt->surface.empty() ? volume::validate(mesh) : volume::validate(mesh, geometry::read_surface(opt->surface));
      std::cout << opt->mesh << ": " << r.tets << " tets, volume " << r.tet_volume << " (enclosed " << r.enclosed_volume
                << ", relative error " << r.relative_volume_error << ")\n";
      if (r.ok()) {
        std::cout << "valid\n";
        return 0;
      }
      std::cout << "INVALID\n" << r.describe(20) << '\n';
      return 1;
    };
  });
}

}  // namespace crackmesh::app
