// crackmesh sif SCENARIO.yaml: stress-intensity factors along the crack fronts (CalculiX).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "scenario.h"
#include "sif.h"

namespace crackmesh::app {

namespace {

void print_result(const SifResult& r) {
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
    std::printf("  front %s (%zu points, %s)\n           min      mean     max\n", f.crack.c_str(), f.points.size(),
                f.closed ? "closed" : "open");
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

// The analysis given on the command line for a mesh input.
AnalysisSpec mesh_analysis(const std::vector<std::string>& loads, const std::vector<std::string>& supports,
                           const std::string& material) {
  using geometry::Error;
  using geometry::ErrorCode;
  auto numbers = [](const std::string& text, std::size_t count, const std::string& what) {
    std::vector<double> out;
    std::size_t start = 0;
    while (start <= text.size()) {
      const std::size_t comma = text.find(',', start);
      const std::string field = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      char* end = nullptr;
      const double v = std::strtod(field.c_str(), &end);
      if (field.empty() || *end != '\0' || !std::isfinite(v))
        throw Error(ErrorCode::InvalidArgument,
                    what + ": expected " + std::to_string(count) + " comma-separated numbers, got \"" + text + "\"");
      out.push_back(v);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (out.size() != count)
      throw Error(ErrorCode::InvalidArgument,
                  what + ": expected " + std::to_string(count) + " comma-separated numbers, got \"" + text + "\"");
    return out;
  };
  AnalysisSpec a;
  if (material.empty()) throw Error(ErrorCode::InvalidArgument, "--material E,nu is needed with a mesh");
  const std::vector<double> m = numbers(material, 2, "--material");
  if (!(m[0] > 0) || !(m[1] > -1 && m[1] < 0.5))
    throw Error(ErrorCode::InvalidArgument, "--material: E must be positive and nu in (-1, 0.5)");
  a.young = m[0];
  a.poisson = m[1];
  for (const std::string& l : loads) {
    const std::size_t eq = l.find('=');
    if (eq == std::string::npos || eq == 0)
      throw Error(ErrorCode::InvalidArgument, "--load " + l + ": expected FACE=tx,ty,tz");
    const std::vector<double> t = numbers(l.substr(eq + 1), 3, "--load " + l);
    a.loads.push_back({{l.substr(0, eq)}, {t[0], t[1], t[2]}, {"--load " + l, "load"}});
  }
  if (a.loads.empty()) throw Error(ErrorCode::InvalidArgument, "--load FACE=tx,ty,tz is needed with a mesh");
  for (const std::string& sp : supports) {
    const std::size_t eq = sp.find('=');
    const std::string dirs = eq == std::string::npos ? "" : sp.substr(eq + 1);
    if (eq == std::string::npos || eq == 0 || dirs.empty() || dirs.find_first_not_of("xyz") != std::string::npos)
      throw Error(ErrorCode::InvalidArgument, "--support " + sp + ": expected FACE=xyz (any of x, y, z)");
    SupportSpec s{
        {sp.substr(0, eq)},
        {dirs.find('x') != std::string::npos, dirs.find('y') != std::string::npos, dirs.find('z') != std::string::npos},
        {"--support " + sp, "support"}};
    a.supports.push_back(s);
  }
  return a;
}

}  // namespace

void add_sif(CLI::App& app, Command& run) {
  auto* cmd = app.add_subcommand(
      "sif",
      "Stress-intensity factors along every crack front of a scenario: quadratic quarter-point mesh, CalculiX "
      "solution of its analysis, displacement correlation; writes DIR/<scenario>_sif.csv and .json");
  struct Options {
    std::string scenario, out, material;
    std::vector<std::string> overrides, loads, supports;
    bool quiet = false, no_quarter = false;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("INPUT", opt->scenario,
                  "Scenario file (.yaml) with cracks and an analysis: section, or a volume mesh (.msh .inp) with "
                  "its fronts (<crack>_front) and crack faces (<crack>_upper, <crack>_lower)")
      ->required();
  cmd->add_option("--material", opt->material, "With a mesh: E,nu");
  cmd->add_option("--load", opt->loads, "With a mesh: FACE=tx,ty,tz, a traction on the patch named FACE; repeatable");
  cmd->add_option("--support", opt->supports,
                  "With a mesh: FACE=xyz, the directions fixed on the patch (any of x y z); repeatable; none: "
                  "rigid-body constraints only");
  cmd->add_option("--set", opt->overrides, "Override a key: key.path=value (YAML value); repeatable");
  cmd->add_option("-o,--out", opt->out, "Folder for the CalculiX job and the results (default: sif/<scenario>)");
  cmd->add_flag("--no-quarter-point", opt->no_quarter, "Edge points at the middle of the edges at the fronts too");
  cmd->add_flag("-q,--quiet", opt->quiet, "No stage lines and no table");
  cmd->callback([&run, opt] {
    run = [opt] {
      const bool mesh_input = geometry::is_volume_format(opt->scenario);
      if (!mesh_input && (!opt->material.empty() || !opt->loads.empty() || !opt->supports.empty()))
        throw geometry::Error(geometry::ErrorCode::InvalidArgument,
                              "--material, --load and --support go with a mesh; a scenario has its analysis: section");
      if (mesh_input) {
        SifOptions so;
        const std::filesystem::path input(opt->scenario);
        so.work_dir = opt->out.empty() ? std::filesystem::path("sif") / input.stem() : std::filesystem::path(opt->out);
        so.quarter_point = !opt->no_quarter;
        const SifResult r = run_sif_on_mesh(input, mesh_analysis(opt->loads, opt->supports, opt->material), so);
        if (!opt->quiet) print_result(r);
        return 0;
      }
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
      if (!opt->quiet) print_result(r);
      return 0;
    };
  });
}

}  // namespace crackmesh::app
