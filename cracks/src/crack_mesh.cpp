// Planar embedded crack surfaces meshed with CGAL's constrained Delaunay refinement,
// graded toward the front (see insert.h).
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "crack_frame.h"
#include "crackmesh/cracks/insert.h"
#include "crackmesh/geometry/error.h"
#include "mesh_2d.h"
#include "surface_chart.h"
#include "surface_crack.h"

namespace crackmesh::cracks {
namespace {

using mesh2d::CDT;
using mesh2d::GradedCriteria;
using mesh2d::Point2;

// Points along the ellipse (c cos t, a sin t) about `spacing` apart by arc length.
std::vector<Point2> sample_ellipse(double a, double c, double spacing) {
  constexpr int FINE = 8192;
  std::vector<double> arc(FINE + 1, 0.0);
  for (int i = 1; i <= FINE; ++i) {
    const double t0 = 2 * M_PI * (i - 1) / FINE, t1 = 2 * M_PI * i / FINE;
    arc[i] = arc[i - 1] + std::hypot(c * (std::cos(t1) - std::cos(t0)), a * (std::sin(t1) - std::sin(t0)));
  }
  const int n = std::max(8, static_cast<int>(std::ceil(arc[FINE] / spacing)));
  std::vector<Point2> out;
  int j = 0;
  for (int k = 0; k < n; ++k) {
    const double s = arc[FINE] * k / n;
    while (j < FINE && arc[j + 1] < s) ++j;
    const double f = arc[j + 1] > arc[j] ? (s - arc[j]) / (arc[j + 1] - arc[j]) : 0.0;
    const double t = 2 * M_PI * (j + f) / FINE;
    out.emplace_back(c * std::cos(t), a * std::sin(t));
  }
  return out;
}

// Meshes the polygon `ring` (counterclockwise: the front) with the graded refinement, no
// edge joining two front points other than the front's own: the front's edges stay as
// sampled when the refinement can do without splitting them (no such chord is left), else
// they are split like any constraint. `point_of(p, sample, on_front)` gives a vertex's 3D
// point (sample: its index in `ring`, NO_INDEX for a refinement point). Returns the
// triangles (patch 0) and the front, a closed loop.
CrackSurface mesh_graded_loop(const std::vector<Point2>& ring, const std::function<double(const Point2&)>& size,
                              const std::function<Vec3(const Point2&, geometry::Index, bool)>& point_of,
                              const std::string& name) {
  using geometry::Error;
  using geometry::ErrorCode;
  CDT cdt;
  for (const bool keep_front : {true, false}) {
    cdt.clear();
    std::vector<CDT::Vertex_handle> handles;
    for (std::size_t k = 0; k < ring.size(); ++k) {
      handles.push_back(cdt.insert(ring[k]));
      if (handles.back()->info().id != geometry::NO_INDEX)
        throw Error(ErrorCode::MeshingFailed, "crack " + name + ": two points of its border coincide");
      handles.back()->info().id = static_cast<geometry::Index>(k);
      handles.back()->info().keep = keep_front;
    }
    for (std::size_t k = 0; k < handles.size(); ++k)
      cdt.insert_constraint(handles[k], handles[(k + 1) % handles.size()]);
    const GradedCriteria::ChordFn any_chord = [](CDT::Vertex_handle, CDT::Vertex_handle) { return true; };
    const GradedCriteria criteria(cdt, size, any_chord);
    if (!keep_front) {
      CGAL::Delaunay_mesher_2<CDT, GradedCriteria> mesher(cdt, criteria);
      mesher.refine_mesh();
      break;
    }
    mesh2d::refine_keeping(cdt, criteria, {});
    if (!mesh2d::leaves_chord(cdt, any_chord)) break;
  }
  CrackSurface out;
  std::map<CDT::Vertex_handle, geometry::Index> id;
  auto point_id = [&](CDT::Vertex_handle v) {
    auto [it, fresh] = id.try_emplace(v, out.mesh.nb_points());
    if (fresh) out.mesh.points.push_back(point_of(v->point(), v->info().id, cdt.are_there_incident_constraints(v)));
    return it->second;
  };
  std::map<geometry::Index, geometry::Index> next;  // along the front, inside on the left
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    const geometry::Index v0 = point_id(f->vertex(0)), v1 = point_id(f->vertex(1)), v2 = point_id(f->vertex(2));
    out.mesh.triangles.push_back({v0, v1, v2});
    out.mesh.patch.push_back(0);
    const geometry::Index ids[3] = {v0, v1, v2};
    for (int i = 0; i < 3; ++i)
      if (f->is_constrained(i)) next[ids[CDT::ccw(i)]] = ids[CDT::cw(i)];
  }
  geometry::Index start = next.begin()->first, v = start;
  do {
    out.front.points.push_back(v);
    v = next.at(v);
  } while (v != start && out.front.points.size() <= next.size());
  if (out.front.points.size() != next.size())
    throw Error(ErrorCode::MeshingFailed, "crack " + name + ": its front is not one loop");
  out.front.closed = true;
  return out;
}

// The border of a crack surface resampled at `spacing`: its corners (turning by more than
// 30 degrees in the chart's plane) kept, the pieces between them split evenly by length
// into edges no longer than `spacing`.
std::vector<Vec3> sample_border(const detail::SurfaceChart& chart, double spacing) {
  const std::vector<Vec3>& b = chart.border();
  const std::size_t n = b.size();
  std::vector<std::size_t> corners;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 &p = b[(k + n - 1) % n], &q = b[k], &r = b[(k + 1) % n];
    const double ux = chart.x(q) - chart.x(p), uy = chart.y(q) - chart.y(p);
    const double vx = chart.x(r) - chart.x(q), vy = chart.y(r) - chart.y(q);
    const double turn = std::atan2(ux * vy - uy * vx, ux * vx + uy * vy);
    if (std::fabs(turn) > 30.0 * M_PI / 180.0) corners.push_back(k);
  }
  const bool smooth = corners.empty();
  if (smooth) corners.push_back(0);
  std::vector<Vec3> out;
  for (std::size_t c = 0; c < corners.size(); ++c) {
    // The piece from this corner to the next (all the way round when there is one).
    std::vector<Vec3> piece{b[corners[c]]};
    const std::size_t end = corners[(c + 1) % corners.size()];
    for (std::size_t k = (corners[c] + 1) % n;; k = (k + 1) % n) {
      piece.push_back(b[k]);
      if (k == end) break;
    }
    double length = 0.0;
    for (std::size_t k = 0; k + 1 < piece.size(); ++k) length += geometry::distance(piece[k], piece[k + 1]);
    // No edge longer than the spacing (but for rounding); the piece's end starts the next.
    const int m = std::max(smooth ? 8 : 1, static_cast<int>(std::ceil(length / spacing * (1.0 - 1e-9))));
    const std::vector<Vec3> split = detail::split_evenly(piece, m);
    out.insert(out.end(), split.begin(), split.end() - 1);
  }
  return out;
}

