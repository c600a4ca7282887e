// K along crack fronts from a CalculiX solution (sif.h): the deck, the solver's run, and
// displacement correlation.
#include "crackmesh/fracture/sif.h"

#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>
#include <unordered_map>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/intersect.h"
#include "crackmesh/geometry/io.h"
#include "crackmesh/geometry/stop.h"

namespace crackmesh::fracture {
namespace {

using geometry::Error;
using geometry::ErrorCode;
using geometry::Index;
using geometry::NO_INDEX;
using geometry::Vec3;

// The band behind a front point whose crack-face openings are extrapolated to it, in front
// edge lengths h: r in [R_MIN h, R_MAX h] (the first ring, where the quarter-point elements
// are least accurate, is left out), |z| <= h along the front (2 h when that holds too few).
// r is the distance to the front polyline and z the arc length along it (a curved front
// bends away from its tangent: measured from the tangent, r would grow by z^2 / 2 rho).
// On the penny crack of the validation test, [1.5 h, 6 h] gives K_I 0.991-0.999 of the
// exact value, [0.9 h, 4 h] about 1 % less.
constexpr double R_MIN = 1.5, R_MAX = 6.0;

using geometry::edge_key;
// A number in at most 20 characters (CalculiX's field width).
std::string num(double v) {
  char tmp[40];
  std::snprintf(tmp, sizeof tmp, "%.13g", v);
  return tmp;
}

// The boundary patches a load or support names: a number is a CAD face id, a word the
// faces of that name (a primitive's x_min, load_holes, ...) or a patch name.
std::set<Index> patches_named(const Model& run, const std::string& face) {
  std::set<Index> out;
  const bool numeric =
      !face.empty() && std::all_of(face.begin(), face.end(), [](unsigned char c) { return std::isdigit(c); });
  if (numeric) {
    out.insert(static_cast<Index>(std::stol(face)));
  } else {
    for (const auto& [id, name] : run.face_names)
      if (name == face) out.insert(id);
    for (const auto& [id, name] : run.mesh.patch_names)
      if (name == face) out.insert(id);
  }
  return out;
}

bool is_crack_node(const Model& run, Index v) {
  return v < static_cast<Index>(run.cracked.point_side.size()) && run.cracked.point_side[v] != 0;
}

// `text` as one shell word.
std::string shell_quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}


}  // namespace

