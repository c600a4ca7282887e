// Tetrahedron shape measures (see quality.h).
#include "crackmesh/geometry/quality.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace crackmesh::geometry {
namespace {

constexpr double PI = 3.14159265358979323846;

// The quantities every measure shares, from the edge vectors at vertex a.
struct TetFrame {
  Vec3 e1, e2, e3;  // b - a, c - a, d - a
  double det;       // 6 V
  double s2_mean;   // mean squared edge length
};

TetFrame frame(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  TetFrame f;
  f.e1 = b - a;
  f.e2 = c - a;
  f.e3 = d - a;
  f.det = dot(f.e1, cross(f.e2, f.e3));
  f.s2_mean = (squared_norm(f.e1) + squared_norm(f.e2) + squared_norm(f.e3) + squared_distance(c, b) +
               squared_distance(d, b) + squared_distance(d, c)) /
              6.0;
  return f;
}

// |V| <= 1e-12 (mean edge)^3, squared: no root needed.
bool is_zero(const TetFrame& f) { return f.det * f.det <= 36e-24 * (f.s2_mean * f.s2_mean * f.s2_mean); }

}  // namespace

double signed_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return dot(b - a, cross(c - a, d - a)) / 6.0;
}

double triangle_min_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  auto at = [](const Vec3& p, const Vec3& q, const Vec3& r) {
    const Vec3 u = q - p, v = r - p;
    const double d = norm(u) * norm(v);
    return d > 0 ? std::acos(std::clamp(dot(u, v) / d, -1.0, 1.0)) : 0.0;
  };
  // The smallest angle is the one across the shortest edge: one arc cosine, not three.
  const double ab = squared_distance(a, b), bc = squared_distance(b, c), ca = squared_distance(c, a);
  if (ab <= bc && ab <= ca) return at(c, a, b);
  return bc <= ca ? at(a, b, c) : at(b, c, a);
}

double normal_angle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& e, const Vec3& f) {
  const Vec3 n1 = cross(b - a, c - a), n2 = cross(e - d, f - d);
  const double l = norm(n1) * norm(n2);
  if (!(l > 0.0)) return 0.0;
  return std::acos(std::clamp(dot(n1, n2) / l, -1.0, 1.0)) * 180.0 / M_PI;
}

double inner_angle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& e, const Vec3& f,
                   const Vec3& apex) {
  const Vec3 n1 = cross(b - a, c - a);
  if (!(norm(n1) > 0.0)) return 180.0;
  const double between = normal_angle(a, b, c, d, e, f);
  return dot(n1, apex - a) <= 0.0 ? 180.0 - between : 180.0 + between;
}

double radius_ratio(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return RadiusRatioOnBase(a, b, c)(d);
}

// The expressions of frame(), in the same order, the terms of the base computed once.
RadiusRatioOnBase::RadiusRatioOnBase(const Vec3& a, const Vec3& b, const Vec3& c)
    : a_(a), b_(b), c_(c), e1_(b - a), e2_(c - a), n3_(cross(e1_, e2_)), cb_(c - b) {
  s1_ = squared_norm(e1_);
  s2_ = squared_norm(e2_);
  s12_ = s1_ + s2_;
  scb_ = squared_distance(c, b);
  norm_n3_ = norm(n3_);
}

double RadiusRatioOnBase::operator()(const Vec3& d) const {
  TetFrame f;
  f.e1 = e1_;
  f.e2 = e2_;
  f.e3 = d - a_;
  f.det = dot(f.e1, cross(f.e2, f.e3));
  const double s3 = squared_norm(f.e3);
  f.s2_mean = (s12_ + s3 + scb_ + squared_distance(d, b_) + squared_distance(d, c_)) / 6.0;
  if (is_zero(f)) return 0.0;
  // r_in = 3 V / A = |det| / S with S the sum of the face normals' lengths (twice the
  // areas); r_circ = |N| / (2 |det|) with N = |e1|^2 e2 x e3 + |e2|^2 e3 x e1 + |e3|^2 e1 x e2
  // (the circumcentre relative to a is N / (2 det)). So alpha = 6 det^2 / (S |N|).
  const Vec3 n1 = cross(f.e2, f.e3), n2 = cross(f.e3, f.e1);
  const double s = norm(cross(cb_, d - b_)) + norm(n1) + norm(n2) + norm_n3_;
  const Vec3 numerator = s1_ * n1 + s2_ * n2 + s3 * n3_;
  const double alpha = 6.0 * f.det * f.det / (s * norm(numerator));
  return std::isfinite(alpha) ? alpha : 0.0;
}

