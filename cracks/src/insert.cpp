// Insertion of embedded cracks into a body's boundary (see insert.h).
#include "crackmesh/cracks/insert.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <variant>
#include <vector>

#include "breaking.h"
#include "surface_crack.h"
#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/intersect.h"

namespace crackmesh::cracks {
namespace {

using geometry::Box3;
using geometry::Error;
using geometry::ErrorCode;
using geometry::Index;
using geometry::NO_INDEX;
using geometry::Triangle;
using geometry::Vec3;

Box3 box_of(const std::vector<Vec3>& p, const Triangle& t) {
  Box3 b;
  for (Index v : t) b.extend(p[v]);
  return b;
}

bool overlap(const Box3& a, const Box3& b) {
  return a.min.x <= b.max.x && b.min.x <= a.max.x && a.min.y <= b.max.y && b.min.y <= a.max.y && a.min.z <= b.max.z &&
         b.min.z <= a.max.z;
}

Box3 grown(Box3 b, double d) {
  b.min = b.min - Vec3{d, d, d};
  b.max = b.max + Vec3{d, d, d};
  return b;
}

// The body triangles whose boxes meet `box`.
std::vector<Index> near_triangles(const geometry::SurfaceMesh& body, const Box3& box) {
  std::vector<Index> near;
  for (Index t = 0; t < body.nb_triangles(); ++t)
    if (overlap(box_of(body.points, body.triangles[t]), box)) near.push_back(t);
  return near;
}

// The first body triangle of `near` that a triangle of `surface` meets, or NO_INDEX.
Index first_met(const geometry::SurfaceMesh& body, const std::vector<Index>& near,
                const geometry::SurfaceMesh& surface) {
  const auto& cp = surface.points;
  for (const Triangle& ct : surface.triangles) {
    const Box3 cb = box_of(cp, ct);
    for (Index t : near) {
      const Triangle& bt = body.triangles[t];
      if (overlap(cb, box_of(body.points, bt)) &&
          geometry::triangle_triangle_intersect(cp[ct[0]], cp[ct[1]], cp[ct[2]], body.points[bt[0]],
                                                body.points[bt[1]], body.points[bt[2]]))
        return t;
    }
  }
  return NO_INDEX;
}

// Whether cut_mouths takes the crack: a surface-breaking shape, or a crack surface from a
// file that meets the body's surface (read to see).
bool breaks_surface(const geometry::SurfaceMesh& body, const CrackSpec& spec) {
  const auto* file = std::get_if<SurfaceCrack>(&spec.shape);
  if (!file) return detail::is_surface_breaking(spec.shape);
  const CrackSurface crack = read_crack_surface(spec.name, file->file);
  Box3 crack_box;
  for (const Vec3& p : crack.mesh.points) crack_box.extend(p);
  return first_met(body, near_triangles(body, crack_box), crack.mesh) != NO_INDEX;
}

// The winding number of the closed surface around p (about 1 inside, 0 outside).
double winding_number(const geometry::SurfaceMesh& s, const Vec3& p) {
  double total = 0.0;
  for (const Triangle& t : s.triangles) {
    const Vec3 a = s.points[t[0]] - p, b = s.points[t[1]] - p, c = s.points[t[2]] - p;
    const double la = norm(a), lb = norm(b), lc = norm(c);
    const double num = dot(a, cross(b, c));
    const double den = la * lb * lc + dot(a, b) * lc + dot(b, c) * la + dot(c, a) * lb;
    total += 2.0 * std::atan2(num, den);
  }
  return total / (4.0 * M_PI);
}

}  // namespace

geometry::CrackedSurface insert(const geometry::SurfaceMesh& input_body, const std::vector<CrackSpec>& all_specs,
                                const CrackMeshParams& params, const surface::CadModel* cad) {
  // Surface-breaking cracks first: their mouths change the body's triangulation.
  std::vector<CrackSpec> breaking, specs;
  std::vector<char> breaks;
  for (const CrackSpec& spec : all_specs) {
    breaks.push_back(breaks_surface(input_body, spec));
    (breaks.back() ? breaking : specs).push_back(spec);
  }
  geometry::SurfaceMesh body = input_body;
  if (body.patch.empty()) body.patch.assign(body.triangles.size(), 0);
  const std::vector<detail::BrokenCrack> broken = detail::cut_mouths(body, breaking, params, cad);

  std::vector<CrackSurface> cracks;
  for (const CrackSpec& spec : specs) cracks.push_back(mesh_crack(spec, params));

  // Each crack lies inside the body, clear of its boundary.
  for (std::size_t k = 0; k < cracks.size(); ++k) {
    const CrackSurface& c = cracks[k];
    const std::string name = "crack " + specs[k].name;
    const double clearance = specs[k].front_size;
    Box3 crack_box;
    for (const Vec3& p : c.mesh.points) crack_box.extend(p);
    const std::vector<Index> near = near_triangles(body, grown(crack_box, clearance));  // body triangles near the crack
    if (const Index t = first_met(body, near, c.mesh); t != NO_INDEX)
      throw Error(ErrorCode::InvalidArgument,
                  name + " meets the body's boundary (triangle " + std::to_string(t) +
                      "): an embedded crack must lie inside the body; a crack that breaks the surface needs a "
                      "surface-breaking type");
    if (winding_number(body, c.mesh.points[c.front.points.front()]) < 0.5)
      throw Error(ErrorCode::InvalidArgument, name + " lies outside the body");
    for (const Vec3& p : c.mesh.points)
      for (Index t : near) {
        const Triangle& bt = body.triangles[t];
        const double d = std::sqrt(
            geometry::squared_distance_to_triangle(p, body.points[bt[0]], body.points[bt[1]], body.points[bt[2]]));
        if (d < clearance)
          throw Error(ErrorCode::InvalidArgument, name + " comes within " + std::to_string(d) +
                                                      " of the body's boundary (triangle " + std::to_string(t) +
                                                      "), closer than its front_size " + std::to_string(clearance));
      }
  }
  // Every crack in the scenario's order, embedded or surface-breaking.
  struct Placed {
    const CrackSpec* spec;
    const std::vector<Vec3>* points;
    const std::vector<Triangle>* triangles;
    const std::vector<Index>* body_id;  // surface-breaking: the body points among its points
    const std::vector<Index>* front;
    bool closed;
  };
  std::vector<Placed> placed;
  {
    std::size_t e = 0, k = 0;
    for (std::size_t i = 0; i < all_specs.size(); ++i) {
      const CrackSpec& spec = all_specs[i];
      if (breaks[i]) {
        const detail::BrokenCrack& c = broken[k++];
        placed.push_back({&spec, &c.points, &c.triangles, &c.body_id, &c.front, false});
      } else {
        const CrackSurface& c = cracks[e++];
        placed.push_back({&spec, &c.mesh.points, &c.mesh.triangles, nullptr, &c.front.points, true});
      }
    }
  }
  // No two cracks meet.
  for (std::size_t i = 0; i < placed.size(); ++i)
    for (std::size_t j = i + 1; j < placed.size(); ++j) {
      const auto& pa = *placed[i].points;
      const auto& pb = *placed[j].points;
      const double gap = std::min(placed[i].spec->front_size, placed[j].spec->front_size);
      for (const Triangle& ta : *placed[i].triangles) {
        const Box3 ba = grown(box_of(pa, ta), gap);
        for (const Triangle& tb : *placed[j].triangles)
          if (overlap(ba, box_of(pb, tb)) &&
              geometry::triangle_triangle_intersect(pa[ta[0]], pa[ta[1]], pa[ta[2]], pb[tb[0]], pb[tb[1]], pb[tb[2]]))
            throw Error(ErrorCode::InvalidArgument,
                        "cracks " + placed[i].spec->name + " and " + placed[j].spec->name + " meet");
      }
    }

  geometry::CrackedSurface out;
  geometry::SurfaceMesh& s = out.surface;
  s = body;
  const Index nb_body_triangles = s.nb_triangles();
  out.twin.assign(s.points.size(), NO_INDEX);
  out.point_side.assign(s.points.size(), 0);
  out.side.assign(s.triangles.size(), 0);
  out.crack.assign(s.triangles.size(), NO_INDEX);
  Index next_patch = 0;
  for (Index p : s.patch) next_patch = std::max(next_patch, p + 1);
  for (const auto& [id, name] : s.patch_names) next_patch = std::max(next_patch, id + 1);
  for (std::size_t k = 0; k < placed.size(); ++k) {
    const Placed& c = placed[k];
    const std::vector<Vec3>& points = *c.points;
    std::vector<char> on_front(points.size(), 0);
    for (Index v : *c.front) on_front[v] = 1;
    // Upper points (originals, or the body's own on a mouth), then the twins of those off
    // the front.
    std::vector<Index> upper(points.size()), lower(points.size());
    for (std::size_t v = 0; v < points.size(); ++v) {
      const Index b = c.body_id ? (*c.body_id)[v] : NO_INDEX;
      if (b != NO_INDEX) {
        upper[v] = b;
        out.point_side[b] = on_front[v] ? 0 : 1;
        continue;
      }
      upper[v] = s.nb_points();
      s.points.push_back(points[v]);
      out.point_side.push_back(on_front[v] ? 0 : 1);
      out.twin.push_back(NO_INDEX);
    }
    for (std::size_t v = 0; v < points.size(); ++v) {
      if (on_front[v]) {
        lower[v] = upper[v];
        continue;
      }
      lower[v] = s.nb_points();
      s.points.push_back(points[v]);
      out.point_side.push_back(-1);
      out.twin.push_back(upper[v]);
      out.twin[upper[v]] = lower[v];
    }
    if (c.body_id) {
      // Body triangles below the crack plane take the mouth's twins: the mouth opens.
      const detail::BrokenCrack& b = broken[std::count_if(placed.begin(), placed.begin() + k,
                                                          [](const Placed& q) { return q.body_id != nullptr; })];
      std::vector<char> mouth(s.points.size(), 0);
      for (std::size_t v = 0; v < points.size(); ++v)
        if ((*c.body_id)[v] != NO_INDEX && !on_front[v]) mouth[(*c.body_id)[v]] = 1;
      for (Index t = 0; t < nb_body_triangles; ++t) {
        Triangle& f = s.triangles[t];
        if (!(mouth[f[0]] || mouth[f[1]] || mouth[f[2]])) continue;
        const Vec3 centre = (s.points[f[0]] + s.points[f[1]] + s.points[f[2]]) / 3.0;
        if (b.height(centre) >= 0.0) continue;
        for (Index& v : f)
          if (mouth[v]) v = out.twin[v];
      }
    }
    const Index up_patch = next_patch++, low_patch = next_patch++;
    s.patch_names[up_patch] = c.spec->name + "_upper";
    s.patch_names[low_patch] = c.spec->name + "_lower";
    // The crack mesh's normal is the crack normal: the upper face (material above) is wound
    // against it, the lower face with it.
    for (const Triangle& t : *c.triangles) {
      s.triangles.push_back({upper[t[0]], upper[t[2]], upper[t[1]]});
      s.patch.push_back(up_patch);
      out.side.push_back(1);
      out.crack.push_back(static_cast<Index>(k));
    }
    for (const Triangle& t : *c.triangles) {
      s.triangles.push_back({lower[t[0]], lower[t[1]], lower[t[2]]});
      s.patch.push_back(low_patch);
      out.side.push_back(-1);
      out.crack.push_back(static_cast<Index>(k));
    }
    geometry::CrackFront front;
    for (Index v : *c.front) front.points.push_back(upper[v]);
    front.closed = c.closed;
    out.fronts.push_back(front);
    out.crack_names.push_back(c.spec->name);
  }
  return out;
}

}  // namespace crackmesh::cracks
