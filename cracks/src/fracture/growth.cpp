// Fatigue crack growth along a front (growth.h): Paris law, MTS kink, a least-squares fit
// along the front, and resampling.
#include "crackmesh/fracture/growth.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "crackmesh/geometry/error.h"

namespace crackmesh::fracture {
namespace {

using geometry::Error;
using geometry::ErrorCode;
using geometry::Vec3;

void check_law(const std::string& name, const GrowthLaw& law, double front_size) {
  auto bad = [&](const std::string& what) { throw Error(ErrorCode::InvalidArgument, name + ": " + what); };
  if (!(law.da_max > 0)) bad("da_max must be positive");
  if (!(law.paris_m > 0)) bad("the Paris exponent m must be positive");
  if (!(law.paris_c > 0)) bad("the Paris coefficient C must be positive");
  if (!(law.load_ratio >= 0 && law.load_ratio < 1)) bad("the load ratio R must lie in [0, 1)");
  if (!(law.poisson > -1 && law.poisson < 0.5)) bad("Poisson's ratio must lie in (-1, 0.5)");
  if (!(front_size > 0)) bad("the front size must be positive");
}

// The values y at parameters x fitted by least squares in `basis` (one row of basis
// values per parameter), evaluated back at the same parameters.
template <class Basis>
std::vector<double> fitted(const std::vector<double>& x, const std::vector<double>& y, int terms, Basis basis) {
  const int n = static_cast<int>(x.size());
  Eigen::MatrixXd a(n, terms);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < terms; ++j) a(i, j) = basis(x[i], j);
    b(i) = y[i];
  }
  const Eigen::VectorXd c = a.colPivHouseholderQr().solve(b);
  const Eigen::VectorXd f = a * c;
  return {f.data(), f.data() + n};
}

// A fit along a closed front: a Fourier series in the angle 2 pi s / L, a few harmonics
// (an eighth of the points' count, at most six).
std::vector<double> fit_closed(const std::vector<double>& s, double length, const std::vector<double>& y) {
  const int harmonics = std::clamp(static_cast<int>(s.size()) / 8, 1, 6);
  std::vector<double> u;
  for (double v : s) u.push_back(2 * std::numbers::pi * v / length);
  return fitted(u, y, 1 + 2 * harmonics, [](double t, int j) {
    if (j == 0) return 1.0;
    const int k = (j + 1) / 2;
    return j % 2 ? std::cos(k * t) : std::sin(k * t);
  });
}

// A fit along an open front: Legendre polynomials in arc length mapped to [-1, 1], of
// degree a sixth of the points' count, at most four.
std::vector<double> fit_open(const std::vector<double>& s, double length, const std::vector<double>& y) {
  const int degree = std::clamp(static_cast<int>(s.size()) / 6, 1, 4);
  std::vector<double> u;
  for (double v : s) u.push_back(2 * v / length - 1);
  return fitted(u, y, degree + 1, [](double t, int j) { return std::legendre(j, t); });
}

// The point at `f` in [0, 1] along segment `seg` of the Catmull-Rom spline through `p`
// (closed or not; an open one's end points doubled): a resampled curved front stays on
// the curve its points lie on, not on their chords (which would shrink a circle by h^2 / 8 r
// at every step).
Vec3 on_spline(const std::vector<Vec3>& p, bool closed, std::size_t seg, double f) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size()), i = static_cast<std::ptrdiff_t>(seg);
  auto at = [&](std::ptrdiff_t k) {
    if (closed) return p[static_cast<std::size_t>(((k % n) + n) % n)];
    return p[static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(k, 0, n - 1))];
  };
  const Vec3 p0 = at(i - 1), p1 = at(i), p2 = at(i + 1), p3 = at(i + 2);
  const double f2 = f * f, f3 = f2 * f;
  return 0.5 * (2.0 * p1 + f * (p2 - p0) + f2 * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) +
                f3 * (3.0 * p1 - p0 - 3.0 * p2 + p3));
}

