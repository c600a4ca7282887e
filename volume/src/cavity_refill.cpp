// Quality-driven local back-tracking with element deletion (paper 2.3.2): a bad tet and
// the tets across its faces are deleted and the cavity they leave is refilled by joining
// its faces to a point of its kernel, when that raises the worst quality there; else by the
// advancing front, as the paper falls back to the volume mesher's face deletion.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/predicates.h"
#include "crackmesh/geometry/quality.h"
#include "crackmesh/volume/mesher.h"
#include "improver.h"

namespace crackmesh::volume::detail {
namespace {

// A 64-bit hash of a cavity's refill input: its points' coordinates (their bits), its
// triangles and the quality to beat, each word mixed in turn (splitmix64's finaliser).
std::uint64_t input_hash(const geometry::SurfaceMesh& sub, double old_worst) {
  std::uint64_t h = 0x9E3779B97F4A7C15ull;
  const auto mix = [&h](std::uint64_t w) {
    h ^= w + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    h ^= h >> 30;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 27;
    h *= 0x94D049BB133111EBull;
    h ^= h >> 31;
  };
  const auto bits = [](double x) {
    std::uint64_t w;
    std::memcpy(&w, &x, sizeof w);
    return w;
  };
  for (const Vec3& p : sub.points) {
    mix(bits(p.x));
    mix(bits(p.y));
    mix(bits(p.z));
  }
  for (const Triangle& f : sub.triangles)
    mix((static_cast<std::uint64_t>(f[0]) << 42) ^ (static_cast<std::uint64_t>(f[1]) << 21) ^ f[2]);
  mix(bits(old_worst));
  return h;
}

}  // namespace

// The tets of `region` across the inner faces of the tets in `cavity`, added to it.
void Improver::grow_cavity(std::vector<Index>& cavity, Index region) const {
  const std::size_t n = cavity.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Tet k = mesh_.tets[cavity[i]];
    for (const auto& lf : geometry::TET_FACES) {
      const Index a = k[lf[0]], b = k[lf[1]], c = k[lf[2]];
      if (is_boundary_face(a, b, c)) continue;
      for (Index u : tets_with(a, b)) {
        if (mesh_.region[u] != region || std::find(cavity.begin(), cavity.end(), u) != cavity.end()) continue;
        const Tet& w = mesh_.tets[u];
        if (w[0] == c || w[1] == c || w[2] == c || w[3] == c) cavity.push_back(u);
      }
    }
  }
}

// The tet and its face neighbours first; when that cavity cannot be refilled better, the
// neighbours of those too (a flat tet between two boundary faces that meet at nearly 180
// degrees often needs the wider cavity).
bool Improver::refill_cavity(Index t) {
  const Index region = mesh_.region[t];
  std::vector<Index> cavity{t};
  grow_cavity(cavity, region);
  if (refill(cavity, region)) return true;
  grow_cavity(cavity, region);
  return refill(cavity, region);
}

bool Improver::refill(const std::vector<Index>& cavity, Index region) {
  // The cavity's boundary: tet faces not shared inside it, wound toward the inside.
  std::map<std::array<Index, 3>, std::pair<int, Triangle>> faces;
  double old_worst = HUGE_VAL;
  for (Index u : cavity) {
    const Tet& w = mesh_.tets[u];
    old_worst = std::min(old_worst, quality(w));
    for (const auto& lf : geometry::TET_FACES) {
      const Triangle f{w[lf[0]], w[lf[2]], w[lf[1]]};  // outward reversed: the inside is positive
      std::array<Index, 3> key = f;
      std::sort(key.begin(), key.end());
      auto& e = faces[key];
      e.first += 1;
      e.second = f;
    }
  }
  std::vector<Triangle> hull;
  for (const auto& [key, e] : faces)
    if (e.first == 1) hull.push_back(e.second);
  // Every point of the cavity must stay on its boundary (none may be left inside).
  std::vector<Index> on_hull;
  for (const Triangle& f : hull) on_hull.insert(on_hull.end(), f.begin(), f.end());
  std::sort(on_hull.begin(), on_hull.end());
  for (Index u : cavity)
    for (Index v : mesh_.tets[u])
      if (!std::binary_search(on_hull.begin(), on_hull.end(), v)) return false;
  const std::optional<Vec3> p = find_kernel_point(mesh_.points, hull);
  if (p) {
    double new_worst = HUGE_VAL;
    for (const Triangle& f : hull) {
      const auto& P = mesh_.points;
      new_worst = std::min(new_worst, geometry::radius_ratio(P[f[0]], P[f[1]], P[f[2]], *p));
    }
    if (new_worst > old_worst + 1e-9) {
      const Index v = add_point(*p);
      for (Index u : cavity) kill_tet(u);
      for (const Triangle& f : hull) add_tet({f[0], f[1], f[2], v}, region);
      ++stats_.cavity_refills;
      return true;
    }
  }
  return refill_by_front(cavity, hull, old_worst, region);
}

// The paper's fallback: the cavity is meshed again by the advancing front itself (with
// its back-tracking by face deletion), its boundary kept; taken when its worst tet is
// better than the worst of the deleted ones.
bool Improver::refill_by_front(const std::vector<Index>& cavity, const std::vector<Triangle>& hull, double old_worst,
                               Index region) {
  geometry::SurfaceMesh sub;
  std::map<Index, Index> local;  // mesh point -> sub point
  std::vector<Index> global;
  for (const Triangle& f : hull)
    for (Index v : f)
      if (local.emplace(v, static_cast<Index>(global.size())).second) {
        global.push_back(v);
        sub.points.push_back(mesh_.points[v]);
      }
  for (const Triangle& f : hull) sub.triangles.push_back({local[f[0]], local[f[2]], local[f[1]]});  // outward
  const std::uint64_t key = input_hash(sub, old_worst);
  if (failed_refills_.count(key)) return false;
  ++stats_.front_refill_attempts;
  geometry::TetMesh filled;
  try {
    filled = generate(sub);
  } catch (const geometry::Error& e) {
    if (e.code() == geometry::ErrorCode::Stopped) throw;
    failed_refills_.insert(key);
    return false;  // the front could not close it
  }
  // Points the front inserted get ids after the mesh's own.
  std::vector<Index> id(filled.points.size());
  for (std::size_t v = 0; v < filled.points.size(); ++v)
    id[v] = v < global.size() ? global[v] : mesh_.nb_points() + static_cast<Index>(v - global.size());
  double new_worst = HUGE_VAL;
  for (const Tet& k : filled.tets) {
    const Vec3& a = filled.points[k[0]];
    new_worst =
        std::min(new_worst, geometry::radius_ratio(a, filled.points[k[1]], filled.points[k[2]], filled.points[k[3]]));
  }
  if (!(new_worst > old_worst + 1e-9)) {
    failed_refills_.insert(key);
    return false;
  }
  for (std::size_t v = global.size(); v < filled.points.size(); ++v) add_point(filled.points[v]);
  for (const Tet& k : filled.tets)
    if (!positive({id[k[0]], id[k[1]], id[k[2]], id[k[3]]})) {
      // (cannot happen for a cavity inside one crack side; kept exact all the same)
      for (std::size_t v = global.size(); v < filled.points.size(); ++v) drop_last_point();
      return false;
    }
  for (Index u : cavity) kill_tet(u);
  for (const Tet& k : filled.tets) add_tet({id[k[0]], id[k[1]], id[k[2]], id[k[3]]}, region);
  ++stats_.cavity_refills;
  ++stats_.front_refills;
  return true;
}

}  // namespace crackmesh::volume::detail
