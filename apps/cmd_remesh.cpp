// crackmesh remesh MESH --fronts NEW.csv -o OUT: the mesh part of a growth step alone, for
// users whose own solver computes K and the new fronts (grow.h, remesh_fronts).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "commands.h"
#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "grow.h"

namespace crackmesh::app {
namespace {

using geometry::Error;
using geometry::ErrorCode;

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) {
    while (!field.empty() && (field.back() == '\r' || field.back() == ' ')) field.pop_back();
    while (!field.empty() && field.front() == ' ') field.erase(field.begin());
    out.push_back(field);
  }
  return out;
}

// The new fronts of a CSV file with the columns crack, x, y, z (others ignored), one row
// per point, each crack's points in order along its front; by crack index of `state`.
std::vector<cracks::FrontExtension> read_fronts(const std::filesystem::path& file,
                                                const geometry::CrackedSurface& state, double front_size) {
  std::ifstream in(file);
  if (!in) throw Error(ErrorCode::FileNotFound, file.string() + ": cannot be read");
  const std::string label = file.string();
  std::string line;
  if (!std::getline(in, line)) throw Error(ErrorCode::FileFormat, label + ":1: empty; expected a header crack,x,y,z");
  const std::vector<std::string> header = split_csv(line);
  std::map<std::string, std::size_t> column;
  for (std::size_t i = 0; i < header.size(); ++i) column[header[i]] = i;
  for (const char* c : {"crack", "x", "y", "z"})
    if (!column.count(c))
      throw Error(ErrorCode::FileFormat,
                  label + ":1: the header has no column \"" + c + "\" (expected crack,x,y,z, other columns ignored)");
  std::vector<cracks::FrontExtension> fronts(state.crack_names.size());
  std::string known;
  for (const std::string& n : state.crack_names) known += (known.empty() ? "" : ", ") + n;
  for (int row = 2; std::getline(in, line); ++row) {
    if (line.find_first_not_of(" \r\t") == std::string::npos) continue;
    const std::vector<std::string> f = split_csv(line);
    const std::string at = label + ":" + std::to_string(row) + ": ";
    if (f.size() < header.size())
      throw Error(ErrorCode::FileFormat, at + "expected " + std::to_string(header.size()) + " fields, got " +
                                             std::to_string(f.size()));
    const std::string& crack = f[column["crack"]];
    const auto k = std::find(state.crack_names.begin(), state.crack_names.end(), crack) - state.crack_names.begin();
    if (k == static_cast<std::ptrdiff_t>(state.crack_names.size()))
      throw Error(ErrorCode::InvalidArgument,
                  at + "the mesh has no crack \"" + crack + "\" (its cracks: " + (known.empty() ? "none" : known) + ")");
    geometry::Vec3 p;
    for (int d = 0; d < 3; ++d) {
      const std::string& text = f[column[std::string(1, static_cast<char>('x' + d))]];
      char* end = nullptr;
      p[d] = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0' || !std::isfinite(p[d]))
        throw Error(ErrorCode::FileFormat, at + std::string(1, static_cast<char>('x' + d)) + ": expected a number, got \"" +
                                               text + "\"");
    }
    fronts[k].front.push_back(p);
  }
  for (std::size_t k = 0; k < fronts.size(); ++k) {
    if (fronts[k].front.empty()) continue;
    if (fronts[k].front.size() < 3)
      throw Error(ErrorCode::InvalidArgument,
                  label + ": crack " + state.crack_names[k] + ": a new front needs at least 3 points");
    double h = front_size;
    if (!(h > 0)) {  // the old front's mean edge
      const auto& f = state.fronts[k];
      const std::size_t n = f.points.size(), segs = f.closed ? n : n - 1;
      h = 0.0;
      for (std::size_t i = 0; i < segs; ++i)
        h += geometry::distance(state.surface.points[f.points[i]], state.surface.points[f.points[(i + 1) % n]]);
      h /= static_cast<double>(segs);
    }
    fronts[k].front_size = h;
  }
  return fronts;
}

}  // namespace

void add_remesh(CLI::App& app, Command& run) {
  auto* cmd = app.add_subcommand(
      "remesh",
      "Grow the cracks of a mesh to new fronts: each crack extended by a band to its new front and only the tets "
      "around the band remeshed, conforming to the kept ones (the mesh part of crackmesh grow)");
  struct Options {
    std::string input, fronts, output, map;
    double zone = 3.0, front_size = 0.0;
    bool quiet = false;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("MESH", opt->input,
                  "Cracked volume mesh with its fronts (<crack>_front) and crack faces (<crack>_upper, "
                  "<crack>_lower): .msh or .inp")
      ->required();
  cmd->add_option("--fronts", opt->fronts,
                  "CSV with the columns crack,x,y,z: each grown crack's new front, its points in order")
      ->required();
  cmd->add_option("-o,--output", opt->output, "The remeshed mesh (.msh .vtu .inp .mesh)")->required();
  cmd->add_option("--map", opt->map, "Also write id,previous_id for every point of the output here (CSV)");
  cmd->add_option("--zone", opt->zone, "Tets within this many front sizes of the band are remeshed (default 3)")
      ->check(CLI::Range(1.0, 100.0));
  cmd->add_option("--front-size", opt->front_size, "Element size along the new fronts (default: the old front's)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("-q,--quiet", opt->quiet, "No summary");
  cmd->callback([&run, opt] {
    run = [opt] {
      if (!geometry::is_volume_format(opt->output))
        throw Error(ErrorCode::UnsupportedFormat, opt->output + ": the output must be .msh, .vtu, .inp or .mesh");
      geometry::TetMesh mesh = geometry::read_volume(opt->input);
      mesh.edge_points.clear();  // the zone is remeshed linear; a solver makes it quadratic again
      mesh.boundary_edge_points.clear();
      const geometry::CrackedSurface state = volume::crack_state(mesh);
      if (state.crack_names.empty())
        throw Error(ErrorCode::InvalidArgument, opt->input +
                                                    ": no open crack (no front line <crack>_front with faces "
                                                    "<crack>_upper and <crack>_lower whose points come in pairs)");
      RemeshParams rp;
      rp.zone_params.mesher.max_tets = max_tets();
      rp.zone = opt->zone;
      const FrontRemesh r = remesh_fronts(mesh, state, read_fronts(opt->fronts, state, opt->front_size), rp);
      geometry::write_volume(r.result.mesh, opt->output);
      if (!opt->map.empty()) geometry::write_text(opt->map, point_map_csv(r.result.previous));
      if (!opt->quiet) {
        const volume::ZoneStats& z = r.result.stats;
        std::printf("%s: %lld tets (%lld kept, %lld remeshed into %lld: %.1f%% of %lld); zone alpha min %.3f mean %.3f; "
                    "%.2f s (extend %.3f, zone %.3f, cavity %.3f, refill %.3f, improve %.3f, merge %.3f, validate %.3f)\n",
                    opt->output.c_str(), static_cast<long long>(r.result.mesh.nb_tets()),
                    static_cast<long long>(z.kept_tets), static_cast<long long>(z.zone_tets),
                    static_cast<long long>(z.new_tets), 100.0 * z.zone_tets / std::max<double>(1, mesh.nb_tets()),
                    static_cast<long long>(mesh.nb_tets()), z.quality.alpha_min, z.quality.alpha_mean, r.seconds_total,
                    r.seconds_extend, r.seconds_zone, z.seconds_cavity, z.seconds_refill, z.seconds_improve,
                    z.seconds_merge, z.seconds_validate);
      }
      return 0;
    };
  });
}

}  // namespace crackmesh::app
