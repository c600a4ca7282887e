// Surface-breaking planar cracks: the outline clipped by the body's section, the mouth cut
// into the body's triangulation (see breaking.h).
#include "breaking.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <unordered_map>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/quality.h"
#include "crackmesh/surface/cad.h"
#include "mesh_2d.h"
#include "surface_chart.h"
#include "surface_crack.h"

namespace crackmesh::cracks::detail {
namespace {

using mesh2d::CDT;
using mesh2d::GradedCriteria;
using mesh2d::Point2;
using mesh2d::leaves_chord;
using mesh2d::refine_keeping;

std::string vec_text(const Vec3& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%g, %g, %g", p.x, p.y, p.z);
  return buf;
}

using geometry::Error;
using geometry::ErrorCode;
using geometry::Index;
using geometry::NO_INDEX;
using geometry::SurfaceMesh;
using geometry::Triangle;

using geometry::edge_key;
// The crack plane with axes (e1, e2, n) right-handed, and the outline in it: the ellipse
// (x / c)^2 + (y / a)^2 < 1 centred at the origin, or the half-plane x < length.
// For a crack surface from a file, `chart` holds the surface over its mean plane (origin,
// e1, e2, n are the chart's): the outline is the surface's border, heights are taken over
// the surface, and plane points are lifted onto it.
struct Outline {
  Vec3 origin, e1, e2, n;
  bool ellipse = true;
  double a = 0.0, c = 0.0, length = 0.0;
  const SurfaceChart* chart = nullptr;

