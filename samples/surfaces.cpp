#include "surfaces.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace crackmesh::samples {

using geometry::Index;
using geometry::SurfaceMesh;
using geometry::Vec3;

namespace {

constexpr double PI = 3.14159265358979323846;

// Grid coordinates 0..n mapped to [0, 1], geometric toward 0 when grading > 1.
double graded(int i, int n, double grading) {
  if (grading <= 1.0 || n <= 1) return static_cast<double>(i) / n;
  const double r = std::pow(grading, 1.0 / (n - 1));  // ratio between consecutive cells
  return (std::pow(r, i) - 1.0) / (std::pow(r, n) - 1.0);
}

}  // namespace

SurfaceMesh box_surface(const Vec3& size, int nx, int ny, int nz, double grading) {
  SurfaceMesh m;
  std::map<std::array<int, 3>, Index> ids;
  const int n[3] = {nx, ny, nz};
  auto point = [&](int i, int j, int k) {
    const std::array<int, 3> key{i, j, k};
    const auto [it, inserted] = ids.try_emplace(key, m.nb_points());
    if (inserted)
      m.points.push_back({size.x * graded(i, nx, grading), size.y * graded(j, ny, grading),
                          size.z * static_cast<double>(k) / nz});
    return it->second;
  };
  // Each face: fixed axis a at side s; the two other axes u, v in right-handed order.
  for (int a = 0; a < 3; ++a)
    for (int s = 0; s < 2; ++s) {
      const int u = (a + 1) % 3, v = (a + 2) % 3;
      for (int i = 0; i < n[u]; ++i)
        for (int j = 0; j < n[v]; ++j) {
          auto at = [&](int di, int dj) {
            std::array<int, 3> c{};
            c[a] = s ? n[a] : 0;
            c[u] = i + di;
            c[v] = j + dj;
            return point(c[0], c[1], c[2]);
          };
          const Index p00 = at(0, 0), p10 = at(1, 0), p11 = at(1, 1), p01 = at(0, 1);
          // (u, v, a) is right-handed: counter-clockwise in (u, v) faces +a.
          const bool alternate = ((i + j) % 2) == 0;
          geometry::Triangle t1, t2;
          if (alternate) {
            t1 = {p00, p10, p11};
            t2 = {p00, p11, p01};
          } else {
            t1 = {p00, p10, p01};
            t2 = {p10, p11, p01};
          }
          if (!s) {
            std::swap(t1[1], t1[2]);
            std::swap(t2[1], t2[2]);
          }
          m.triangles.push_back(t1);
          m.triangles.push_back(t2);
          m.patch.push_back(2 * a + s);
          m.patch.push_back(2 * a + s);
        }
    }
  return m;
}