std::string calculix_deck(const Model& run, const Analysis& analysis) {
  const geometry::TetMesh& m = run.mesh;
  if (!m.quadratic()) throw Error(ErrorCode::InvalidArgument, "the CalculiX deck needs a quadratic mesh");
  std::ostringstream out;
  out << "** crackmesh sif: linear-elastic static analysis, " << m.nb_points() << " nodes, " << m.nb_tets()
      << " C3D10 elements\n*HEADING\ncrackmesh sif\n*NODE, NSET=NALL\n";
  for (Index v = 0; v < m.nb_points(); ++v)
    out << v + 1 << ", " << num(m.points[v].x) << ", " << num(m.points[v].y) << ", " << num(m.points[v].z) << '\n';
  out << "*ELEMENT, TYPE=C3D10, ELSET=EALL\n";
  for (Index t = 0; t < m.nb_tets(); ++t) {
    out << t + 1;
    for (Index v : m.tets[t]) out << ", " << v + 1;
    for (int e : geometry::TET10_EDGE_ORDER) out << ", " << m.edge_points[t][e] + 1;
    out << '\n';
  }
  // The crack faces' nodes, corners and edge points, both sides.
  std::set<Index> crack_nodes;
  for (std::size_t b = 0; b < m.boundary.size(); ++b)
    if (b < run.cracked.side.size() && run.cracked.side[b] != 0) {
      crack_nodes.insert(m.boundary[b].begin(), m.boundary[b].end());
      crack_nodes.insert(m.boundary_edge_points[b].begin(), m.boundary_edge_points[b].end());
    }
  auto write_set = [&](const std::string& name, const std::set<Index>& nodes) {
    out << "*NSET, NSET=" << name << '\n';
    int k = 0;
    for (Index v : nodes) out << v + 1 << (++k % 16 == 0 || k == static_cast<int>(nodes.size()) ? "\n" : ", ");
  };
  if (!crack_nodes.empty()) write_set("CRACK_NODES", crack_nodes);
  out << "*MATERIAL, NAME=MATERIAL\n*ELASTIC\n"
      << num(analysis.young) << ", " << num(analysis.poisson) << '\n'
      << "*SOLID SECTION, ELSET=EALL, MATERIAL=MATERIAL\n";

  // The nodes of the boundary triangles of some patches.
  auto face_nodes = [&](const std::vector<std::string>& faces, const std::string& label) {
    std::set<Index> patches;
    for (const std::string& f : faces) {
      const std::set<Index> p = patches_named(run, f);
      if (p.empty()) throw Error(ErrorCode::InvalidArgument, label + ".faces: no face \"" + f + "\" in the mesh");
      patches.insert(p.begin(), p.end());
    }
    return patches;
  };
  out << "*BOUNDARY\n";
  if (!analysis.supports.empty()) {
    for (const FaceSupport& s : analysis.supports) {
      const std::set<Index> patches = face_nodes(s.faces, s.label);
      std::set<Index> nodes;
      for (std::size_t b = 0; b < m.boundary.size(); ++b)
        if (patches.count(m.boundary_patch[b])) {
          nodes.insert(m.boundary[b].begin(), m.boundary[b].end());
          nodes.insert(m.boundary_edge_points[b].begin(), m.boundary_edge_points[b].end());
        }
      for (Index v : nodes)
        for (int d = 0; d < 3; ++d)
          if (s.fix[d]) out << v + 1 << ", " << d + 1 << ", " << d + 1 << '\n';
    }
  } else {
    // Six rigid-body constraints (3-2-1) on boundary corners far apart, off the cracks:
    // the first fixed, the one farthest along x free only along x, the one farthest along
    // y free only in the xy plane. Balanced loads leave them without reactions.
    Index first = NO_INDEX, along_x = NO_INDEX, along_y = NO_INDEX;
    for (const geometry::Triangle& f : m.boundary)
      for (Index v : f) {
        if (is_crack_node(run, v)) continue;
        const Vec3& p = m.points[v];
        if (first == NO_INDEX ||
            std::tie(p.x, p.y, p.z) < std::tie(m.points[first].x, m.points[first].y, m.points[first].z))
          first = v;
      }
    for (const geometry::Triangle& f : m.boundary)
      for (Index v : f) {
        if (is_crack_node(run, v)) continue;
        const Vec3 d = m.points[v] - m.points[first];
        if (along_x == NO_INDEX || d.x > (m.points[along_x] - m.points[first]).x) along_x = v;
        if (along_y == NO_INDEX || d.y > (m.points[along_y] - m.points[first]).y) along_y = v;
      }
    out << first + 1 << ", 1, 3\n" << along_x + 1 << ", 2, 3\n" << along_y + 1 << ", 3, 3\n";
  }
  out << "*STEP\n*STATIC\n";
  // Uniform tractions: on a 6-node triangle of area A, a third of t A at each edge node.
  std::map<Index, Vec3> force;
  for (const FaceLoad& l : analysis.loads) {
    const std::set<Index> patches = face_nodes(l.faces, l.label);
    for (std::size_t b = 0; b < m.boundary.size(); ++b) {
      if (!patches.count(m.boundary_patch[b])) continue;
      const auto& f = m.boundary[b];
      const double area =
          0.5 * geometry::norm(geometry::cross(m.points[f[1]] - m.points[f[0]], m.points[f[2]] - m.points[f[0]]));
      for (Index v : m.boundary_edge_points[b]) force[v] += (area / 3.0) * l.traction;
    }
  }
  if (!force.empty()) {
    out << "*CLOAD\n";
    for (const auto& [v, f] : force)
      for (int d = 0; d < 3; ++d)
        if (f[d] != 0.0) out << v + 1 << ", " << d + 1 << ", " << num(f[d]) << '\n';
  }
  if (!crack_nodes.empty()) out << "*NODE PRINT, NSET=CRACK_NODES\nU\n";
  out << "*END STEP\n";
  return out.str();
}

