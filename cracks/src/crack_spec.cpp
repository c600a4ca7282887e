#include "crackmesh/cracks/crack_spec.h"

#include <cmath>

namespace crackmesh::cracks {
namespace {

struct Checker {
  const CrackSpec& spec;
  std::vector<std::string> problems;

  void fail(const std::string& field, const std::string& what) {
    problems.push_back("crack " + spec.name + ": " + field + " " + what);
  }
  void positive(const char* field, double v) {
    if (!(std::isfinite(v) && v > 0.0)) fail(field, "must be a positive number");
  }
  void point(const char* field, const Vec3& v) {
    if (!geometry::is_finite(v)) fail(field, "must have finite coordinates");
  }
  void direction(const char* field, const Vec3& v) {
    if (!geometry::is_finite(v) || !(geometry::norm(v) > 0.0)) fail(field, "must be a non-zero vector");
  }
  // Two directions that must not be parallel.
  void independent(const char* field, const Vec3& u, const char* other, const Vec3& v) {
    const double s = geometry::norm(geometry::cross(geometry::normalized(u), geometry::normalized(v)));
    if (geometry::norm(u) > 0.0 && geometry::norm(v) > 0.0 && !(s > 1e-6))
      fail(field, std::string("must not be parallel to ") + other);
  }

  void operator()(const PennyCrack& s) {
    point("center", s.center);
    direction("normal", s.normal);
    positive("radius", s.radius);
  }
  void operator()(const EllipticalCrack& s) {
    point("center", s.center);
    direction("normal", s.normal);
    direction("major_axis", s.major_axis);
    independent("major_axis", s.major_axis, "normal", s.normal);
    positive("a", s.a);
    positive("c", s.c);
  }
  void operator()(const SemiEllipticalCrack& s) {
    point("center", s.center);
    direction("normal", s.normal);
    direction("depth_dir", s.depth_dir);
    independent("depth_dir", s.depth_dir, "normal", s.normal);
    positive("a", s.a);
    positive("c", s.c);
  }
  void operator()(const QuarterEllipticalCrack& s) {
    point("center", s.center);
    direction("normal", s.normal);
    direction("axis_a", s.axis_a);
    direction("axis_c", s.axis_c);
    independent("axis_a", s.axis_a, "axis_c", s.axis_c);
    positive("a", s.a);
    positive("c", s.c);
  }
  void operator()(const ThroughCrack& s) {
    point("start", s.start);
    direction("normal", s.normal);
    direction("direction", s.direction);
    independent("direction", s.direction, "normal", s.normal);
    positive("length", s.length);
  }
  void operator()(const SurfaceCrack& s) {
    if (s.file.empty()) fail("file", "must name a surface mesh file");
  }
};

}  // namespace

const char* type_name(const CrackShape& shape) {
  static constexpr const char* names[] = {"penny", "ellipse", "semi_ellipse", "quarter_ellipse", "through", "surface"};
  return names[shape.index()];
}

std::vector<std::string> check(const CrackSpec& spec) {
  Checker c{spec, {}};
  if (spec.name.empty()) c.problems.push_back("a crack needs a name");
  std::visit(c, spec.shape);
  c.positive("front_size", spec.front_size);
  return c.problems;
}

}  // namespace crackmesh::cracks
