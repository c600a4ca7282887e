// The crackmesh command's subcommands. Each add_* registers a CLI11 subcommand whose
// callback sets `run` to the work to do; main() runs it and turns errors into messages.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

#include "crackmesh/geometry/quality.h"
#include "crackmesh/volume/improve.h"
#include "pipeline.h"

namespace crackmesh::app {

using Command = std::function<int()>;  // returns the exit code

// Summary lines shared by the subcommands (cmd_volume.cpp).
void print_quality_row(const char* label, const geometry::QualityStats& q);
void print_histograms(const geometry::QualityStats& before, const geometry::QualityStats& after);
void print_improve_stats(const char* prefix, const volume::ImproveStats& s);
// The tets left below alpha 0.1, the worst with the boundary triangle that limits each
// (nothing when there are none).
void print_limited_tets(std::int64_t count, const std::vector<LimitedTet>& worst);
void print_bad_tets(const geometry::TetMesh& mesh);
// The `faces` CAD faces with the most triangles beyond the plain size's count (above 1.2x).
// --assembly fragment|separate|fuse (cmd_cad.cpp), and the overlaps import_cad found.
void add_assembly_option(CLI::App* cmd, surface::ImportParams& params);
void print_overlaps(const surface::CadInfo& info);
void print_face_sizing(const surface::TriangulationReport& report, std::size_t faces);

void add_quality(CLI::App& app, Command& run);
void add_convert(CLI::App& app, Command& run);
void add_validate(CLI::App& app, Command& run);
void add_volume(CLI::App& app, Command& run);
void add_improve(CLI::App& app, Command& run);
void add_info(CLI::App& app, Command& run);
void add_surface(CLI::App& app, Command& run);
void add_run(CLI::App& app, Command& run);
void add_sif(CLI::App& app, Command& run);
void add_grow(CLI::App& app, Command& run);
void add_remesh(CLI::App& app, Command& run);

}  // namespace crackmesh::app