double gamma_measure(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const TetFrame f = frame(a, b, c, d);
  if (is_zero(f)) return std::numeric_limits<double>::infinity();
  return (f.s2_mean * std::sqrt(f.s2_mean)) / (std::fabs(f.det) / 6.0);
}

TetQuality tet_quality(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const TetFrame f = frame(a, b, c, d);
  TetQuality q;
  q.volume = f.det / 6.0;
  q.is_zero_volume = is_zero(f);
  q.alpha = radius_ratio(a, b, c, d);
  q.gamma = q.is_zero_volume ? std::numeric_limits<double>::infinity()
                             : (f.s2_mean * std::sqrt(f.s2_mean)) / std::fabs(q.volume);
  // Outward normals of the four faces (for det > 0), face i opposite vertex i.
  const Vec3 n[4] = {cross(c - b, d - b), cross(f.e3, f.e2), cross(f.e1, f.e3), cross(f.e2, f.e1)};
  const double len[4] = {norm(n[0]), norm(n[1]), norm(n[2]), norm(n[3])};
  q.min_dihedral = 180.0;
  q.max_dihedral = 0.0;
  for (int i = 0; i < 4; ++i) {
    for (int j = i + 1; j < 4; ++j) {
      const double cosine = dot(n[i], n[j]) / (len[i] * len[j]);
      double angle = std::acos(std::clamp(-cosine, -1.0, 1.0)) * 180.0 / PI;
      if (!std::isfinite(angle)) angle = 0.0;
      q.min_dihedral = std::min(q.min_dihedral, angle);
      q.max_dihedral = std::max(q.max_dihedral, angle);
    }
  }
  return q;
}

QualityStats quality_stats(const TetMesh& mesh) {
  QualityStats s;
  s.tets = static_cast<std::int64_t>(mesh.tets.size());
  if (s.tets == 0) return s;
  s.alpha_min = std::numeric_limits<double>::infinity();
  s.alpha_max = -std::numeric_limits<double>::infinity();
  s.dihedral_min = std::numeric_limits<double>::infinity();
  s.dihedral_max = -std::numeric_limits<double>::infinity();
  double alpha_sum = 0.0, gamma_sum = 0.0;
  for (const Tet& t : mesh.tets) {
    const auto& P = mesh.points;
    const TetQuality q = tet_quality(P[t[0]], P[t[1]], P[t[2]], P[t[3]]);
    alpha_sum += q.alpha;
    s.alpha_min = std::min(s.alpha_min, q.alpha);
    s.alpha_max = std::max(s.alpha_max, q.alpha);
    s.alpha_below_01 += (q.alpha < 0.1);
    s.alpha_below_02 += (q.alpha < 0.2);
    s.alpha_histogram[std::clamp(static_cast<int>(q.alpha * 10.0), 0, 9)] += 1;
    s.dihedral_min = std::min(s.dihedral_min, q.min_dihedral);
    s.dihedral_max = std::max(s.dihedral_max, q.max_dihedral);
    if (q.is_zero_volume) {
      s.zero_volume += 1;
      s.gamma_max = std::numeric_limits<double>::infinity();
    } else {
      gamma_sum += q.gamma;
      s.gamma_max = std::max(s.gamma_max, q.gamma);
      s.inverted += (q.volume < 0.0);
    }
    s.volume += q.volume;
  }
  s.alpha_mean = alpha_sum / static_cast<double>(s.tets);
  const std::int64_t finite = s.tets - s.zero_volume;
  s.gamma_mean = finite > 0 ? gamma_sum / static_cast<double>(finite) : 0.0;
  return s;
}

}  // namespace crackmesh::geometry
