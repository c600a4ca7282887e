// crackmesh quality MESH [--json]: the paper's Table 1 statistics of a tet mesh.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "crackmesh/geometry/io.h"
#include "crackmesh/geometry/quality.h"
#include "json_out.h"

namespace crackmesh::app {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void print_table(const geometry::QualityStats& s) {
  const double n = s.tets > 0 ? static_cast<double>(s.tets) : 1.0;
  std::printf("  %-10s %12s %9s %9s %9s %10s %10s %9s %9s\n", "", "#Elements", "alpha_avg", "alpha_min", "alpha_max",
              "alpha<0.1", "alpha<0.2", "dih_min", "dih_max");
  std::printf("  %-10s %12lld %9.4f %9.4f %9.4f %9.3f%% %9.3f%% %9.2f %9.2f\n", "", static_cast<long long>(s.tets),
              s.alpha_mean, s.alpha_min, s.alpha_max, 100.0 * static_cast<double>(s.alpha_below_01) / n,
              100.0 * static_cast<double>(s.alpha_below_02) / n, s.dihedral_min, s.dihedral_max);
  std::printf("  gamma mean %.4f, max %.4g (regular tet %.4f)\n", s.gamma_mean, s.gamma_max, geometry::GAMMA_REGULAR);
  if (s.inverted || s.zero_volume)
    std::printf("  WARNING: %lld inverted and %lld zero-volume tets\n", static_cast<long long>(s.inverted),
                static_cast<long long>(s.zero_volume));
  std::printf("\n  alpha histogram\n");
  std::int64_t peak = 1;
  for (auto c : s.alpha_histogram) peak = std::max(peak, c);
  for (int b = 0; b < 10; ++b) {
    const auto c = s.alpha_histogram[b];
    const int bar = static_cast<int>(std::lround(50.0 * static_cast<double>(c) / static_cast<double>(peak)));
    std::printf("  [%.1f, %.1f%c %10lld %6.2f%% |%s\n", b / 10.0, (b + 1) / 10.0, b == 9 ? ']' : ')',
                static_cast<long long>(c), 100.0 * static_cast<double>(c) / n, std::string(bar, '#').c_str());
  }
}

}  // namespace

void add_quality(CLI::App& app, Command& run) {
  auto* cmd = app.add_subcommand("quality", "Quality statistics of a tetrahedral mesh (alpha, gamma, dihedral angles)");
  struct Options {
    std::string mesh_path;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("MESH", opt->mesh_path, "Tet mesh (.msh .vtu .inp .mesh)")->required();
  cmd->add_flag("--json", opt->json, "Print one JSON object instead of the table");
  cmd->callback([&run, opt] {
    run = [opt] {
      const std::string& mesh_path = opt->mesh_path;
      const auto t0 = Clock::now();
      const geometry::TetMesh mesh = geometry::read_volume(mesh_path);
      const double read_s = seconds_since(t0);
      const auto t1 = Clock::now();
      const geometry::QualityStats s = geometry::quality_stats(mesh);
      const double quality_s = seconds_since(t1);
      if (opt->json) {
        nlohmann::json j = quality_json(s);
        j["file"] = mesh_path;
        j["seconds"] = {{"read", read_s}, {"quality", quality_s}};
        std::cout << j.dump(2) << '\n';
      } else {
        std::printf("crackmesh quality: %s (%lld points, %lld boundary triangles)\n", mesh_path.c_str(),
                    static_cast<long long>(mesh.points.size()), static_cast<long long>(mesh.boundary.size()));
        print_table(s);
        std::printf("\n  read %.3f s, quality %.3f s\n", read_s, quality_s);
      }
      return 0;
    };
  });
}

}  // namespace crackmesh::app