std::vector<FrontSif> displacement_correlation(const Model& run, const std::vector<Vec3>& u, double young,
                                               double poisson) {
  const geometry::TetMesh& m = run.mesh;
  const geometry::CrackedSurface& c = run.cracked;
  if (!m.quadratic() || c.side.size() != m.boundary.size())
    throw Error(ErrorCode::InvalidArgument, "displacement correlation needs the quadratic mesh of a cracked run");
  std::unordered_map<std::uint64_t, Index> edge_point;
  for (std::size_t b = 0; b < m.boundary.size(); ++b)
    for (int i = 0; i < 3; ++i)
      edge_point.emplace(edge_key(m.boundary[b][i], m.boundary[b][(i + 1) % 3]), m.boundary_edge_points[b][i]);
  auto lower = [&](Index v) { return c.twin[v] == NO_INDEX ? v : c.twin[v]; };
  // Upper crack-face nodes (corners and edge points) and their lower copies.
  std::vector<std::pair<Index, Index>> pairs;
  {
    std::set<std::uint64_t> done;
    for (std::size_t b = 0; b < m.boundary.size(); ++b) {
      if (c.side[b] <= 0) continue;
      const auto& f = m.boundary[b];
      for (int i = 0; i < 3; ++i) {
        const Index a = f[i], e = f[(i + 1) % 3];
        if (c.twin[a] != NO_INDEX && done.insert(static_cast<std::uint64_t>(a)).second) pairs.push_back({a, lower(a)});
        const auto low = edge_point.find(edge_key(lower(a), lower(e)));
        const Index mid = m.boundary_edge_points[b][i];
        if (low != edge_point.end() && low->second != mid && done.insert(static_cast<std::uint64_t>(mid)).second)
          pairs.push_back({mid, low->second});
      }
    }
  }
  auto pairs_near = [&](const Vec3& q, double reach) {
    std::vector<std::pair<Index, Index>> near;
    for (const auto& pr : pairs)
      if (geometry::squared_norm(m.points[pr.first] - q) <= reach * reach) near.push_back(pr);
    return near;
  };
  const double plane_strain = young / (8.0 * (1.0 - poisson * poisson)) * std::sqrt(2.0 * M_PI);
  const double tearing = young / (8.0 * (1.0 + poisson)) * std::sqrt(2.0 * M_PI);

  std::vector<FrontSif> out;
  for (std::size_t k = 0; k < c.fronts.size(); ++k) {
    const geometry::CrackFront& front = c.fronts[k];
    FrontSif fs;
    fs.crack = c.crack_names[k];
    fs.closed = front.closed;
    const std::set<Index> on_front(front.points.begin(), front.points.end());
    // The upper crack faces at each front point.
    std::map<Index, std::vector<std::size_t>> upper_at;
    for (std::size_t b = 0; b < m.boundary.size(); ++b)
      if (c.side[b] > 0 && c.crack[b] == static_cast<Index>(k))
        for (Index v : m.boundary[b])
          if (on_front.count(v)) upper_at[v].push_back(b);
    const std::size_t n = front.points.size();
    // Arc length at each front point, and the distance of a point to the front polyline with
    // the arc length of its nearest front point.
    std::vector<double> arc(n + 1, 0.0);
    for (std::size_t i = 1; i <= n; ++i)
      arc[i] = arc[i - 1] + (i < n || front.closed
                                 ? geometry::distance(m.points[front.points[i - 1]], m.points[front.points[i % n]])
                                 : 0.0);
    const double length = arc[n];
    const std::size_t segments = front.closed ? n : n - 1;
    auto front_distance = [&](const Vec3& q) {
      double best = HUGE_VAL, at = 0.0;
      for (std::size_t i = 0; i < segments; ++i) {
        const Vec3 a = m.points[front.points[i]], b = m.points[front.points[(i + 1) % n]];
        const double f = geometry::closest_on_segment(q, a, b);
        const double d2 = geometry::squared_norm(q - (a + f * (b - a)));
        if (d2 < best) {
          best = d2;
          at = arc[i] + f * (arc[i + 1] - arc[i]);
        }
      }
      return std::pair<double, double>(std::sqrt(best), at);
    };
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const Index p = front.points[i];
      const Vec3 P = m.points[p];
      if (i > 0) s += geometry::distance(P, m.points[front.points[i - 1]]);
      FrontPointSif fp;
      fp.point = p;
      fp.at = P;
      fp.s = s;
      // The local frame: t along the front, n the crack normal, b ahead of the front.
      const Index prev = i > 0 ? front.points[i - 1] : (front.closed ? front.points[n - 1] : p);
      const Index next = i + 1 < n ? front.points[i + 1] : (front.closed ? front.points[0] : p);
      Vec3 t = geometry::normalized(m.points[next] - m.points[prev]);
      Vec3 normal{0, 0, 0}, behind{0, 0, 0};
      for (std::size_t b : upper_at[p]) {
        const auto& f = m.boundary[b];
        normal -= geometry::cross(m.points[f[1]] - m.points[f[0]], m.points[f[2]] - m.points[f[0]]);
        behind += (m.points[f[0]] + m.points[f[1]] + m.points[f[2]]) / 3.0 - P;
      }
      Vec3 nn = geometry::normalized(normal - geometry::dot(normal, t) * t);
      Vec3 ahead = geometry::cross(nn, t);
      if (geometry::dot(ahead, behind) > 0) {
        ahead = -ahead;
        t = -t;
      }
      // The crack-face node pairs behind the point (corners and edge points of the upper
      // faces, their lower copies at the same place), in the local frame: r behind the
      // front, z along it.
      const double h = 0.5 * (geometry::distance(P, m.points[prev]) + geometry::distance(P, m.points[next])) /
                       (prev == p || next == p ? 0.5 : 1.0);
      struct Sample {
        double r;
        Vec3 k;  // apparent K_I, K_II, K_III at r
      };
      std::vector<Sample> samples;
      for (double width : {1.0, 2.0}) {
        samples.clear();
        for (const auto& [up, low] : pairs_near(P, R_MAX * h + width * h)) {
          const Vec3 d = m.points[up] - P;
          if (!(geometry::dot(d, ahead) < 0.0)) continue;  // behind the front
          // r: the distance to the front (curved, not to P's tangent line), z: how far
          // along the front from P the node's nearest front point lies.
          const auto [r, along] = front_distance(m.points[up]);
          double z = along - s;
          if (front.closed) z -= length * std::round(z / length);
          if (!(r >= R_MIN * h && r <= R_MAX * h && std::fabs(z) <= width * h)) continue;
          const Vec3 jump = u[up] - u[low];
          if (!geometry::is_finite(jump)) continue;
          const double scale = std::sqrt(1.0 / r);
          samples.push_back(
              {r, Vec3{plane_strain * scale * geometry::dot(jump, nn),
                       plane_strain * scale * geometry::dot(jump, ahead), tearing * scale * geometry::dot(jump, t)}});
        }
        if (samples.size() >= 4) break;
      }
      // K at the front: the apparent values extrapolated to r = 0 (least squares line).
      double sr = 0, srr = 0;
      Vec3 sk{0, 0, 0}, srk{0, 0, 0};
      for (const Sample& q : samples) {
        sr += q.r;
        srr += q.r * q.r;
        sk += q.k;
        srk += q.r * q.k;
      }
      const double cnt = static_cast<double>(samples.size()), det = cnt * srr - sr * sr;
      double k1 = NAN, k2 = NAN, k3 = NAN;
      if (samples.size() >= 2 && det > 1e-12 * cnt * srr) {
        const Vec3 k0 = (srr * sk - sr * srk) / det;
        k1 = k0.x;
        k2 = k0.y;
        k3 = k0.z;
      } else if (!samples.empty()) {
        k1 = sk.x / cnt;
        k2 = sk.y / cnt;
        k3 = sk.z / cnt;
      }
      fp.normal = nn;
      fp.ahead = ahead;
      fp.tangent = t;
      fp.edges = static_cast<int>(samples.size());
      fp.k1 = fp.raw_k1 = k1;
      fp.k2 = fp.raw_k2 = k2;
      fp.k3 = fp.raw_k3 = k3;
      fs.points.push_back(fp);
    }
    if (!front.closed && n >= 8) {
      // The free-surface ends: the boundary layer takes the interior's trend.
      auto extrapolate_end = [&](bool from_start) {
        auto at = [&](std::size_t k) -> FrontPointSif& { return fs.points[from_start ? k : n - 1 - k]; };
        auto dist = [&](std::size_t k) { return std::fabs(at(k).s - at(0).s); };
        const double h = dist(2) / 2.0;  // the end's front edge length
        std::vector<std::size_t> layer, fit;
        for (std::size_t k = 0; k < n / 2; ++k) {
          if (dist(k) < 1.5 * h)
            layer.push_back(k);
          else if (dist(k) <= 5.5 * h)
            fit.push_back(k);
        }
        if (fit.size() < 2) return;
        double sx = 0, sxx = 0;
        Vec3 sy{0, 0, 0}, sxy{0, 0, 0};
        for (std::size_t k : fit) {
          const double x = dist(k);
          const Vec3 y{at(k).raw_k1, at(k).raw_k2, at(k).raw_k3};
          if (!geometry::is_finite(y)) return;
          sx += x;
          sxx += x * x;
          sy += y;
          sxy += x * y;
        }
        const double cnt = static_cast<double>(fit.size()), det = cnt * sxx - sx * sx;
        if (!(det > 0)) return;
        const Vec3 slope = (cnt * sxy - sx * sy) / det, intercept = (sy - sx * slope) / cnt;
        for (std::size_t k : layer) {
          const Vec3 v = intercept + dist(k) * slope;
          at(k).k1 = v.x;
          at(k).k2 = v.y;
          at(k).k3 = v.z;
          at(k).extrapolated = true;
        }
      };
      extrapolate_end(true);
      extrapolate_end(false);
    }
    out.push_back(std::move(fs));
  }
  return out;
}