  double x(const Vec3& p) const { return dot(p - origin, e1); }
  double y(const Vec3& p) const { return dot(p - origin, e2); }
  double height(const Vec3& p) const { return chart ? chart->height(p) : dot(p - origin, n); }
  Vec3 at(double px, double py) const { return chart ? chart->at(px, py) : origin + px * e1 + py * e2; }
  Vec3 normal_at(const Vec3& p) const { return chart ? chart->normal_at(x(p), y(p)) : n; }
  // Negative inside the outline.
  double f(double px, double py) const {
    if (chart) return chart->signed_distance(px, py);
    return ellipse ? (px / c) * (px / c) + (py / a) * (py / a) - 1.0 : px - length;
  }
};

Outline outline_of(const SurfaceChart& chart) {
  Outline o;
  o.origin = chart.origin;
  o.e1 = chart.e1;
  o.e2 = chart.e2;
  o.n = chart.n;
  o.ellipse = false;
  o.chart = &chart;
  return o;
}

Vec3 in_plane(const Vec3& v, const Vec3& n) { return geometry::normalized(v - dot(v, n) * n); }

Outline outline_of(const CrackSpec& spec) {
  Outline o;
  if (const auto* s = std::get_if<SemiEllipticalCrack>(&spec.shape)) {
    o.origin = s->center;
    o.n = geometry::normalized(s->normal);
    o.e2 = in_plane(s->depth_dir, o.n);  // depth a along e2, half length c along e1
    o.e1 = cross(o.e2, o.n);
    o.a = s->a;
    o.c = s->c;
  } else if (const auto* q = std::get_if<QuarterEllipticalCrack>(&spec.shape)) {
    o.origin = q->center;
    o.n = geometry::normalized(q->normal);
    o.e1 = in_plane(q->axis_c, o.n);
    o.e2 = cross(o.n, o.e1);
    o.a = q->a;
    o.c = q->c;
  } else {
    const auto& t = std::get<ThroughCrack>(spec.shape);
    o.origin = t.start;
    o.n = geometry::normalized(t.normal);
    o.e1 = in_plane(t.direction, o.n);
    o.e2 = cross(o.n, o.e1);
    o.ellipse = false;
    o.length = t.length;
  }
  return o;
}

// ---- The body's section by the crack plane ----------------------------------------------

struct Crossing {  // where the plane crosses body edge (u, v), u < v
  Index u = NO_INDEX, v = NO_INDEX;
  double t = 0.0;  // along u -> v
  Vec3 p;
};
struct Loop {
  std::vector<Crossing> at;
  std::vector<Index> tri;  // tri[i]: the body triangle between at[i] and at[i + 1]
};

// The closed loops where the plane cuts the body's triangles. A point on the plane counts
// as above it (a symbolic shift), so every loop runs through edge crossings.
std::vector<Loop> section(const SurfaceMesh& body, const Outline& o) {
  std::vector<double> h(body.points.size());
  for (std::size_t v = 0; v < h.size(); ++v) h[v] = o.height(body.points[v]);
  auto above = [&](Index v) { return h[v] >= 0.0; };
  std::unordered_map<std::uint64_t, std::vector<Index>> edge_tris;
  std::vector<std::array<std::uint64_t, 2>> cut_edges(body.triangles.size(), {0, 0});
  std::vector<char> cut(body.triangles.size(), 0);
  for (Index t = 0; t < body.nb_triangles(); ++t) {
    const Triangle& f = body.triangles[t];
    int k = 0;
    for (int i = 0; i < 3; ++i) {
      const Index a = f[i], b = f[(i + 1) % 3];
      if (above(a) == above(b)) continue;
      cut_edges[t][k++] = edge_key(a, b);
      edge_tris[edge_key(a, b)].push_back(t);
    }
    cut[t] = k == 2;
  }
  auto crossing = [&](std::uint64_t key) {
    Crossing c;
    c.u = static_cast<Index>(key >> 32);
    c.v = static_cast<Index>(key & 0xffffffffu);
    c.t = h[c.u] / (h[c.u] - h[c.v]);
    const Vec3 pu = body.points[c.u], pv = body.points[c.v];
    if (o.chart) {
      // Over a curved surface the height is not linear along the edge: bisect its sign.
      double lo = 0.0, hi = 1.0;
      const bool u_above = above(c.u);
      for (int k = 0; k < 60 && hi - lo > 1e-15; ++k) {
        const double mid = 0.5 * (lo + hi);
        ((o.height(pu + mid * (pv - pu)) >= 0.0) == u_above ? lo : hi) = mid;
      }
      c.t = 0.5 * (lo + hi);
    }
    c.p = pu + c.t * (pv - pu);
    // On a plane, exactly in it as far as rounding allows (to the bit for a plane normal to
    // an axis): the edge's interpolation leaves it 1e-16 off, and the mouth's points with it.
    if (!o.chart) c.p = c.p - o.height(c.p) * o.n;
    return c;
  };
  std::vector<Loop> loops;
  std::vector<char> done(body.triangles.size(), 0);
  for (Index t0 = 0; t0 < body.nb_triangles(); ++t0) {
    if (!cut[t0] || done[t0]) continue;
    Loop loop;
    Index t = t0;
    std::uint64_t e = cut_edges[t0][0];
    while (!done[t]) {
      done[t] = 1;
      loop.at.push_back(crossing(e));
      loop.tri.push_back(t);
      const std::uint64_t next = cut_edges[t][0] == e ? cut_edges[t][1] : cut_edges[t][0];
      const auto& tris = edge_tris[next];
      if (tris.size() > 2)
        throw Error(ErrorCode::InvalidArgument,
                    "the crack plane cuts an edge that solids of the assembly share, at (" + vec_text(crossing(next).p) +
                        "): surface-breaking cracks are only placed where the plane meets no other solid yet");
      if (tris.size() != 2)
        throw Error(ErrorCode::InvalidMesh, "the body's surface is not closed where the crack plane cuts it");
      t = tris[0] == t ? tris[1] : tris[0];
      e = next;
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

// Even-odd test of a plane point against the section loops.
bool inside_section(const std::vector<Loop>& loops, const Outline& o, double px, double py) {
  bool in = false;
  for (const Loop& l : loops)
    for (std::size_t i = 0; i < l.at.size(); ++i) {
      const Vec3& p = l.at[i].p;
      const Vec3& q = l.at[(i + 1) % l.at.size()].p;
      const double x0 = o.x(p), y0 = o.y(p), x1 = o.x(q), y1 = o.y(q);
      if ((y0 > py) != (y1 > py) && px < x0 + (py - y0) * (x1 - x0) / (y1 - y0)) in = !in;
    }
  return in;
}

// Where a section segment crosses the outline's border.
struct OutlineHit {
  std::size_t loop = 0, seg = 0;
  double s = 0.0;  // along the segment
  bool entering = false;
  Vec3 p;
  std::size_t border = 0;  // a surface's outline: the border edge crossed, and where
  double border_t = 0.0;
};

std::vector<OutlineHit> outline_hits(const std::vector<Loop>& loops, const Outline& o) {
  std::vector<OutlineHit> hits;
  for (std::size_t l = 0; l < loops.size(); ++l) {
    const Loop& loop = loops[l];
    for (std::size_t i = 0; i < loop.at.size(); ++i) {
      const Vec3& P = loop.at[i].p;
      const Vec3& Q = loop.at[(i + 1) % loop.at.size()].p;
      const double x0 = o.x(P), y0 = o.y(P), dx = o.x(Q) - x0, dy = o.y(Q) - y0;
      const bool in0 = o.f(x0, y0) < 0.0, in1 = o.f(x0 + dx, y0 + dy) < 0.0;
      std::vector<std::pair<double, bool>> roots;  // (s, entering)
      if (o.chart) {
        for (const SurfaceChart::BorderCrossing& b : o.chart->border_crossings(x0, y0, x0 + dx, y0 + dy))
          roots.push_back({b.s, b.entering});
      } else if (o.ellipse) {
        const double A = (dx / o.c) * (dx / o.c) + (dy / o.a) * (dy / o.a);
        const double B = 2.0 * (x0 * dx / (o.c * o.c) + y0 * dy / (o.a * o.a));
        const double C = o.f(x0, y0);
        const double disc = B * B - 4.0 * A * C;
        if (A > 0.0 && disc > 0.0) {
          const double r = std::sqrt(disc);
          for (double s : {(-B - r) / (2.0 * A), (-B + r) / (2.0 * A)})
            if (s > 0.0 && s < 1.0) roots.push_back({s, 2.0 * A * s + B < 0.0});
        }
      } else if (dx != 0.0) {
        const double s = (o.length - x0) / dx;
        if (s > 0.0 && s < 1.0) roots.push_back({s, dx < 0.0});
      }
      // Rounding at the segment's ends: keep the count of crossings consistent with the
      // inside flags of its ends.
      if ((roots.size() % 2 == 1) != (in0 != in1)) {
        if (roots.empty())
          roots.push_back({std::fabs(o.f(x0, y0)) < std::fabs(o.f(x0 + dx, y0 + dy)) ? 0.0 : 1.0, in1});
        else
          roots.erase(roots.begin() + (std::min(roots.front().first, 1.0 - roots.front().first) <
                                               std::min(roots.back().first, 1.0 - roots.back().first)
                                           ? 0
                                           : static_cast<std::ptrdiff_t>(roots.size() - 1)));
      }
      for (const auto& [s, entering] : roots) {
        OutlineHit hit{l, i, s, entering, P + s * (Q - P)};
        if (o.chart) std::tie(hit.border, hit.border_t) = o.chart->nearest_border(x0 + s * dx, y0 + s * dy);
        hits.push_back(hit);
      }
    }
  }
  return hits;
}

// ---- Sizes ------------------------------------------------------------------------------

// The size wanted at a point: growing from each front's size with the distance to its
// sample points, up to `far`.
struct FrontSizes {
  struct Front {
    std::vector<Vec3> points;
    double size;
  };
  std::vector<Front> fronts;
  double growth = 0.3;

  double at(const Vec3& p, double far) const {
    double h = far;
    for (const Front& f : fronts) {
      double d2 = HUGE_VAL;
      for (const Vec3& q : f.points) d2 = std::min(d2, geometry::squared_norm(p - q));
      h = std::min(h, f.size + growth * std::sqrt(d2));
    }
    return h;
  }
};

// ---- Body edits ---------------------------------------------------------------------------

// Replaces every triangle holding edge (a, b) by the fan through the points `mid` (ordered
// from a to b, on the segment).
void split_edge(SurfaceMesh& body, Index a, Index b, const std::vector<Index>& mid) {
  const std::size_t n = body.triangles.size();
  for (std::size_t t = 0; t < n; ++t) {
    const Triangle f = body.triangles[t];
    for (int i = 0; i < 3; ++i) {
      const Index p = f[i], q = f[(i + 1) % 3], r = f[(i + 2) % 3];
      if (edge_key(p, q) != edge_key(a, b)) continue;
      std::vector<Index> chain{p};
      if (p == a)
        chain.insert(chain.end(), mid.begin(), mid.end());
      else
        chain.insert(chain.end(), mid.rbegin(), mid.rend());
      chain.push_back(q);
      for (std::size_t k = 0; k + 1 < chain.size(); ++k) {
        const Triangle g{chain[k], chain[k + 1], r};
        if (k == 0) {
          body.triangles[t] = g;
        } else {
          body.triangles.push_back(g);
          body.patch.push_back(body.patch[t]);
        }
      }
      break;
    }
  }
}

constexpr double FLAT_COS = 0.985;  // two triangles of one face count as flat together within ~10 degrees

// Flips edges between flat neighbouring triangles of one face near `points` while that raises
// their smaller minimum angle: a border edge split for a neighbouring face's
// re-triangulation leaves a thin fan behind. Edges joining two `keep` points (mouths) stay.
void flip_around(SurfaceMesh& body, const std::set<Index>& points, const std::set<Index>& keep) {
  const auto& P = body.points;
  for (int pass = 0; pass < 20; ++pass) {
    std::unordered_map<std::uint64_t, std::vector<Index>> edge_tris;
    for (Index t = 0; t < body.nb_triangles(); ++t)
      for (int i = 0; i < 3; ++i)
        edge_tris[edge_key(body.triangles[t][i], body.triangles[t][(i + 1) % 3])].push_back(t);
    std::vector<char> dirty(body.triangles.size(), 0);
    bool changed = false;
    for (Index t = 0; t < body.nb_triangles(); ++t) {
      const Triangle f = body.triangles[t];
      if (dirty[t] || !(points.count(f[0]) || points.count(f[1]) || points.count(f[2]))) continue;
      for (int i = 0; i < 3 && !dirty[t]; ++i) {
        const Index a = f[i], b = f[(i + 1) % 3], c = f[(i + 2) % 3];
        if (keep.count(a) && keep.count(b)) continue;
        const auto& tris = edge_tris[edge_key(a, b)];
        if (tris.size() != 2) continue;
        const Index u = tris[0] == t ? tris[1] : tris[0];
        if (dirty[u] || body.patch[u] != body.patch[t]) continue;
        Index d = NO_INDEX;
        for (Index v : body.triangles[u])
          if (v != a && v != b) d = v;
        const Vec3 n1 = geometry::normalized(cross(P[b] - P[a], P[c] - P[a]));
        const Vec3 n2 = geometry::normalized(cross(P[a] - P[b], P[d] - P[b]));
        if (dot(n1, n2) < FLAT_COS) continue;  // not flat together
        const Vec3 m1 = cross(P[a] - P[c], P[d] - P[c]), m2 = cross(P[b] - P[d], P[c] - P[d]);
        if (!(dot(m1, n1) > 0 && dot(m2, n1) > 0)) continue;  // not convex
        const double before = std::min(geometry::triangle_min_angle(P[a], P[b], P[c]), geometry::triangle_min_angle(P[b], P[a], P[d]));
        const double after = std::min(geometry::triangle_min_angle(P[c], P[a], P[d]), geometry::triangle_min_angle(P[d], P[b], P[c]));
        if (!(after > before + 1e-9)) continue;
        body.triangles[t] = {c, a, d};
        body.triangles[u] = {d, b, c};
        dirty[t] = dirty[u] = 1;
        changed = true;
      }
    }
    if (!changed) break;
  }
}

// The same on a crack surface.
void split_crack_edge(BrokenCrack& c, Index a, Index b, const std::vector<Index>& mid) {
  SurfaceMesh m;
  m.triangles = std::move(c.triangles);
  m.patch.assign(m.triangles.size(), 0);
  split_edge(m, a, b, mid);
  c.triangles = std::move(m.triangles);
}

// A mouth edge of an earlier crack: body points (a, b) are its points (ca, cb).
struct MouthEdge {
  std::size_t crack;
  Index ca, cb;
};

// One constraint of a face's re-triangulation. An end is a body point (>= 0) or the crack
// point k of the current crack, encoded as -(k + 2).
struct Constraint {
  Index a, b;
  enum Kind { Border, OldMouth, NewMouth } kind;
};

struct PatchSplit {  // refinement points a face's re-triangulation put on a constraint
  Constraint constraint;
  std::vector<Index> points;  // new body points, ordered from a to b
};

class MouthCutter {
 public:
  MouthCutter(SurfaceMesh& body, const CrackMeshParams& params, const surface::CadModel* cad)
      : body_(body), params_(params), cad_(cad) {
    if (body_.patch.empty()) body_.patch.assign(body_.triangles.size(), 0);
    sizes_.growth = params.growth;
  }

  BrokenCrack cut(const CrackSpec& spec);
  std::vector<BrokenCrack>& cracks() { return cracks_; }
  void compact();

 private:
  std::string name(const CrackSpec& spec) const { return "crack " + spec.name; }
  std::set<Index> patches_around(Index v) const;
  double patch_far(Index patch) const;
  std::vector<PatchSplit> retriangulate(Index patch, const std::vector<Constraint>& mouth,
                                        const std::vector<Vec3>& focus, const std::vector<Vec3>& crack_points,
                                        std::vector<Index>& crack_body, const CrackSpec& spec, const Outline& o);

  SurfaceMesh& body_;
  const CrackMeshParams& params_;
  const surface::CadModel* cad_;
  FrontSizes sizes_;
  std::vector<BrokenCrack> cracks_;
  std::unordered_map<std::uint64_t, MouthEdge> old_mouth_;  // by body edge key
  std::set<Index> split_points_;                            // put on face borders by re-triangulation
};

std::set<Index> MouthCutter::patches_around(Index v) const {
  std::set<Index> out;
  for (std::size_t t = 0; t < body_.triangles.size(); ++t)
    for (Index w : body_.triangles[t])
      if (w == v) out.insert(body_.patch[t]);
  return out;
}

double MouthCutter::patch_far(Index patch) const {
  std::vector<double> lengths;
  for (std::size_t t = 0; t < body_.triangles.size(); ++t)
    if (body_.patch[t] == patch)
      for (int i = 0; i < 3; ++i)
        lengths.push_back(
            geometry::distance(body_.points[body_.triangles[t][i]], body_.points[body_.triangles[t][(i + 1) % 3]]));
  if (lengths.empty()) return params_.far_size;
  std::nth_element(lengths.begin(), lengths.begin() + lengths.size() / 2, lengths.end());
  // Refinement bounds the longest edge of a triangle, which is about 1.4 times the mean
  // edge length that remeshing gave the face.
  return std::min(params_.far_size, lengths[lengths.size() / 2]) * 1.4;
}

std::vector<PatchSplit> MouthCutter::retriangulate(Index patch, const std::vector<Constraint>& mouth,
                                                   const std::vector<Vec3>& focus,
                                                   const std::vector<Vec3>& crack_points,
                                                   std::vector<Index>& crack_body, const CrackSpec& spec,
                                                   const Outline& o) {
  const std::string face = "the face \"" + geometry::patch_name(body_.patch_names, patch, "face") + "\"";
  const double far = patch_far(patch);
  auto position = [&](Index id) { return id >= 0 ? body_.points[id] : crack_points[-id - 2]; };
  // The face's borders first get the points the graded sizes ask for (refinement never
  // splits a border: that would leave thin fans in the face beyond it).
  {
    std::map<std::uint64_t, std::pair<int, std::pair<Index, Index>>> uses;
    for (Index t = 0; t < body_.nb_triangles(); ++t)
      if (body_.patch[t] == patch)
        for (int i = 0; i < 3; ++i) {
          const Index a = body_.triangles[t][i], b = body_.triangles[t][(i + 1) % 3];
          auto& u = uses[edge_key(a, b)];
          ++u.first;
          u.second = {a, b};
        }
    for (const auto& [key, use] : uses) {
      if (use.first != 1) continue;
      const auto [a, b] = use.second;
      const Vec3 pa = body_.points[a], pb = body_.points[b];
      const double len = geometry::distance(pa, pb), h = sizes_.at(0.5 * (pa + pb), far);
      if (!(len > 1.5 * h)) continue;
      const int n = static_cast<int>(std::ceil(len / h));
      std::vector<Index> mid;
      for (int k = 1; k < n; ++k) {
        mid.push_back(body_.nb_points());
        body_.points.push_back(pa + (static_cast<double>(k) / n) * (pb - pa));
      }
      split_edge(body_, a, b, mid);
      split_points_.insert(mid.begin(), mid.end());
    }
  }
  std::vector<Index> patch_tris;
  Vec3 normal{0, 0, 0};
  for (Index t = 0; t < body_.nb_triangles(); ++t)
    if (body_.patch[t] == patch) {
      patch_tris.push_back(t);
      const Triangle& f = body_.triangles[t];
      normal += cross(body_.points[f[1]] - body_.points[f[0]], body_.points[f[2]] - body_.points[f[0]]);
    }
  normal = geometry::normalized(normal);
  const Vec3 origin = body_.points[body_.triangles[patch_tris.front()][0]];
  geometry::Box3 box;
  for (Index t : patch_tris)
    for (Index v : body_.triangles[t]) box.extend(body_.points[v]);
  bool planar = true;
  for (Index t : patch_tris)
    for (Index v : body_.triangles[t])
      planar &= std::fabs(dot(body_.points[v] - origin, normal)) <= 1e-6 * box.diagonal();
  auto mouth_distance = [&](const Vec3& p) {
    double d2 = HUGE_VAL;
    for (const Constraint& c : mouth) {
      const Vec3 a = position(c.a), b = position(c.b);
      const double len2 = geometry::squared_norm(b - a);
      const double s = len2 > 0 ? std::clamp(dot(p - a, b - a) / len2, 0.0, 1.0) : 0.0;
      d2 = std::min(d2, geometry::squared_norm(p - (a + s * (b - a))));
    }
    for (const Vec3& q : focus) d2 = std::min(d2, geometry::squared_norm(p - q));
    return std::sqrt(d2);
  };

  // The triangles to replace and the chart they are meshed in: a planar face whole, in its
  // plane; the reach of the mouth in a curved face, in its (scaled) parameters.
  std::vector<Index> tris;
  std::function<Point2(Index)> to2;
  std::function<Vec3(const Point2&)> to3;
  std::optional<surface::FaceMap> map;
  std::unordered_map<Index, surface::FaceMap::UV> uv_of;
  surface::FaceMap::UV uv0{0, 0}, scale{1, 1};
  double flip = 1.0;
  const Vec3 pu = geometry::any_normal_to(normal), pw = cross(normal, pu);
  Vec3 mouth_normal = normal;  // of the faces along the mouth
  if (planar) {
    tris = patch_tris;
    to2 = [&](Index id) {
      const Vec3 p = position(id);
      return Point2(dot(p - origin, pu), dot(p - origin, pw));
    };
    to3 = [&](const Point2& p) { return origin + p.x() * pu + p.y() * pw; };
  } else {
    if (!cad_ || patch < 1 || patch > cad_->info().faces)
      throw Error(ErrorCode::UnsupportedFormat,
                  name(spec) + ": its mouth crosses " + face +
                      ", which is curved; cutting a mouth into a curved face needs the CAD model (a CAD file or a "
                      "primitive)");
    map = surface::face_map(*cad_, patch);
    const Vec3 ref = mouth.empty() ? focus[focus.size() / 2]
                                   : 0.5 * (position(mouth[mouth.size() / 2].a) + position(mouth[mouth.size() / 2].b));
    uv0 = map->uv(ref);
    scale = map->scale(uv0);
    const surface::FaceMap::UV period = map->period();
    const double reach = 2.0 * far + far / params_.growth;
    std::unordered_map<std::uint64_t, std::vector<Index>> edge_tris;
    for (Index t : patch_tris)
      for (int i = 0; i < 3; ++i)
        edge_tris[edge_key(body_.triangles[t][i], body_.triangles[t][(i + 1) % 3])].push_back(t);
    auto centroid = [&](Index t) {
      const Triangle& f = body_.triangles[t];
      return (body_.points[f[0]] + body_.points[f[1]] + body_.points[f[2]]) / 3.0;
    };
    Index start = patch_tris.front();
    for (Index t : patch_tris)
      if (geometry::squared_norm(centroid(t) - ref) < geometry::squared_norm(centroid(start) - ref)) start = t;
    // Walk out from the mouth; parameters continue from a neighbour's, so no seam is jumped.
    std::set<Index> in;
    std::vector<Index> queue{start};
    std::set<Index> queued{start};
    while (!queue.empty()) {
      const Index t = queue.back();
      queue.pop_back();
      const Triangle& f = body_.triangles[t];
      if (mouth_distance(centroid(t)) > reach) continue;
      const surface::FaceMap::UV* hint = &uv0;
      for (Index v : f)
        if (uv_of.count(v)) hint = &uv_of[v];
      bool near_seam = false;
      std::array<surface::FaceMap::UV, 3> uvs;
      for (int i = 0; i < 3; ++i) {
        uvs[i] = uv_of.count(f[i]) ? uv_of[f[i]] : map->uv(body_.points[f[i]], hint);
        for (int k = 0; k < 2; ++k) near_seam |= period[k] > 0 && std::fabs(uvs[i][k] - uv0[k]) > 0.4 * period[k];
      }
      if (near_seam) continue;
      for (int i = 0; i < 3; ++i) uv_of.emplace(f[i], uvs[i]);
      in.insert(t);
      for (int i = 0; i < 3; ++i)
        for (Index n : edge_tris[edge_key(f[i], f[(i + 1) % 3])])
          if (queued.insert(n).second) queue.push_back(n);
    }
    tris.assign(in.begin(), in.end());
    // The chart keeps the outward winding counter-clockwise.
    auto chart_area = [&](Index t) {
      const Triangle& f = body_.triangles[t];
      const auto &a = uv_of[f[0]], &b = uv_of[f[1]], &c = uv_of[f[2]];
      return scale[0] * scale[1] * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
    };
    double total = 0.0;
    for (Index t : tris) total += chart_area(t);
    flip = total < 0 ? -1.0 : 1.0;
    for (Index t : tris)
      if (!(flip * chart_area(t) > 0))
        throw Error(
            ErrorCode::MeshingFailed,
            name(spec) + ": " + face + " folds in its parameters near the mouth; the mouth cannot be cut there");
    to2 = [&](Index id) {
      const auto it = id >= 0 ? uv_of.find(id) : uv_of.end();
      const surface::FaceMap::UV uv = it != uv_of.end() ? it->second : map->uv(position(id), &uv0);
      return Point2(uv[0] * scale[0], flip * uv[1] * scale[1]);
    };
    to3 = [&](const Point2& p) { return map->point({p.x() / scale[0], flip * p.y() / scale[1]}); };
    mouth_normal = Vec3{0, 0, 0};
    for (Index t : tris)
      if (mouth_distance(centroid(t)) < far) {
        const Triangle& f = body_.triangles[t];
        mouth_normal += cross(body_.points[f[1]] - body_.points[f[0]], body_.points[f[2]] - body_.points[f[0]]);
      }
    mouth_normal = geometry::normalized(mouth_normal);
  }
  Vec3 crack_normal = o.n;
  if (o.chart && !mouth.empty()) {
    crack_normal = Vec3{0, 0, 0};
    for (const Constraint& c : mouth) crack_normal += o.normal_at(0.5 * (position(c.a) + position(c.b)));
    crack_normal = geometry::normalized(crack_normal);
  }
  if (!mouth.empty() && std::fabs(dot(mouth_normal, crack_normal)) > std::cos(15.0 * M_PI / 180.0))
    throw Error(ErrorCode::InvalidArgument,
                name(spec) + ": its plane meets " + face + " at a grazing angle (less than 15 degrees)");

  // Constraints: the face's borders, mouths of earlier cracks inside it, the new mouth.
  std::map<std::uint64_t, int> uses;
  std::map<std::uint64_t, std::pair<Index, Index>> directed;
  for (Index t : tris)
    for (int i = 0; i < 3; ++i) {
      const Index a = body_.triangles[t][i], b = body_.triangles[t][(i + 1) % 3];
      ++uses[edge_key(a, b)];
      directed[edge_key(a, b)] = {a, b};
    }
  std::vector<Constraint> constraints;
  std::vector<Point2> seeds;
  for (const auto& [key, n] : uses) {
    const auto [a, b] = directed[key];
    if (n == 1) {
      constraints.push_back({a, b, Constraint::Border});
      const Point2 pa = to2(a), pb = to2(b);
      const double dx = pb.x() - pa.x(), dy = pb.y() - pa.y();
      seeds.emplace_back(0.5 * (pa.x() + pb.x()) + 1e-4 * dy, 0.5 * (pa.y() + pb.y()) - 1e-4 * dx);
    } else if (old_mouth_.count(key)) {
      constraints.push_back({a, b, Constraint::OldMouth});
    }
  }
  constraints.insert(constraints.end(), mouth.begin(), mouth.end());

  CDT cdt;
  std::map<Index, CDT::Vertex_handle> handle;
  auto vertex = [&](Index id) {
    auto it = handle.find(id);
    if (it != handle.end()) return it->second;
    CDT::Vertex_handle h = cdt.insert(to2(id));
    h->info().id = id;
    handle[id] = h;
    return h;
  };
  for (const Constraint& c : constraints) {
    const CDT::Vertex_handle a = vertex(c.a), b = vertex(c.b);
    if (c.kind == Constraint::Border) a->info().keep = b->info().keep = true;
    if (a != b) cdt.insert_constraint(a, b);
  }
  for (const auto& [id, h] : handle)
    if (h->info().id != id)
      throw Error(ErrorCode::MeshingFailed, name(spec) + ": two points of its mouth coincide in " + face);
  refine_keeping(cdt,
                 GradedCriteria(
                     cdt, [&](const Point2& p) { return sizes_.at(to3(p), far); }, nullptr),
                 seeds);

  // The new triangles, their points numbered.
  std::vector<Triangle> fresh;
  auto body_id = [&](CDT::Vertex_handle h) {
    Index& id = h->info().id;
    if (id >= 0) return id;
    if (id <= -2) {
      Index& slot = crack_body[-id - 2];
      if (slot == NO_INDEX) {
        slot = body_.nb_points();
        body_.points.push_back(crack_points[-id - 2]);
      }
      handle.erase(id);
      id = slot;
      handle[id] = h;
      return id;
    }
    id = body_.nb_points();
    body_.points.push_back(to3(h->point()));
    return id;
  };
  std::vector<CDT::Vertex_handle> added;  // refinement points on constraints
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    Triangle g;
    for (int i = 0; i < 3; ++i) {
      const bool fresh_point = f->vertex(i)->info().id == NO_INDEX;
      g[i] = body_id(f->vertex(i));
      if (fresh_point && cdt.are_there_incident_constraints(f->vertex(i))) added.push_back(f->vertex(i));
    }
    fresh.push_back(g);
  }
  // Which constraint each refinement point on one lies on.
  std::map<std::size_t, std::vector<std::pair<double, Index>>> on;
  for (CDT::Vertex_handle h : added) {
    const Vec3 p = body_.points[h->info().id];
    std::size_t best = 0;
    double best_d = HUGE_VAL, best_s = 0.0;
    for (std::size_t k = 0; k < constraints.size(); ++k) {
      const Vec3 a = position(constraints[k].a), b = position(constraints[k].b);
      const double len2 = geometry::squared_norm(b - a);
      const double s = len2 > 0 ? std::clamp(dot(p - a, b - a) / len2, 0.0, 1.0) : 0.0;
      const double d = geometry::squared_norm(p - (a + s * (b - a)));
      if (d < best_d) {
        best_d = d;
        best = k;
        best_s = s;
      }
    }
    on[best].push_back({best_s, h->info().id});
  }
  // Replace the face's triangles.
  std::vector<char> old(body_.triangles.size(), 0);
  for (Index t : tris) old[t] = 1;
  geometry::erase_triangles(body_, old);
  std::vector<PatchSplit> splits;
  for (auto& [k, points] : on) {
    std::sort(points.begin(), points.end());
    PatchSplit s{constraints[k], {}};
    for (const auto& [sp, id] : points) s.points.push_back(id);
    // Resolve crack-point ends that now have body ids.
    for (Index* end : {&s.constraint.a, &s.constraint.b})
      if (*end <= -2 && crack_body[-*end - 2] != NO_INDEX) *end = crack_body[-*end - 2];
    if (s.constraint.kind == Constraint::Border) {
      split_edge(body_, s.constraint.a, s.constraint.b, s.points);
      split_points_.insert(s.points.begin(), s.points.end());
    }
    splits.push_back(std::move(s));
  }
  for (const Triangle& g : fresh) {
    body_.triangles.push_back(g);
    body_.patch.push_back(patch);
  }
  return splits;
}

BrokenCrack MouthCutter::cut(const CrackSpec& spec) {
  std::shared_ptr<const SurfaceChart> chart;
  if (const auto* file = std::get_if<SurfaceCrack>(&spec.shape))
    chart = std::make_shared<const SurfaceChart>(read_crack_surface(spec.name, file->file), name(spec));
  const Outline o = chart ? outline_of(*chart) : outline_of(spec);
  const double hf = spec.front_size;
  if (chart && hf > 0.1 * chart->extent())
    throw Error(ErrorCode::InvalidArgument, name(spec) + ": front_size " + std::to_string(hf) +
                                                " is too large for a crack surface of extent " +
                                                std::to_string(chart->extent()) + " (at most a tenth of it)");
  if (o.ellipse && hf > 0.5 * std::min(o.a, o.c))
    throw Error(ErrorCode::InvalidArgument, name(spec) + ": front_size " + std::to_string(hf) +
                                                " is too large for a crack of smaller semi-axis " +
                                                std::to_string(std::min(o.a, o.c)) + " (at most half of it)");
  const std::vector<Loop> loops = section(body_, o);
  const std::vector<OutlineHit> hits = outline_hits(loops, o);
  for (std::size_t l = 0; l < loops.size(); ++l) {
    bool hit = false;
    for (const OutlineHit& h : hits) hit |= h.loop == l;
    const Vec3& p = loops[l].at.front().p;
    if (!hit && o.f(o.x(p), o.y(p)) < 0.0)
      throw Error(ErrorCode::InvalidArgument,
                  name(spec) +
                      ": its outline holds a whole loop of the body's section (it would cut the body apart "
                      "or enclose a hole); make it smaller or move it");
  }
  if (hits.size() != 2) {
    const bool centre_inside = inside_section(loops, o, 0.0, 0.0);
    throw Error(ErrorCode::InvalidArgument,
                name(spec) + ": its front meets the body's surface at " + std::to_string(hits.size()) +
                    " points, not 2" +
                    (hits.empty() ? (centre_inside ? " (it lies inside the body: an embedded crack is a penny or an "
                                                     "ellipse; a surface-breaking one has its centre on the surface)"
                                                   : " (it lies outside the body)")
                                  : std::string(" (check its centre and axes)")));
  }
  if (hits[0].loop != hits[1].loop || hits[0].entering == hits[1].entering)
    throw Error(ErrorCode::InvalidArgument,
                name(spec) + ": its outline crosses two separate parts of the body's surface");
  const OutlineHit& A = hits[0].entering ? hits[0] : hits[1];
  const OutlineHit& B = hits[0].entering ? hits[1] : hits[0];
  const Loop& loop = loops[A.loop];
  const std::size_t n = loop.at.size();

  // The front, from B to A along the outline's border through the body.
  std::vector<Vec3> front;
  if (o.ellipse) {
    const double tb = std::atan2(o.y(B.p) / o.a, o.x(B.p) / o.c), ta = std::atan2(o.y(A.p) / o.a, o.x(A.p) / o.c);
    double sweep = std::fmod(ta - tb + 4.0 * M_PI, 2.0 * M_PI);
    auto mid_inside = [&](double d) {
      const double t = tb + 0.5 * d;
      return inside_section(loops, o, o.c * std::cos(t), o.a * std::sin(t));
    };
    if (!mid_inside(sweep)) sweep -= 2.0 * M_PI;
    if (!mid_inside(sweep))
      throw Error(ErrorCode::InvalidArgument, name(spec) + ": neither arc of its outline runs through the body");
    constexpr int FINE = 4096;
    std::vector<double> arc(FINE + 1, 0.0);
    auto point = [&](int i) {
      const double t = tb + sweep * i / FINE;
      return std::pair<double, double>(o.c * std::cos(t), o.a * std::sin(t));
    };
    for (int i = 1; i <= FINE; ++i) {
      const auto [x0, y0] = point(i - 1);
      const auto [x1, y1] = point(i);
      arc[i] = arc[i - 1] + std::hypot(x1 - x0, y1 - y0);
    }
    const int m = std::max(2, static_cast<int>(std::ceil(arc[FINE] / hf)));
    front.push_back(B.p);
    int j = 0;
    for (int k = 1; k < m; ++k) {
      const double s = arc[FINE] * k / m;
      while (j < FINE && arc[j + 1] < s) ++j;
      const double fr = arc[j + 1] > arc[j] ? (s - arc[j]) / (arc[j + 1] - arc[j]) : 0.0;
      const double t = tb + sweep * (j + fr) / FINE;
      front.push_back(o.at(o.c * std::cos(t), o.a * std::sin(t)));
    }
    front.push_back(A.p);
  } else if (o.chart) {
    // Along the surface's border from B to A, one way round or the other: the way whose
    // middle lies in the body.
    const std::vector<Vec3>& border = o.chart->border();
    const std::size_t nb = border.size();
    auto path = [&](bool forward) {
      std::vector<Vec3> out{B.p};
      if (forward) {
        if (!(A.border == B.border && A.border_t > B.border_t))
          for (std::size_t k = (B.border + 1) % nb;; k = (k + 1) % nb) {
            out.push_back(border[k]);
            if (k == A.border) break;
          }
      } else if (!(A.border == B.border && A.border_t < B.border_t)) {
        for (std::size_t k = B.border;; k = (k + nb - 1) % nb) {
          out.push_back(border[k]);
          if (k == (A.border + 1) % nb) break;
        }
      }
      out.push_back(A.p);
      return out;
    };
    auto middle = [](const std::vector<Vec3>& line) {
      double total = 0.0;
      for (std::size_t k = 0; k + 1 < line.size(); ++k) total += geometry::distance(line[k], line[k + 1]);
      double run = 0.0;
      for (std::size_t k = 0; k + 1 < line.size(); ++k) {
        const double d = geometry::distance(line[k], line[k + 1]);
        if (run + d >= 0.5 * total && d > 0.0) return line[k] + ((0.5 * total - run) / d) * (line[k + 1] - line[k]);
        run += d;
      }
      return line.front();
    };
    std::vector<Vec3> line = path(true);
    if (!inside_section(loops, o, o.x(middle(line)), o.y(middle(line)))) line = path(false);
    if (!inside_section(loops, o, o.x(middle(line)), o.y(middle(line))))
      throw Error(ErrorCode::InvalidArgument, name(spec) + ": neither way along its border runs through the body");
    double length = 0.0;
    for (std::size_t k = 0; k + 1 < line.size(); ++k) length += geometry::distance(line[k], line[k + 1]);
    front = split_evenly(line, std::max(2, static_cast<int>(std::ceil(length / hf))));
  } else {
    const Vec3 mid = 0.5 * (A.p + B.p);
    if (!inside_section(loops, o, o.x(mid), o.y(mid)))
      throw Error(ErrorCode::InvalidArgument, name(spec) + ": its front does not run through the body");
    const int m = std::max(2, static_cast<int>(std::ceil(geometry::distance(A.p, B.p) / hf)));
    for (int k = 0; k <= m; ++k) front.push_back(k == m ? A.p : B.p + (static_cast<double>(k) / m) * (A.p - B.p));
  }
  sizes_.fronts.push_back({front, hf});

  // The mouth: the section from A to B, through the edge crossings between them; a run
  // per face, broken where the section crosses a face border.
  struct Node {
    Vec3 p;
    Index body = NO_INDEX;   // border crossings (and later the whole mouth)
    Index patch = NO_INDEX;  // of the piece from this node to the next
  };
  std::vector<Node> nodes;
  nodes.push_back({A.p, NO_INDEX, body_.patch[loop.tri[A.seg]]});
  {
    std::size_t k = (A.seg + 1) % n;
    const bool same_segment = A.seg == B.seg && A.s < B.s;
    if (!same_segment) {
      while (true) {
        const Crossing& c = loop.at[k];
        const Index before = body_.patch[loop.tri[(k + n - 1) % n]], after = body_.patch[loop.tri[k]];
        Node node{c.p, NO_INDEX, after};
        if (before != after) {
          // A face border: the mouth passes through one of its points, moved there when it is
          // inside a CAD edge and close, or through a new point splitting the edge.
          const double len = geometry::distance(body_.points[c.u], body_.points[c.v]);
          const double near = 0.3 * sizes_.at(c.p, params_.far_size);
          Index use = NO_INDEX;
          for (const auto& [end, dist] : {std::pair{c.u, c.t * len}, std::pair{c.v, (1.0 - c.t) * len}})
            if (use == NO_INDEX && (dist <= 1e-12 * len || (dist < near && patches_around(end).size() == 2))) use = end;
          if (use != NO_INDEX) {
            body_.points[use] = c.p;
          } else {
            use = body_.nb_points();
            body_.points.push_back(c.p);
            split_edge(body_, c.u, c.v, {use});
          }
          node.body = use;
        }
        nodes.push_back(node);
        if (k == B.seg) break;
        k = (k + 1) % n;
      }
    }
  }
  nodes.push_back({B.p, NO_INDEX, NO_INDEX});
  // Merge coincident nodes (the section through a body point).
  {
    std::vector<Node> merged;
    for (const Node& nd : nodes) {
      if (!merged.empty() && geometry::distance(merged.back().p, nd.p) <= 1e-9 * hf) {
        if (nd.body != NO_INDEX) merged.back().body = nd.body;
        if (nd.patch != NO_INDEX) merged.back().patch = nd.patch;
        continue;
      }
      merged.push_back(nd);
    }
    nodes = std::move(merged);
  }
  // Samples along each run, graded from the front's size.
  struct Sample {
    Vec3 p;
    Index body = NO_INDEX;
    Index patch = NO_INDEX;  // of the segment to the next sample
  };
  std::vector<Sample> mouth;
  for (std::size_t i = 0; i + 1 < nodes.size();) {
    std::size_t j = i + 1;
    while (j + 1 < nodes.size() && nodes[j].body == NO_INDEX) ++j;
    // Run nodes[i..j], on the face of nodes[i]'s piece (interior crossings stay in it).
    std::vector<double> along{0.0};
    for (std::size_t k = i; k < j; ++k) along.push_back(along.back() + geometry::distance(nodes[k].p, nodes[k + 1].p));
    auto at = [&](double s) {
      std::size_t k = std::upper_bound(along.begin(), along.end(), s) - along.begin();
      k = std::clamp<std::size_t>(k, 1, along.size() - 1);
      const double d = along[k] - along[k - 1];
      const double f = d > 0 ? (s - along[k - 1]) / d : 0.0;
      return nodes[i + k - 1].p + f * (nodes[i + k].p - nodes[i + k - 1].p);
    };
    constexpr int FINE = 512;
    std::vector<double> integral(FINE + 1, 0.0);
    for (int k = 1; k <= FINE; ++k) {
      const double s = along.back() * (k - 0.5) / FINE;
      integral[k] = integral[k - 1] + (along.back() / FINE) / sizes_.at(at(s), params_.far_size);
    }
    // A mouth of one run gets two segments at least (its ends are both front points).
    const int m = std::max(nodes.size() == 2 ? 2 : 1, static_cast<int>(std::lround(integral[FINE])));
    mouth.push_back({nodes[i].p, nodes[i].body, nodes[i].patch});
    int q = 0;
    for (int k = 1; k < m; ++k) {
      const double target = integral[FINE] * k / m;
      while (q < FINE && integral[q + 1] < target) ++q;
      const double f = integral[q + 1] > integral[q] ? (target - integral[q]) / (integral[q + 1] - integral[q]) : 0;
      mouth.push_back({at(along.back() * (q + f) / FINE), NO_INDEX, nodes[i].patch});
    }
    i = j;
  }
  mouth.push_back({B.p, NO_INDEX, NO_INDEX});

  // The crack surface: front samples B..A, then the mouth A..B, in one constrained loop.
  std::vector<Vec3> sample_p;
  std::vector<Index> sample_body;
  std::vector<char> sample_front;
  for (const Vec3& p : front) {
    sample_p.push_back(p);
    sample_body.push_back(NO_INDEX);
    sample_front.push_back(1);
  }
  const std::size_t nf = front.size();
  for (std::size_t k = 1; k + 1 < mouth.size(); ++k) {
    sample_p.push_back(mouth[k].p);
    sample_body.push_back(mouth[k].body);
    sample_front.push_back(0);
  }
  const std::size_t ns = sample_p.size();
  auto next_sample = [&](std::size_t k) { return (k + 1) % ns; };
  // Mouth segment from sample k to the next: its face. Sample nf - 1 is A (mouth[0]).
  auto segment_patch = [&](std::size_t k) { return mouth[k - (nf - 1)].patch; };
  CDT cdt;
  // The loop of samples as constraints; front samples kept (never split) when asked.
  auto build = [&](bool keep_front) {
    cdt.clear();
    std::vector<CDT::Vertex_handle> sh(ns);
    for (std::size_t k = 0; k < ns; ++k) {
      sh[k] = cdt.insert(Point2(o.x(sample_p[k]), o.y(sample_p[k])));
      if (sh[k]->info().id != NO_INDEX)
        throw Error(ErrorCode::MeshingFailed, name(spec) + ": two points of its border coincide");
      sh[k]->info().id = static_cast<Index>(k);
      sh[k]->info().keep = keep_front && sample_front[k];
    }
    for (std::size_t k = 0; k < ns; ++k) cdt.insert_constraint(sh[k], sh[next_sample(k)]);
  };
  auto on_front = [&](CDT::Vertex_handle v) {
    const Index id = v->info().id;
    if (id != NO_INDEX) return sample_front[id] != 0;
    const double px = v->point().x(), py = v->point().y();
    for (std::size_t k = 0; k + 1 < nf; ++k) {
      const double x0 = o.x(front[k]), y0 = o.y(front[k]), x1 = o.x(front[k + 1]), y1 = o.y(front[k + 1]);
      const double cr = (x1 - x0) * (py - y0) - (y1 - y0) * (px - x0);
      const double len = std::hypot(x1 - x0, y1 - y0);
      const double s = ((px - x0) * (x1 - x0) + (py - y0) * (y1 - y0)) / (len * len);
      if (std::fabs(cr) <= 1e-9 * len * len && s > -1e-9 && s < 1 + 1e-9) return true;
    }
    return false;
  };
  const double far = std::max(hf, params_.far_size);
  auto crack_size = [&](const Point2& p) { return sizes_.at(o.at(p.x(), p.y()), far); };
  // The front's edges stay as sampled (evenly, at front_size) when the refinement can do
  // without splitting them, i.e. when no chord joins two front points; else they are split.
  const GradedCriteria::ChordFn chord_bad = [&](CDT::Vertex_handle a, CDT::Vertex_handle b) {
    return on_front(a) && on_front(b);
  };
  build(true);
  refine_keeping(cdt, GradedCriteria(cdt, crack_size, chord_bad), {});
  if (leaves_chord(cdt, chord_bad)) {
    build(false);
    CGAL::Delaunay_mesher_2<CDT, GradedCriteria> mesher(cdt, GradedCriteria(cdt, crack_size, chord_bad));
    mesher.refine_mesh();
  }

  BrokenCrack out;
  out.origin = o.origin;
  out.normal = o.n;
  out.chart = chart;
  std::map<CDT::Vertex_handle, Index> id;
  std::vector<Index> crack_body;
  std::vector<Index> original(ns, NO_INDEX);  // crack point of each sample
  auto point_id = [&](CDT::Vertex_handle v) {
    auto [it, fresh] = id.try_emplace(v, static_cast<Index>(out.points.size()));
    if (fresh) {
      const Index s = v->info().id;
      Vec3 p;
      Index b = NO_INDEX;
      if (s != NO_INDEX) {
        p = sample_p[s];
        b = sample_body[s];
        original[s] = it->second;
      } else if (o.ellipse && cdt.are_there_incident_constraints(v) && on_front(v)) {
        // A front point that refinement put on a chord goes onto the ellipse.
        const double t = std::atan2(v->point().y() / o.a, v->point().x() / o.c);
        p = o.at(o.c * std::cos(t), o.a * std::sin(t));
      } else {
        p = o.at(v->point().x(), v->point().y());
      }
      out.points.push_back(p);
      crack_body.push_back(b);
    }
    return it->second;
  };
  std::map<Index, std::vector<Index>> border_next;  // constrained neighbours
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    const Index v0 = point_id(f->vertex(0)), v1 = point_id(f->vertex(1)), v2 = point_id(f->vertex(2));
    out.triangles.push_back({v0, v1, v2});
    const Index ids[3] = {v0, v1, v2};
    for (int i = 0; i < 3; ++i)
      if (f->is_constrained(i)) {
        border_next[ids[CDT::ccw(i)]].push_back(ids[CDT::cw(i)]);
        border_next[ids[CDT::cw(i)]].push_back(ids[CDT::ccw(i)]);
      }
  }
  std::vector<char> is_front(out.points.size(), 0);
  for (const auto& [v, pid] : id) is_front[pid] = cdt.are_there_incident_constraints(v) && on_front(v);
  // Walk the border: the front from B to A, the mouth from A back to B.
  const Index cb = original[0], ca = original[nf - 1];
  auto walk = [&](Index from, Index to, bool along_front) {
    std::vector<Index> path{from};
    Index prev = NO_INDEX, v = from;
    while (v != to) {
      Index step = NO_INDEX;
      for (Index w : border_next[v])
        if (w != prev && (w == to || is_front[w] == along_front)) step = w;
      if (step == NO_INDEX || path.size() > out.points.size())
        throw Error(ErrorCode::MeshingFailed, name(spec) + ": its border is not one loop");
      prev = v;
      v = step;
      path.push_back(v);
    }
    return path;
  };
  out.front = walk(cb, ca, true);
  const std::vector<Index> mouth_path = walk(ca, cb, false);
  // The new mouth's segments, per face (the last sample passed tells the run).
  std::map<Index, std::vector<Constraint>> per_patch;
  std::vector<std::pair<Index, Index>> mouth_edges;
  {
    std::size_t last = nf - 1;  // sample index
    for (std::size_t k = 0; k + 1 < mouth_path.size(); ++k) {
      for (std::size_t s = 0; s < ns; ++s)
        if (original[s] == mouth_path[k]) last = s;
      const Index patch = segment_patch(last);
      per_patch[patch].push_back({-(mouth_path[k] + 2), -(mouth_path[k + 1] + 2), Constraint::NewMouth});
      mouth_edges.push_back({mouth_path[k], mouth_path[k + 1]});
    }
  }
  // Mouth points known as body points already (border crossings).
  std::vector<Index> body_of(out.points.size(), NO_INDEX);
  for (std::size_t v = 0; v < out.points.size(); ++v) body_of[v] = crack_body[v];
  std::set<Index> done;  // faces re-triangulated for this crack
  auto apply_splits = [&](const std::vector<PatchSplit>& splits) {
    for (const PatchSplit& s : splits) {
      if (s.constraint.kind == Constraint::Border) continue;
      // A refinement point on a mouth segment: the crack gets it too.
      const Index a = s.constraint.a, b = s.constraint.b;
      if (s.constraint.kind == Constraint::NewMouth) {
        std::vector<Index> mid;
        for (Index p : s.points) {
          mid.push_back(static_cast<Index>(out.points.size()));
          out.points.push_back(body_.points[p]);
          body_of.push_back(p);
        }
        auto crack_point = [&](Index e) {
          if (e <= -2) return -e - 2;
          for (std::size_t v = 0; v < body_of.size(); ++v)
            if (body_of[v] == e) return static_cast<Index>(v);
          return NO_INDEX;
        };
        split_crack_edge(out, crack_point(a), crack_point(b), mid);
        // The mouth edge list gains the pieces.
        const Index ca2 = crack_point(a), cb2 = crack_point(b);
        for (auto it = mouth_edges.begin(); it != mouth_edges.end(); ++it)
          if (edge_key(it->first, it->second) == edge_key(ca2, cb2)) {
            std::vector<Index> chain{ca2};
            chain.insert(chain.end(), mid.begin(), mid.end());
            chain.push_back(cb2);
            if (it->first != ca2) std::reverse(chain.begin(), chain.end());
            it = mouth_edges.erase(it);
            for (std::size_t q = 0; q + 1 < chain.size(); ++q)
              it = mouth_edges.insert(it, {chain[q], chain[q + 1]}) + 1;
            break;
          }
      } else {
        const MouthEdge& m = old_mouth_.at(edge_key(a, b));
        BrokenCrack& earlier = cracks_[m.crack];
        const bool forward = earlier.body_id[m.ca] == a;
        std::vector<Index> crack_mid;
        for (Index p : s.points) {
          crack_mid.push_back(static_cast<Index>(earlier.points.size()));
          earlier.points.push_back(body_.points[p]);
          earlier.body_id.push_back(p);
        }
        if (!forward) std::reverse(crack_mid.begin(), crack_mid.end());
        split_crack_edge(earlier, m.ca, m.cb, crack_mid);
        old_mouth_.erase(edge_key(a, b));
        std::vector<Index> chain{m.ca};
        chain.insert(chain.end(), crack_mid.begin(), crack_mid.end());
        chain.push_back(m.cb);
        for (std::size_t q = 0; q + 1 < chain.size(); ++q)
          old_mouth_[edge_key(earlier.body_id[chain[q]], earlier.body_id[chain[q + 1]])] = {m.crack, chain[q],
                                                                                            chain[q + 1]};
      }
    }
  };
  for (auto& [patch, cons] : per_patch) {
    for (Constraint& c : cons) {
      if (body_of[-c.a - 2] != NO_INDEX) c.a = body_of[-c.a - 2];
      if (body_of[-c.b - 2] != NO_INDEX) c.b = body_of[-c.b - 2];
    }
    apply_splits(retriangulate(patch, cons, {}, out.points, body_of, spec, o));
    done.insert(patch);
  }
  // Faces whose borders the re-triangulation split, graded in turn (once each).
  for (int round = 0; round < 4; ++round) {
    std::map<Index, std::vector<Vec3>> pending;
    for (Index t = 0; t < body_.nb_triangles(); ++t)
      if (!done.count(body_.patch[t]))
        for (Index v : body_.triangles[t])
          if (split_points_.count(v)) pending[body_.patch[t]].push_back(body_.points[v]);
    if (pending.empty()) break;
    for (const auto& [patch, focus] : pending) {
      apply_splits(retriangulate(patch, {}, focus, out.points, body_of, spec, o));
      done.insert(patch);
    }
  }
  out.body_id = body_of;
  // Clean up the fans that border splits left in the neighbouring faces.
  std::set<Index> keep;
  for (Index b : body_of)
    if (b != NO_INDEX) keep.insert(b);
  for (const BrokenCrack& c : cracks_)
    for (Index b : c.body_id)
      if (b != NO_INDEX) keep.insert(b);
  flip_around(body_, split_points_, keep);
  split_points_.clear();
  for (Index v : mouth_path)
    if (out.body_id[v] == NO_INDEX) throw Error(ErrorCode::MeshingFailed, name(spec) + ": a mouth point was left out");
  for (const auto& [a, b] : mouth_edges) old_mouth_[edge_key(out.body_id[a], out.body_id[b])] = {cracks_.size(), a, b};
  return out;
}

void MouthCutter::compact() {
  std::vector<Index> remap(body_.points.size(), NO_INDEX);
  std::vector<Vec3> points;
  for (Triangle& t : body_.triangles)
    for (Index& v : t) {
      if (remap[v] == NO_INDEX) {
        remap[v] = static_cast<Index>(points.size());
        points.push_back(body_.points[v]);
      }
      v = remap[v];
    }
  body_.points = std::move(points);
  for (BrokenCrack& c : cracks_)
    for (Index& b : c.body_id)
      if (b != NO_INDEX) b = remap[b];
}

}  // namespace

double BrokenCrack::height(const Vec3& p) const {
  return chart ? chart->height(p) : geometry::dot(p - origin, normal);
}

bool is_surface_breaking(const CrackShape& shape) {
  return std::holds_alternative<SemiEllipticalCrack>(shape) || std::holds_alternative<QuarterEllipticalCrack>(shape) ||
         std::holds_alternative<ThroughCrack>(shape);
}

std::vector<BrokenCrack> cut_mouths(SurfaceMesh& body, const std::vector<CrackSpec>& specs,
                                    const CrackMeshParams& params, const surface::CadModel* cad) {
  MouthCutter cutter(body, params, cad);
  for (const CrackSpec& spec : specs) {
    const std::vector<std::string> problems = check(spec);
    if (!problems.empty()) throw Error(ErrorCode::InvalidArgument, problems.front());
    BrokenCrack c = cutter.cut(spec);
    cutter.cracks().push_back(std::move(c));
  }
  cutter.compact();
  return std::move(cutter.cracks());
}

}  // namespace crackmesh::cracks::detail
