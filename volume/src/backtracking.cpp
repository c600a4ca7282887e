// Back-tracking with face deletion (paper 2.2.3), for a face the two phases cannot use.
//
// The tets behind the front faces around the stuck face are deleted, which opens a
// larger cavity whose faces go back to the geometry phase. When the opened cavity is a
// closed component of the front and its centroid sees every face of it from the open
// side (a visible kernel), it is filled at once by connecting its faces to a new point
// there; faces that hide the centroid have the tets behind them deleted first, as in the
// paper. Each place back-tracked grows its deletion radius on every new visit, and a
// place visited too often ends the run with a located error.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <unordered_set>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/predicates.h"
#include "front_mesher.h"
#include "kernel_point.h"

namespace crackmesh::volume::detail {
namespace {

constexpr int MAX_VISITS = 12;
constexpr std::size_t MAX_STAR_FACES = 400;

using geometry::edge_key;
}  // namespace

void FrontMesher::fail(Index f, const std::string& why) const {
  if (const char* dump = std::getenv("CRACKMESH_DUMP_FRONT")) {
    // Debugging aid: the remaining front as an OBJ file.
    std::FILE* out = std::fopen(dump, "w");
    if (out) {
      for (const Vec3& p : points_) std::fprintf(out, "v %.17g %.17g %.17g\n", p.x, p.y, p.z);
      for (const FrontFace& g : faces_)
        if (g.alive) std::fprintf(out, "f %d %d %d\n", g.v[0] + 1, g.v[1] + 1, g.v[2] + 1);
      std::fclose(out);
    }
  }
  std::ostringstream msg;
  msg << "the advancing front could not be closed: " << why << "; " << nb_alive_faces_ << " front faces remain";
  Aabb box{{HUGE_VAL, HUGE_VAL, HUGE_VAL}, {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL}};
  for (std::size_t g = 0; g < faces_.size(); ++g)
    if (faces_[g].alive)
      for (Index v : faces_[g].v) box.extend(points_[v]);
  if (nb_alive_faces_ > 0)
    msg << " in the box [" << box.lo.x << ", " << box.lo.y << ", " << box.lo.z << "] - [" << box.hi.x << ", "
        << box.hi.y << ", " << box.hi.z << "]";
  if (f != NO_INDEX) {
    const FrontFace& face = faces_[f];
    const Vec3 c = (points_[face.v[0]] + points_[face.v[1]] + points_[face.v[2]]) / 3.0;
    msg << "; stuck at face (" << face.v[0] << ", " << face.v[1] << ", " << face.v[2] << ") near (" << c.x << ", "
        << c.y << ", " << c.z << ")";
  }
  throw geometry::Error(geometry::ErrorCode::MeshingFailed, msg.str());
}

void FrontMesher::backtrack(Index f) {
  if (++stats_.backtracks > params_.max_backtracks) fail(f, "too many back-tracking steps");
  const FrontFace seed = faces_[f];
  const Vec3 a = points_[seed.v[0]], b = points_[seed.v[1]], c = points_[seed.v[2]];
  const Vec3 centre = (a + b + c) / 3.0;
  const double edge = std::max({distance(a, b), distance(b, c), distance(c, a)});
  // Visits to this place, keyed by its position on a grid of the local size.
  const double cell = 2.0 * edge;
  const auto q = [&](double v) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / cell)) & 0x1FFFFF);
  };
  const std::uint64_t place = (q(centre.x) << 42) | (q(centre.y) << 21) | q(centre.z);
  const int visits = ++backtrack_level_[place];
  if (std::getenv("CRACKMESH_DEBUG"))
    std::fprintf(
        stderr,
        "[volume] backtrack %lld: face (%d %d %d) area %g near (%g %g %g), visit %d, %lld tets, %d front faces\n",
        static_cast<long long>(stats_.backtracks), seed.v[0], seed.v[1], seed.v[2], seed.area, centre.x, centre.y,
        centre.z, visits, static_cast<long long>(stats_.tets), nb_alive_faces_);
  if (visits > MAX_VISITS) fail(f, "back-tracking did not resolve a cavity");

  // Delete the tets behind the front faces within a radius that grows with each visit.
  const double radius = edge * (0.75 + 0.5 * visits);
  std::vector<Index> doomed;
  face_tree_.query({centre - Vec3{radius, radius, radius}, centre + Vec3{radius, radius, radius}}, [&](std::int32_t g) {
    const Index t = faces_[g].behind_tet;
    if (t != NO_INDEX) doomed.push_back(t);
    return true;
  });
  std::sort(doomed.begin(), doomed.end());
  doomed.erase(std::unique(doomed.begin(), doomed.end()), doomed.end());
  for (Index t : doomed)
    if (tet_alive_[t]) delete_tet(t);

  // Fill the opened cavity through a visible kernel when it is a small component of the
  // front (every tet of the fill is checked like any other, so an open or pinched
  // component is safe); faces that hide every candidate point lose the tet behind them.
  for (int round = 0; round < 8; ++round) {
    std::vector<Index> component;
    if (!front_component(centre, 3.0 * radius, component)) break;
    std::vector<Index> hiding;
    if (fill_star(component, hiding)) return;
    auto delete_behind = [&](const std::vector<Index>& list) {
      bool deleted = false;
      for (Index g : list)
        if (faces_[g].alive && faces_[g].behind_tet != NO_INDEX && tet_alive_[faces_[g].behind_tet]) {
          delete_tet(faces_[g].behind_tet);
          deleted = true;
        }
      return deleted;
    };
    // Only original boundary faces hide the kernel: the paper deletes the tets behind
    // the cavity's other faces instead and tries again with the larger cavity.
    if (!delete_behind(hiding) && !delete_behind(component)) break;
  }
  // Otherwise the opened cavity goes back to the front, the stuck place first so that it
  // gets the room the deletion made before its neighbours take it again.
  face_tree_.query({centre - Vec3{radius, radius, radius}, centre + Vec3{radius, radius, radius}}, [&](std::int32_t g) {
    if (faces_[g].waiting) --nb_waiting_;
    faces_[g].waiting = false;
    push(g, -1);
    return true;
  });
  // The seed itself first of all, if it survived.
  if (faces_[f].alive) {
    if (faces_[f].waiting) --nb_waiting_;
    faces_[f].waiting = false;
    push(f, -2);
  }
}