void check_calculix(const CalculixJob& sif) {
  if (sif.work_dir.empty()) throw Error(ErrorCode::InvalidArgument, "the CalculiX job needs a folder");
  if (std::system(("command -v " + shell_quoted(sif.ccx) + " > /dev/null 2>&1").c_str()) != 0)
    throw Error(ErrorCode::MeshingFailed,
                "CalculiX (" + sif.ccx + ") is not installed or not on PATH: apt-get install calculix-ccx");
  std::error_code ec;
  std::filesystem::create_directories(sif.work_dir, ec);
  if (ec) throw Error(ErrorCode::FileWrite, sif.work_dir.string() + ": cannot make the folder: " + ec.message());
}

CalculixSolution run_calculix(const Model& run, const Analysis& analysis, const CalculixJob& job) {
  check_calculix(job);
  CalculixSolution sol;
  std::error_code ec;
  sol.deck = job.work_dir / (job.name + ".inp");
  geometry::write_text(sol.deck, calculix_deck(run, analysis));
  const std::filesystem::path dat = job.work_dir / (job.name + ".dat"), log = job.work_dir / (job.name + ".log");
  std::filesystem::remove(dat, ec);
  const auto t0 = std::chrono::steady_clock::now();
  const std::string command = "cd " + shell_quoted(job.work_dir.string()) + " && " + shell_quoted(job.ccx) + " -i " +
                              shell_quoted(job.name) + " > " + shell_quoted(log.filename().string()) + " 2>&1";
  const int status = std::system(command.c_str());
  sol.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // system() ignores SIGINT while the solver runs; the solver (same process group) gets it.
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (WIFSIGNALED(status) && (WTERMSIG(status) == SIGINT || WTERMSIG(status) == SIGTERM))
    geometry::request_stop(WTERMSIG(status));
  else if (code == 128 + SIGINT || code == 128 + SIGTERM)  // the shell reports its child's signal so
    geometry::request_stop(code - 128);
  geometry::check_stop();
  if (status != 0 || !std::filesystem::exists(dat))
    throw Error(ErrorCode::MeshingFailed, "CalculiX failed on " + sol.deck.string() + " (exit status " +
                                              std::to_string(status) + "); see " + log.string());

  // The crack faces' displacements: "node ux uy uz" lines after the set's header.
  std::vector<Vec3> u(run.mesh.points.size(), Vec3{NAN, NAN, NAN});
  {
    std::ifstream in(dat);
    std::string line;
    bool in_block = false;
    std::size_t read = 0;
    while (std::getline(in, line)) {
      if (line.find("displacements") != std::string::npos) {
        in_block = true;
        continue;
      }
      if (!in_block) continue;
      std::istringstream fields(line);
      long long node = 0;
      double x = 0, y = 0, z = 0;
      if (!(fields >> node >> x >> y >> z)) {
        if (read > 0) in_block = false;
        continue;
      }
      if (node >= 1 && node <= static_cast<long long>(u.size())) {
        u[node - 1] = {x, y, z};
        ++read;
      }
    }
    if (read == 0)
      throw Error(ErrorCode::MeshingFailed,
                  dat.string() + ": no displacements of the crack faces in CalculiX's output");
  }
  sol.log = log;
  sol.u = std::move(u);
  return sol;
}

}  // namespace crackmesh::fracture
