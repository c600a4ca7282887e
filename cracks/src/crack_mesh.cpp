// Planar embedded crack surfaces meshed with CGAL's constrained Delaunay refinement,
// graded toward the front (see insert.h).
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <string>

#include "crack_frame.h"
#include "crackmesh/cracks/insert.h"
#include "crackmesh/geometry/error.h"
#include "mesh_2d.h"
#include "surface_crack.h"

namespace crackmesh::cracks {
namespace {

using detail::CDT;
using detail::GradedCriteria;
using detail::Point2;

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

}  // namespace

CrackSurface mesh_crack(const CrackSpec& spec, const CrackMeshParams& params) {
  using geometry::Error;
  using geometry::ErrorCode;
  const std::vector<std::string> problems = check(spec);
  if (!problems.empty()) throw Error(ErrorCode::InvalidArgument, problems.front());
  if (!(std::isfinite(params.growth) && params.growth > 0) || !(std::isfinite(params.far_size) && params.far_size > 0))
    throw Error(ErrorCode::InvalidArgument, "crack " + spec.name + ": growth and far size must be positive");
  if (const auto* file = std::get_if<SurfaceCrack>(&spec.shape)) return read_crack_surface(spec.name, file->file);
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
  // Every constrained point lies on the front: no chord may join two of them. The front's
  // edges are kept as sampled (evenly, at front_size) when the refinement can do without
  // splitting them, i.e. when no chord is left; else they are split like any constraint.
  CDT cdt;
  for (const bool keep_front : {true, false}) {
    cdt.clear();
    std::vector<CDT::Vertex_handle> handles;
    for (const Point2& p : ring) {
      handles.push_back(cdt.insert(p));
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
    detail::refine_keeping(cdt, criteria, {});
    if (!detail::leaves_chord(cdt, any_chord)) break;
  }

  CrackSurface out;
  std::map<CDT::Vertex_handle, geometry::Index> id;
  auto point_id = [&](CDT::Vertex_handle v) {
    auto [it, fresh] = id.try_emplace(v, out.mesh.nb_points());
    if (fresh) {
      double x = CGAL::to_double(v->point().x()), y = CGAL::to_double(v->point().y());
      if (cdt.are_there_incident_constraints(v)) {
        // A front point that refinement put on a chord goes onto the ellipse (it moves by
        // far less than the front size; the triangles around it keep their orientation).
        const double t = std::atan2(y / a, x / c);
        x = c * std::cos(t);
        y = a * std::sin(t);
      }
      out.mesh.points.push_back(frame->to_3d(x, y));
    }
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
  // The front: the loop of constrained edges.
  geometry::Index start = next.begin()->first, v = start;
  do {
    out.front.points.push_back(v);
    v = next.at(v);
  } while (v != start && out.front.points.size() <= next.size());
  if (out.front.points.size() != next.size())
    throw Error(ErrorCode::MeshingFailed, "crack " + spec.name + ": its front is not one loop");
  out.front.closed = true;
  return out;
}

}  // namespace crackmesh::cracks