// The curve through `p` (closed or not) resampled at about `h` by the polyline's arc
// length, from its first point (an open one keeps its last too).
std::vector<Vec3> resampled(const std::vector<Vec3>& p, bool closed, double h) {
  std::vector<double> arc{0.0};
  const std::size_t n = p.size(), segments = closed ? n : n - 1;
  for (std::size_t i = 0; i < segments; ++i) arc.push_back(arc.back() + geometry::distance(p[i], p[(i + 1) % n]));
  const double length = arc.back();
  const int pieces = std::max(closed ? 3 : 1, static_cast<int>(std::lround(length / h)));
  std::vector<Vec3> out;
  std::size_t seg = 0;
  for (int j = 0; j < (closed ? pieces : pieces + 1); ++j) {
    const double at = length * j / pieces;
    while (seg + 1 < segments && arc[seg + 1] < at) ++seg;
    const double len = arc[seg + 1] - arc[seg];
    const double f = len > 0 ? std::clamp((at - arc[seg]) / len, 0.0, 1.0) : 0.0;
    out.push_back(on_spline(p, closed, seg, f));
  }
  if (!closed) out.back() = p.back();
  return out;
}

}  // namespace

double k_eff(double k1, double k2, double k3, double poisson) {
  return std::sqrt(k1 * k1 + k2 * k2 + k3 * k3 / (1.0 - poisson));
}

double mts_kink(double k1, double k2) {
  if (k2 == 0.0) return 0.0;
  return 2.0 * std::atan((k1 - std::sqrt(k1 * k1 + 8.0 * k2 * k2)) / (4.0 * k2));
}

FrontAdvance advance_front(const FrontSif& sif, const GrowthLaw& law, double front_size) {
  const std::string name = "crack " + sif.crack;
  check_law(name, law, front_size);
  const std::size_t n = sif.points.size();
  if (n < 3) throw Error(ErrorCode::InvalidArgument, name + ": a front of fewer than 3 points cannot grow");

  // Step 1: dK_eff, the raw advance and kink at each point.
  FrontAdvance out;
  out.closed = sif.closed;
  std::vector<double> s, dk, da, kink;
  for (const FrontPointSif& p : sif.points) {
    if (!std::isfinite(p.k1) || !std::isfinite(p.k2) || !std::isfinite(p.k3))
      throw Error(ErrorCode::InvalidArgument,
                  name + ": no K at the front point (" + std::to_string(p.at.x) + ", " + std::to_string(p.at.y) +
                      ", " + std::to_string(p.at.z) + "), so no advance there");
    s.push_back(p.s);
    dk.push_back((1.0 - law.load_ratio) * k_eff(p.k1, p.k2, p.k3, law.poisson));
    kink.push_back(law.direction == GrowthDirection::Mts ? mts_kink(p.k1, p.k2) : 0.0);
  }
  out.dk_max = *std::max_element(dk.begin(), dk.end());
  if (!(out.dk_max > 0)) throw Error(ErrorCode::InvalidArgument, name + ": K_eff is nowhere positive: no growth");
  for (double k : dk) da.push_back(law.da_max * std::pow(std::max(k, 0.0) / out.dk_max, law.paris_m));
  out.cycles = law.da_max / (law.paris_c * std::pow(out.dk_max, law.paris_m));

  // Step 2: fitted along the front.
  const double length =
      sif.closed ? s.back() + geometry::distance(sif.points.back().at, sif.points.front().at) : s.back();
  const auto fit = [&](const std::vector<double>& y) {
    return sif.closed ? fit_closed(s, length, y) : fit_open(s, length, y);
  };
  const std::vector<double> da_fit = fit(da);
  const std::vector<double> kink_fit = law.direction == GrowthDirection::Mts ? fit(kink) : kink;

  // Step 3: the advanced points, resampled.
  std::vector<Vec3> moved;
  for (std::size_t i = 0; i < n; ++i) {
    const FrontPointSif& p = sif.points[i];
    PointAdvance a;
    a.from = p.at;
    a.dk_eff = dk[i];
    a.da = std::max(da_fit[i], 0.0);
    a.kink = kink_fit[i];
    a.to = p.at + a.da * (std::cos(a.kink) * p.ahead + std::sin(a.kink) * p.normal);
    out.points.push_back(a);
    moved.push_back(a.to);
  }
  out.front = resampled(moved, sif.closed, front_size);
  return out;
}

}  // namespace crackmesh::fracture
