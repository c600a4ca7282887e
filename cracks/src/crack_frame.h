// Private: the plane and axes of a planar elliptical crack.
#pragma once

#include <cmath>
#include <optional>

#include "crackmesh/cracks/crack_spec.h"

namespace crackmesh::cracks {

// A crack in the plane through `center` with unit normal `n`: semi-axis c along e1, a
// along e2; (e1, e2, n) is right-handed.
struct PlanarFrame {
  Vec3 center, e1, e2, n;
  double a = 0.0, c = 0.0;
  Vec3 to_3d(double x, double y) const { return center + x * e1 + y * e2; }
};

// The frame of an embedded penny or elliptical crack; nullopt for other shapes.
inline std::optional<PlanarFrame> planar_frame(const CrackSpec& spec) {
  PlanarFrame f;
  if (const auto* p = std::get_if<PennyCrack>(&spec.shape)) {
    f.center = p->center;
    f.n = geometry::normalized(p->normal);
    f.e1 = geometry::any_normal_to(f.n);  // any direction in the plane
    f.a = f.c = p->radius;
  } else if (const auto* e = std::get_if<EllipticalCrack>(&spec.shape)) {
    f.center = e->center;
    f.n = geometry::normalized(e->normal);
    f.e1 = geometry::normalized(e->major_axis - geometry::dot(e->major_axis, f.n) * f.n);
    f.a = e->a;
    f.c = e->c;
  } else {
    return std::nullopt;
  }
  f.e2 = geometry::cross(f.n, f.e1);
  return f;
}

}  // namespace crackmesh::cracks