bool FrontMesher::front_component(const Vec3& centre, double reach, std::vector<Index>& component) {
  std::unordered_map<std::uint64_t, std::vector<Index>> by_edge;
  std::vector<Index> near;
  face_tree_.query({centre - Vec3{reach, reach, reach}, centre + Vec3{reach, reach, reach}}, [&](std::int32_t g) {
    near.push_back(g);
    return true;
  });
  std::sort(near.begin(), near.end());
  for (Index g : near)
    for (int k = 0; k < 3; ++k) by_edge[edge_key(faces_[g].v[k], faces_[g].v[(k + 1) % 3])].push_back(g);
  Index start = NO_INDEX;
  double best = HUGE_VAL;
  for (Index g : near) {
    const Vec3 gc = (points_[faces_[g].v[0]] + points_[faces_[g].v[1]] + points_[faces_[g].v[2]]) / 3.0;
    const double d = squared_distance(gc, centre);
    if (d < best) best = d, start = g;
  }
  if (start == NO_INDEX) return false;
  component.assign(1, start);
  std::unordered_set<Index> in_component{start};
  for (std::size_t k = 0; k < component.size(); ++k) {
    if (component.size() > MAX_STAR_FACES) return false;
    const FrontFace& g = faces_[component[k]];
    for (int e = 0; e < 3; ++e) {
      const auto it = by_edge.find(edge_key(g.v[e], g.v[(e + 1) % 3]));
      if (it == by_edge.end()) continue;
      for (Index h : it->second)
        if (in_component.insert(h).second) component.push_back(h);
    }
  }
  return true;
}

bool FrontMesher::fill_star(const std::vector<Index>& component, std::vector<Index>& hiding) {
  std::vector<Triangle> faces;
  for (Index g : component) faces.push_back({faces_[g].v[0], faces_[g].v[1], faces_[g].v[2]});
  const std::optional<Vec3> kernel = find_kernel_point(points_, faces);
  hiding.clear();
  if (!kernel) {
    // The faces that hide the vertex centroid lose the tet behind them (paper 2.2.3).
    Vec3 centre{};
    for (const Triangle& f : faces) centre += (points_[f[0]] + points_[f[1]] + points_[f[2]]) / 3.0;
    centre = centre / static_cast<double>(faces.size());
    for (Index g : component) {
      const FrontFace& f = faces_[g];
      if (geometry::orient3d(points_[f.v[0]], points_[f.v[1]], points_[f.v[2]], centre) <= 0) hiding.push_back(g);
    }
    return false;
  }
  Aabb region = Aabb::of(*kernel);
  for (const Triangle& f : faces)
    for (Index v : f) region.extend(points_[v]);
  const Index p = add_point(*kernel);
  for (Index g : component) {
    if (!faces_[g].alive) continue;
    gather(region);                        // afresh: each tet made changes the front in the region
    if (!is_valid_tet(g, p)) return true;  // the rest goes back to the front; what was made is valid
    make_tet(g, p);
    ++stats_.backtracking_tets;
  }
  return true;
}

}  // namespace crackmesh::volume::detail
