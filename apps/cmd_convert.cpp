// crackmesh convert IN OUT: between surface formats, or between volume formats.
#include <iostream>
#include <memory>

#include "commands.h"
#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "crackmesh/volume/validate.h"

namespace crackmesh::app {

void add_convert(CLI::App& app, Command& run) {
  auto* cmd = app.add_subcommand("convert", "Convert a surface or volume mesh to another format (by extension)");
  struct Options {
    std::string input, output;
    bool ascii_stl = false;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("IN", opt->input, "Input mesh (.stl .obj .off .mesh | .msh .vtu .inp .mesh)")->required();
  cmd->add_option("OUT", opt->output, "Output mesh; a volume must be written to a volume format")->required();
  cmd->add_flag("--ascii-stl", opt->ascii_stl, "Write STL as ASCII (default binary)");
  cmd->callback([&run, opt] {
    run = [opt] {
      // .mesh holds either kind: a volume when it has tetrahedra and OUT can hold one.
      const bool out_surface_only =
          geometry::is_surface_format(opt->output) && !geometry::is_volume_format(opt->output);
      const bool in_volume_only = geometry::is_volume_format(opt->input) && !geometry::is_surface_format(opt->input);
      const bool in_either = geometry::is_volume_format(opt->input) && geometry::is_surface_format(opt->input);
      const bool volume_in = in_volume_only || (in_either && !out_surface_only && geometry::has_tetrahedra(opt->input));
      const bool volume_out = !out_surface_only;
      if (volume_in && volume_out) {
        const geometry::TetMesh mesh = geometry::read_volume(opt->input);
        const volume::ValidationReport report = volume::validate(mesh);
        if (!report.ok())
          throw geometry::Error(geometry::ErrorCode::InvalidMesh,
                                opt->input + ": the mesh is not valid, nothing written:\n" + report.describe());
        geometry::write_volume(mesh, opt->output);
        std::cout << "wrote " << opt->output << " (" << mesh.tets.size() << " tets)\n";
      } else if (volume_in) {
        throw geometry::Error(geometry::ErrorCode::InvalidArgument,
                              opt->input + " is a volume mesh; convert it to .msh, .vtu, .inp or .mesh");
      } else {
        const geometry::SurfaceMesh mesh = geometry::read_surface(opt->input);
        geometry::write_surface(mesh, opt->output,
                                opt->ascii_stl ? geometry::StlEncoding::Ascii : geometry::StlEncoding::Binary);
        std::cout << "wrote " << opt->output << " (" << mesh.triangles.size() << " triangles)\n";
      }
      return 0;
    };
  });
}

}  // namespace crackmesh::app
