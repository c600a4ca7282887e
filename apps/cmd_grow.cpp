// crackmesh grow: fatigue crack growth from a scenario (grow.h).
#include <unistd.h>

#include <cstdio>
#include <memory>

#include "commands.h"
#include "grow.h"
#include "scenario.h"

namespace crackmesh::app {

void add_grow(CLI::App& app, Command& run) {
  auto* cmd = app.add_subcommand(
      "grow",
      "Fatigue crack growth: per step K along the fronts (CalculiX), the fronts advanced by the Paris law, the "
      "cracks extended and only the zone around the fronts remeshed; writes each step's meshes and SIF CSV and "
      "DIR/<scenario>_growth.json and .csv");
  struct Options {
    std::string scenario, out;
    std::vector<std::string> overrides;
    int steps = 0;
    bool quiet = false;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("SCENARIO", opt->scenario, "Scenario file (.yaml) with cracks, analysis: and growth:")->required();
  cmd->add_option("--steps", opt->steps, "Growth steps (default: growth.steps)")->check(CLI::Range(1, 10000));
  cmd->add_option("--set", opt->overrides, "Override a key: key.path=value (YAML value); repeatable");
  cmd->add_option("-o,--out", opt->out, "Folder for the steps and results (default: out/<scenario>/growth)");
  cmd->add_flag("-q,--quiet", opt->quiet, "No stage lines and no step lines");
  cmd->callback([&run, opt] {
    run = [opt] {
      const Scenario scenario = load_scenario(opt->scenario, opt->overrides);
      RunOptions ro;
      ro.quiet = opt->quiet;
      ro.progress = !opt->quiet && isatty(fileno(stderr));
      GrowOptions go;
      go.out_dir = opt->out;
      go.steps = opt->steps;
      if (!opt->quiet) std::printf("crackmesh grow: %s\n", opt->scenario.c_str());
      const GrowthResult r = run_growth(scenario, ro, go);
      if (!opt->quiet)
        std::printf("%zu steps written; %s: %s\n", r.steps.size(), r.json.string().c_str(),
                    r.failed ? r.stop.c_str() : ("stopped by " + r.stop).c_str());
      if (r.failed) {
        std::fprintf(stderr, "crackmesh grow: %s\n", r.stop.c_str());
        return 1;
      }
      return 0;
    };
  });
}

}  // namespace crackmesh::app
