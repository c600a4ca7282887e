// crackmesh sif SCENARIO.yaml: stress-intensity factors along the crack fronts (CalculiX).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "commands.h"
#include "scenario.h"
#include "sif.h"

namespace crackmesh::app {

void add_sif(CLI::App& app, Command& run) {
  auto* cmd = app.add_subcommand(
      "sif",
      "Stress-intensity factors along every crack front of a scenario: quadratic quarter-point mesh, CalculiX "
      "solution of its analysis, displacement correlation; writes DIR/<scenario>_sif.csv and .json");
  struct Options {
    std::string scenario, out;
    std::vector<std::string> overrides;
    bool quiet = false, no_quarter = false;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("SCENARIO", opt->scenario, "Scenario file (.yaml) with cracks and an analysis: section")->required();
  cmd->add_option("--set", opt->overrides, "Override a key: key.path=value (YAML value); repeatable");
  cmd->add_option("-o,--out", opt->out, "Folder for the CalculiX job and the results (default: sif/<scenario>)");
  cmd->add_flag("--no-quarter-point", opt->no_quarter, "Edge points at the middle of the edges at the fronts too");
  cmd->add_flag("-q,--quiet", opt->quiet, "No stage lines and no table");
  cmd->callback([&run, opt] {
    run = [opt] {
      const Scenario scenario = load_scenario(opt->scenario, opt->overrides);
      RunOptions ro;
      ro.quiet = opt->quiet;
      ro.progress = !opt->quiet && isatty(fileno(stderr));
      SifOptions so;
      so.work_dir =
          opt->out.empty() ? std::filesystem::path("sif") / scenario.file.stem() : std::filesystem::path(opt->out);
      so.quarter_point = !opt->no_quarter;
      if (!opt->quiet) std::printf("crackmesh sif: %s\n", opt->scenario.c_str());
      const SifResult r = run_sif(scenario, ro, so);
      if (!opt->quiet) {
        std::printf("  CalculiX %.1f s (%s)\n", r.solve_seconds, r.deck.string().c_str());
        for (const FrontSif& f : r.fronts) {
          auto stats = [&](double FrontPointSif::*k) {
            double lo = HUGE_VAL, hi = -HUGE_VAL, sum = 0.0;
            int n = 0;
            for (const FrontPointSif& p : f.points)
              if (std::isfinite(p.*k)) {
                lo = std::min(lo, p.*k);
                hi = std::max(hi, p.*k);
                sum += p.*k;
                ++n;
              }
            std::printf("  %-8.6g %-8.6g %-8.6g", n ? lo : NAN, n ? sum / n : NAN, n ? hi : NAN);
          };
          std::printf("  front %s (%zu points, %s)\n           min      mean     max\n", f.crack.c_str(),
                      f.points.size(), f.closed ? "closed" : "open");
          std::printf("  K_I  ");
          stats(&FrontPointSif::k1);
          std::printf("\n  K_II ");
          stats(&FrontPointSif::k2);
          std::printf("\n  K_III");
          stats(&FrontPointSif::k3);
          std::printf("\n");
        }
        std::printf("  wrote %s\n  wrote %s\n", r.csv.string().c_str(), r.json.string().c_str());
      }
      return 0;
    };
  });
}

}  // namespace crackmesh::app
