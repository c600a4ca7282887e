// crackmesh::fracture — fatigue crack growth: how far and which way each point of a front
// advances in a step, from K along it (Paris law, maximum tangential stress criterion).
#pragma once

#include <vector>

#include "crackmesh/fracture/sif.h"
#include "crackmesh/geometry/vec3.h"

namespace crackmesh::fracture {

enum class GrowthDirection {
  Mts,    // kink by the maximum tangential stress criterion (K_I, K_II)
  Plane,  // stay in the crack's plane (tangent plane at each front point)
};

struct GrowthLaw {
  double da_max = 0.0;      // advance of the point with the largest dK_eff, per step (> 0)
  double paris_c = 0.0;     // da/dN = C dK^m (C > 0, for the cycles)
  double paris_m = 3.0;     // (> 0)
  double load_ratio = 0.0;  // R = K_min / K_max in [0, 1): dK = (1 - R) K
  GrowthDirection direction = GrowthDirection::Mts;
  double poisson = 0.3;  // for K_eff
};

// The equivalent K of the energy release rate: sqrt(K_I^2 + K_II^2 + K_III^2 / (1 - nu)).
double k_eff(double k1, double k2, double k3, double poisson);

// The kink angle (radians) of the maximum tangential stress criterion, measured from the
// direction ahead of the front toward the crack's normal (the upper side):
// 2 atan((K_I - sqrt(K_I^2 + 8 K_II^2)) / (4 K_II)), 0 for K_II = 0; it lies in
// (-70.5, 70.5) degrees for K_I >= 0, and turns away from the side K_II pushes to.
double mts_kink(double k1, double k2);

struct PointAdvance {
  geometry::Vec3 from, to;  // the front point and where it goes (before smoothing and resampling)
  double dk_eff = 0.0;      // (1 - R) K_eff
  double da = 0.0;          // the advance, smoothed along the front
  double kink = 0.0;        // radians, smoothed along the front
};

struct FrontAdvance {
  std::vector<PointAdvance> points;  // one per point of the old front, in its order
  std::vector<geometry::Vec3> front;  // the new front, resampled at the front size
  bool closed = true;
  double dk_max = 0.0;  // the largest dK_eff along the front
  double cycles = 0.0;  // da_max / (C dK_max^m): the step's load cycles
};

// The new front of a crack from K along it: each point advances da_max (dK / dK_max)^m in
// the direction of `law` (in the plane normal to the front: cos kink ahead + sin kink
// normal, with the frame of the point's FrontPointSif). The advance and the kink are fitted
// along the front by least squares (a closed front: a Fourier series of a few harmonics; an
// open one: a polynomial of low degree in arc length), so that the correlation's point-to-
// point noise does not roughen the front; the advanced polyline is then resampled at
// `front_size` by arc length (an open front keeps its two ends).
// Throws geometry::Error{InvalidArgument} naming the crack for a front with fewer than
// three points, a point without K, no positive K_eff, or a law out of range.
FrontAdvance advance_front(const FrontSif& sif, const GrowthLaw& law, double front_size);

}  // namespace crackmesh::fracture
