// crackmesh: tetrahedral meshes of cracked solids. Parses the command line and runs one
// subcommand; library errors become "crackmesh: error: ..." and exit code 1, usage
// errors exit code 2; SIGINT and SIGTERM stop the run at its next check (exit 130, 143).
#include <malloc.h>

#include <cstdio>
#include <exception>
#include <iostream>

#include "commands.h"
#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/stop.h"
#include "version.h"

int main(int argc, char** argv) {
  // Large arrays (tets, front records, octree levels) come and go by the hundred megabytes;
  // with glibc's adaptive threshold they end up in the heap and the freed ones stay
  // resident, so peak memory grows by half again. A fixed threshold maps them and gives
  // them back when freed.
  mallopt(M_MMAP_THRESHOLD, 256 * 1024);
  // The smaller ones come from the heap, and glibc gives back its top whenever more than
  // 128 KB lies free there: the next arrays then fault their pages in afresh, which is
  // dear on a virtual machine. With 16 MB kept at the top when it trims, the octree stage
  // (input check + size field) of the l corpus cases runs 20-30% faster (bracket_l 0.236
  // -> 0.182 s), at 1.5-3% more peak memory (graded_l 87 -> 90 MB).
  mallopt(M_TOP_PAD, 16 * 1024 * 1024);
  CLI::App app{"crackmesh " CRACKMESH_VERSION " - tetrahedral meshes of cracked solids for fracture mechanics",
               "crackmesh"};
  app.set_version_flag("--version", "crackmesh " CRACKMESH_VERSION);
  app.require_subcommand(1);
  app.fallthrough();  // the options below may come after the subcommand too
  std::int64_t max_tets = crackmesh::app::max_tets();
  double time_limit = 0.0;
  app.add_option("--max-tets", max_tets,
                 "Refuse a run whose estimated tets exceed this, and stop any meshing that reaches it (default 50 "
                 "million)")
      ->check(CLI::PositiveNumber);
  app.add_option("--time-limit", time_limit, "Stop cleanly after this many seconds (exit 1, no partial output)")
      ->check(CLI::PositiveNumber);
  crackmesh::app::Command run;
  crackmesh::app::add_run(app, run);
  crackmesh::app::add_sif(app, run);
  crackmesh::app::add_grow(app, run);
  crackmesh::app::add_remesh(app, run);
  crackmesh::app::add_quality(app, run);
  crackmesh::app::add_convert(app, run);
  crackmesh::app::add_validate(app, run);
  crackmesh::app::add_volume(app, run);
  crackmesh::app::add_improve(app, run);
  crackmesh::app::add_info(app, run);
  crackmesh::app::add_surface(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  crackmesh::app::max_tets() = max_tets;
  crackmesh::geometry::set_time_limit(time_limit);
  crackmesh::geometry::stop_on_signals();
  try {
    return run ? run() : 2;
  } catch (const crackmesh::geometry::Error& e) {
    std::cerr << "crackmesh: " << (e.code() == crackmesh::geometry::ErrorCode::Stopped ? "" : "error: ") << e.what()
              << '\n';
    // A signal's conventional status: 128 + its number (SIGINT 130, SIGTERM 143).
    const int signal = crackmesh::geometry::stop_signal();
    return e.code() == crackmesh::geometry::ErrorCode::Stopped && signal > 0 ? 128 + signal : 1;
  } catch (const std::exception& e) {
    std::cerr << "crackmesh: internal error: " << e.what() << '\n';
    return 1;
  }
}
