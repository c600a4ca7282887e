// crackmesh::geometry — tetrahedron shape measures and mesh quality statistics.
//
// The measures of the advancing-front paper (reference/aft-cracks-paper.txt):
//   gamma = S_rms^3 / V, S_rms = sqrt(mean of the six squared edge lengths)   (eq. 1)
//           6 sqrt(2) = 8.485... for the regular tet, larger is worse, used inside the mesher;
//   alpha = 3 r_in / r_circ, the radius ratio: 1 for the regular tet, < 0.1 for slivers
//           (section 3), used to report quality.
// Dihedral angles are in degrees. A tet with |V| <= 1e-12 S_rms^3 counts as zero-volume:
// its alpha is 0 and its gamma infinite (the same convention as shared/tools/meshcheck.py).
#pragma once

#include <array>
#include <cstdint>

#include "crackmesh/geometry/mesh.h"

namespace crackmesh::geometry {

inline constexpr double GAMMA_REGULAR = 8.48528137423857;  // 6 sqrt(2)

// Signed volume det[b - a, c - a, d - a] / 6 (floating point; use orient3d for signs).
double signed_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

struct TetQuality {
  double volume = 0.0;        // signed volume
  double alpha = 0.0;         // radius ratio 3 r_in / r_circ, in [0, 1]
  double gamma = 0.0;         // S_rms^3 / |V|, >= 8.485, infinite for zero volume
  double min_dihedral = 0.0;  // degrees
  double max_dihedral = 0.0;  // degrees
  bool is_zero_volume = false;
};

TetQuality tet_quality(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

// The smallest angle of triangle (a, b, c), in radians (0 at a corner with a zero-length edge).
double triangle_min_angle(const Vec3& a, const Vec3& b, const Vec3& c);

// The angle between the normals of triangles (a, b, c) and (d, e, f), in degrees (0 when
// either has no area).
double normal_angle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& e, const Vec3& f);

// Below this angle inside the solid (degrees), a boundary edge is a knife edge: no tet on it
// has a dihedral angle above it.
inline constexpr double SHARP_EDGE_DEG = 30.0;

// The angle inside the solid (degrees, in [0, 360]) at the edge two outward-wound triangles
// (a, b, c) and (d, e, f) share, `apex` the second's point off the edge: 180 minus the angle
// between their normals where the edge is convex (the apex behind the first's plane), 180
// plus it where it is concave; 180 when the first has no area.
double inner_angle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& e, const Vec3& f,
                   const Vec3& apex);

// Radius ratio and gamma alone (cheaper, for the mesher's inner loops).
double radius_ratio(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
double gamma_measure(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

// radius_ratio(a, b, c, d) for many apexes d on one base (a, b, c), the same value bit
// for bit, with the base's share of the work done once (an advancing front ranks its
// candidate points so).
class RadiusRatioOnBase {
 public:
  RadiusRatioOnBase(const Vec3& a, const Vec3& b, const Vec3& c);
  double operator()(const Vec3& d) const;

 private:
  Vec3 a_, b_, c_;
  Vec3 e1_, e2_, n3_, cb_;                // b - a, c - a, e1 x e2, c - b
  double s1_, s2_, s12_, scb_, norm_n3_;  // |e1|^2, |e2|^2, their sum, |c - b|^2, |n3|
};

// Whole-mesh statistics: the paper's Table 1 (count, alpha avg / min / max) plus the
// fractions below 0.1 and 0.2, dihedral extremes and the alpha histogram of Figs 16-18.
struct QualityStats {
  std::int64_t tets = 0;
  double alpha_mean = 0.0, alpha_min = 0.0, alpha_max = 0.0;
  std::int64_t alpha_below_01 = 0;                 // tets with alpha < 0.1
  std::int64_t alpha_below_02 = 0;                 // tets with alpha < 0.2
  double dihedral_min = 0.0, dihedral_max = 0.0;   // degrees
  double gamma_mean = 0.0;                         // over tets of non-zero volume
  double gamma_max = 0.0;                          // infinite when a zero-volume tet exists
  std::array<std::int64_t, 10> alpha_histogram{};  // bins [0, 0.1), ..., [0.9, 1.0]
  std::int64_t inverted = 0;                       // negative volume (not zero-volume)
  std::int64_t zero_volume = 0;
  double volume = 0.0;  // sum of signed volumes
};

QualityStats quality_stats(const TetMesh& mesh);

}  // namespace crackmesh::geometry