// A crack surface from a file meshed again over its mean plane: the border resampled at
// front_size, the inside graded from it, every point lifted back onto the surface.
CrackSurface remesh_surface(const CrackSpec& spec, const detail::SurfaceChart& chart, const CrackMeshParams& params) {
  using geometry::Error;
  using geometry::ErrorCode;
  const double hf = spec.front_size, far = std::max(hf, params.far_size);
  if (hf > 0.1 * chart.extent())
    throw Error(ErrorCode::InvalidArgument, "crack " + spec.name + ": front_size " + std::to_string(hf) +
                                                " is too large for a crack surface of extent " +
                                                std::to_string(chart.extent()) + " (at most a tenth of it)");
  const std::vector<Vec3> ring = sample_border(chart, hf);
  auto size = [&](const Point2& p) {
    const double inward = std::max(0.0, -chart.signed_distance(CGAL::to_double(p.x()), CGAL::to_double(p.y())));
    return std::min(far, hf + params.growth * inward);
  };
  std::vector<Point2> plane;
  for (const Vec3& p : ring) plane.emplace_back(chart.x(p), chart.y(p));
  return mesh_graded_loop(
      plane, size,
      [&](const Point2& p, geometry::Index sample, bool) {
        return sample != geometry::NO_INDEX ? ring[sample] : chart.at(CGAL::to_double(p.x()), CGAL::to_double(p.y()));
      },
      spec.name);
}

}  // namespace

CrackSurface mesh_crack(const CrackSpec& spec, const CrackMeshParams& params) {
  using geometry::Error;
  using geometry::ErrorCode;
  const std::vector<std::string> problems = check(spec);
  if (!problems.empty()) throw Error(ErrorCode::InvalidArgument, problems.front());
  if (!(std::isfinite(params.growth) && params.growth > 0) || !(std::isfinite(params.far_size) && params.far_size > 0))
    throw Error(ErrorCode::InvalidArgument, "crack " + spec.name + ": growth and far size must be positive");
  if (const auto* file = std::get_if<SurfaceCrack>(&spec.shape)) {
    CrackSurface given = read_crack_surface(spec.name, file->file);
    // A surface that is not a height field over its mean plane is used as given.
    std::optional<detail::SurfaceChart> chart;
    try {
      chart.emplace(given, "crack " + spec.name);
    } catch (const Error&) {
      return given;
    }
    return remesh_surface(spec, *chart, params);
  }
  const std::optional<PlanarFrame> frame = planar_frame(spec);
  if (!frame)
    throw Error(ErrorCode::UnsupportedFormat, "crack " + spec.name + ": inserting a " + type_name(spec.shape) +
                                                  " crack is not implemented yet (penny, ellipse and surface are)");
  const double a = frame->a, c = frame->c, hf = spec.front_size;
  if (hf > 0.5 * std::min(a, c))
    throw Error(ErrorCode::InvalidArgument, "crack " + spec.name + ": front_size " + std::to_string(hf) +
                                                " is too large for a crack of smaller semi-axis " +
                                                std::to_string(std::min(a, c)) + " (at most half of it)");
  const double far = std::max(hf, params.far_size);
  auto size = [&](const Point2& p) {
    const double x = CGAL::to_double(p.x()) / c, y = CGAL::to_double(p.y()) / a;
    const double inward = std::max(0.0, 1.0 - std::sqrt(x * x + y * y)) * std::min(a, c);
    return std::min(far, hf + params.growth * inward);
  };
  const std::vector<Point2> ring = sample_ellipse(a, c, hf);
  return mesh_graded_loop(
      ring, size,
      [&](const Point2& p, geometry::Index, bool on_front) {
        double x = CGAL::to_double(p.x()), y = CGAL::to_double(p.y());
        if (on_front) {
          // A front point that refinement put on a chord goes onto the ellipse (it moves by
          // far less than the front size; the triangles around it keep their orientation).
          const double t = std::atan2(y / a, x / c);
          x = c * std::cos(t);
          y = a * std::sin(t);
        }
        return frame->to_3d(x, y);
      },
      spec.name);
}

}  // namespace crackmesh::cracks
