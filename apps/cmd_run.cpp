// crackmesh run SCENARIO.yaml: the whole pipeline, driven by a scenario file.
#include <unistd.h>

#include <cstdio>
#include <memory>

#include "commands.h"
#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "pipeline.h"
#include "scenario.h"

namespace crackmesh::app {

void add_run(CLI::App& app, Command& run) {
  auto* cmd = app.add_subcommand("run",
                                 "Run a scenario file end to end: import, triangulate, cracks, volume, improve, "
                                 "validate, write (shared/SCENARIO.md)");
  struct Options {
    std::string scenario, json;
    std::vector<std::string> overrides;
    bool quiet = false, check = false, quarter_point = false;
    int order = 0;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("SCENARIO", opt->scenario, "Scenario file (.yaml)")->required();
  cmd->add_option("--set", opt->overrides,
                  "Override a key: key.path=value (YAML value), e.g. mesh.size=1.5 or "
                  "cracks[0].radius=2; repeatable");
  cmd->add_option("--json", opt->json, "Also write the run's summary (stage times, counts, quality) as JSON here");
  cmd->add_option("--order", opt->order, "Element order, 1 or 2 (as --set mesh.order=N)")->check(CLI::Range(1, 2));
  cmd->add_flag("--quarter-point", opt->quarter_point,
                "Quadratic tets with quarter points on the edges at the crack fronts (mesh.order 2, "
                "mesh.quarter_point true)");
  cmd->add_flag("--check", opt->check, "Only read and check the scenario");
  cmd->add_flag("-q,--quiet", opt->quiet, "No stage lines and no summary");
  cmd->callback([&run, opt] {
    run = [opt] {
      std::vector<std::string> overrides = opt->overrides;
      if (opt->order) overrides.push_back("mesh.order=" + std::to_string(opt->order));
      if (opt->quarter_point) {
        if (opt->order == 1)
          throw geometry::Error(geometry::ErrorCode::InvalidArgument,
                                "--quarter-point needs quadratic tets, not --order 1");
        overrides.push_back("mesh.order=2");
        overrides.push_back("mesh.quarter_point=true");
      }
      const Scenario scenario = load_scenario(opt->scenario, overrides);
      if (opt->check) {
        if (!opt->quiet) std::printf("%s: scenario is valid\n", opt->scenario.c_str());
        return 0;
      }
      if (!opt->json.empty() && geometry::is_volume_format(opt->json))
        throw geometry::Error(geometry::ErrorCode::InvalidArgument, "--json " + opt->json + ": expected a .json file");
      RunOptions ro;
      ro.quiet = opt->quiet;
      ro.progress = !opt->quiet && isatty(fileno(stderr));
      if (!opt->quiet) std::printf("crackmesh run: %s\n", opt->scenario.c_str());
      const RunSummary summary = run_scenario(scenario, ro);
      if (!opt->json.empty()) geometry::write_text(opt->json, summary_json(summary));
      if (!opt->quiet) {
        double total = 0.0;
        for (const StageTime& t : summary.stages) total += t.seconds;
        std::printf("  %lld tets, %lld points, %lld regions in %.3f s\n", static_cast<long long>(summary.tets),
                    static_cast<long long>(summary.points), static_cast<long long>(summary.regions), total);
        print_quality_row("generated", summary.generated);
        if (summary.improve) print_quality_row("improved", summary.improved);
        print_limited_tets(summary.limited_tets, summary.worst_tets);
        for (const std::string& o : summary.outputs) std::printf("  wrote %s\n", o.c_str());
        if (summary.report) std::printf("  report %s\n", summary.report->c_str());
        if (!opt->json.empty()) std::printf("  summary %s\n", opt->json.c_str());
      }
      return 0;
    };
  });
}

}  // namespace crackmesh::app