SurfaceMesh sphere_surface(const Vec3& centre, double radius, int levels) {
  SurfaceMesh m;
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  const Vec3 v[12] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                      {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (const Vec3& p : v) m.points.push_back(geometry::normalized(p));
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},   {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<Index, Index>, Index> mid;
    auto midpoint = [&](Index a, Index b) {
      const auto key = std::minmax(a, b);
      const auto [it, inserted] = mid.try_emplace(key, m.nb_points());
      if (inserted) m.points.push_back(geometry::normalized(m.points[a] + m.points[b]));
      return it->second;
    };
    std::vector<geometry::Triangle> next;
    for (const auto& f : m.triangles) {
      const Index ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    m.triangles = std::move(next);
  }
  for (Vec3& p : m.points) p = centre + radius * p;
  m.patch.assign(m.triangles.size(), 0);
  return m;
}

SurfaceMesh torus_surface(double R, double r, int nu, int nv) {
  SurfaceMesh m;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * PI * i / nu, w = 2 * PI * j / nv;
      m.points.push_back({(R + r * std::cos(w)) * std::cos(u), (R + r * std::cos(w)) * std::sin(u), r * std::sin(w)});
    }
  auto id = [&](int i, int j) { return static_cast<Index>(((i + nu) % nu) * nv + (j + nv) % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      // (d/du, d/dw) x gives the outward normal for this parametrisation.
      const Index a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      m.triangles.push_back({a, b, c});
      m.triangles.push_back({a, c, d});
    }
  m.patch.assign(m.triangles.size(), 0);
  return m;
}

SurfaceMesh cylinder_surface(const Vec3& base, const Vec3& axis_in, double radius, double length, int n) {
  SurfaceMesh m;
  const Vec3 axis = geometry::normalized(axis_in);
  const Vec3 helper = std::fabs(axis.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 e1 = geometry::normalized(geometry::cross(axis, helper));
  const Vec3 e2 = geometry::cross(axis, e1);
  const double step = 2 * PI * radius / n;
  const int rings = std::max(1, static_cast<int>(std::lround(length / (step * 0.866))));
  auto at = [&](double angle, double rad, double z) {
    return base + (rad * std::cos(angle)) * e1 + (rad * std::sin(angle)) * e2 + z * axis;
  };
  // Side: rings of n points, each ring rotated by half a step for equilateral triangles.
  std::vector<std::vector<Index>> ring(rings + 1);
  for (int k = 0; k <= rings; ++k)
    for (int i = 0; i < n; ++i) {
      ring[k].push_back(m.nb_points());
      m.points.push_back(at(2 * PI * (i + 0.5 * (k % 2)) / n, radius, length * k / rings));
    }
  for (int k = 0; k < rings; ++k)
    for (int i = 0; i < n; ++i) {
      const Index a = ring[k][i], b = ring[k][(i + 1) % n];
      const Index c = ring[k + 1][i], d = ring[k + 1][(i + 1) % n];
      if (k % 2 == 0) {
        m.triangles.push_back({a, b, c});
        m.triangles.push_back({b, d, c});
      } else {
        m.triangles.push_back({a, d, c});
        m.triangles.push_back({a, b, d});
      }
      m.patch.push_back(0);
      m.patch.push_back(0);
    }
  // Caps: concentric rings toward the centre.
  for (int cap = 0; cap < 2; ++cap) {
    const double z = cap ? length : 0.0;
    std::vector<Index> outer = ring[cap ? rings : 0];
    double offset = cap ? 0.5 * (rings % 2) : 0.0;
    const int layers = std::max(1, static_cast<int>(std::lround(radius / (step * 0.866))));
    for (int l = 1; l <= layers; ++l) {
      const double rad = radius * (1.0 - static_cast<double>(l) / layers);
      std::vector<Index> inner;
      if (l == layers) {
        inner.push_back(m.nb_points());
        m.points.push_back(at(0, 0, z));
      } else {
        const int count = std::max(3, static_cast<int>(std::lround(n * rad / radius)));
        offset += 0.5;
        for (int i = 0; i < count; ++i) {
          inner.push_back(m.nb_points());
          m.points.push_back(at(2 * PI * (i + offset) / count, rad, z));
        }
      }
      // Stitch the rings: both sorted by angle, advance along whichever is behind.
      auto angle_of = [&](Index p) {
        const Vec3 d = m.points[p] - base;
        const double a = std::atan2(dot(d, e2), dot(d, e1));
        return a < 0 ? a + 2 * PI : a;
      };
      auto by_angle = [&](std::vector<Index>& r) {
        std::sort(r.begin(), r.end(), [&](Index x, Index y) { return angle_of(x) < angle_of(y); });
      };
      by_angle(outer);
      by_angle(inner);
      const std::size_t no = outer.size(), ni = inner.size();
      auto next_angle = [&](const std::vector<Index>& r, std::size_t k) {
        return k + 1 < r.size() ? angle_of(r[k + 1]) : angle_of(r[0]) + 2 * PI;
      };
      std::size_t i = 0, j = 0;
      while (i < no || (ni > 1 && j < ni)) {
        geometry::Triangle t;
        const bool outer_step = i < no && (ni == 1 || j >= ni || next_angle(outer, i) <= next_angle(inner, j));
        if (outer_step) {
          t = {outer[i], outer[(i + 1) % no], inner[j % ni]};
          ++i;
        } else {
          t = {outer[i % no], inner[(j + 1) % ni], inner[j]};
          ++j;
        }
        if (cap == 0) std::swap(t[1], t[2]);  // the base cap faces -axis
        m.triangles.push_back(t);
        m.patch.push_back(1 + cap);
      }
      outer = inner;
      if (l == layers) break;
    }
  }
  return m;
}

SurfaceMesh bent_ellipse_crack(double x0, double bend, double y0, double z0, double c, double a, int rings,
                               int sectors) {
  SurfaceMesh m;
  auto vertex = [&](double y, double z) { m.points.push_back({x0 + bend * (y - y0) * (y - y0), y, z}); };
  vertex(y0, z0);
  for (int r = 1; r <= rings; ++r)
    for (int k = 0; k < sectors; ++k) {
      const double t = 2.0 * M_PI * k / sectors, f = static_cast<double>(r) / rings;
      vertex(y0 + c * f * std::cos(t), z0 + a * f * std::sin(t));
    }
  auto id = [&](int r, int k) { return r == 0 ? Index{0} : static_cast<Index>(1 + (r - 1) * sectors + k % sectors); };
  for (int k = 0; k < sectors; ++k) m.triangles.push_back({0, id(1, k + 1), id(1, k)});
  for (int r = 1; r < rings; ++r)
    for (int k = 0; k < sectors; ++k) {
      m.triangles.push_back({id(r, k), id(r, k + 1), id(r + 1, k + 1)});
      m.triangles.push_back({id(r, k), id(r + 1, k + 1), id(r + 1, k)});
    }
  m.patch.assign(m.triangles.size(), 0);
  return m;
}

void flip(SurfaceMesh& mesh) {
  for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
}

void append(SurfaceMesh& mesh, const SurfaceMesh& other, Index patch_offset) {
  const Index offset = mesh.nb_points();
  mesh.points.insert(mesh.points.end(), other.points.begin(), other.points.end());
  for (std::size_t t = 0; t < other.triangles.size(); ++t) {
    const auto& f = other.triangles[t];
    mesh.triangles.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
    mesh.patch.push_back((other.patch.empty() ? 0 : other.patch[t]) + patch_offset);
  }
}

}  // namespace crackmesh::samples
