// Private: an open crack surface read from a file, seen as a height field over its mean
// plane, so that the surface-breaking machinery of breaking.cpp (made for planes) can
// section the body by it and mesh it in two dimensions.
//
// The chart's plane passes through the surface's centroid with the unit normal `n` (the
// area-weighted mean of the triangle normals) and axes (e1, e2, n) right-handed; x(p) and
// y(p) are the plane coordinates of a point. Every triangle must face the same way as n
// once projected (no fold), and the border must project onto a simple polygon: then each
// (x, y) inside the border has exactly one surface point over it, at(x, y). Beyond the
// border the surface is continued by the plane of the triangle of the nearest border edge.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "crackmesh/cracks/insert.h"

namespace crackmesh::cracks::detail {

// The polyline `line` split into m pieces of equal length: m + 1 points, its ends included.
inline std::vector<Vec3> split_evenly(const std::vector<Vec3>& line, int m) {
  std::vector<double> along{0.0};
  for (std::size_t k = 0; k + 1 < line.size(); ++k) along.push_back(along.back() + geometry::distance(line[k], line[k + 1]));
  std::vector<Vec3> out{line.front()};
  std::size_t j = 0;
  for (int k = 1; k < m; ++k) {
    const double target = along.back() * k / m;
    while (j + 2 < along.size() && along[j + 1] < target) ++j;
    const double d = along[j + 1] - along[j];
    out.push_back(line[j] + (d > 0 ? (target - along[j]) / d : 0.0) * (line[j + 1] - line[j]));
  }
  out.push_back(line.back());
  return out;
}

class SurfaceChart {
 public:
  // Throws geometry::Error{InvalidArgument} starting with `who` when the surface folds
  // over its mean plane or its border's projection crosses itself.
  SurfaceChart(const CrackSurface& surface, const std::string& who);

  Vec3 origin, e1, e2, n;

  double x(const Vec3& p) const { return dot(p - origin, e1); }
  double y(const Vec3& p) const { return dot(p - origin, e2); }
  // The surface point over (px, py) (exactly: x(at(px, py)) == px up to rounding).
  Vec3 at(double px, double py) const;
  // The unit normal of the surface triangle over (px, py) (of the nearest border
  // triangle beyond the border).
  Vec3 normal_at(double px, double py) const;
  // Signed height of p over the surface, along n.
  double height(const Vec3& p) const { return dot(p - at(x(p), y(p)), n); }
  // Distance in the plane from (px, py) to the border polygon: negative inside.
  double signed_distance(double px, double py) const;

  // Where the plane segment (x0, y0) -> (x1, y1) crosses the border.
  struct BorderCrossing {
    double s = 0.0;        // along the segment
    std::size_t edge = 0;  // border edge (border point edge -> edge + 1)
    double t = 0.0;        // along the edge
    bool entering = false;
  };
  std::vector<BorderCrossing> border_crossings(double x0, double y0, double x1, double y1) const;
  // The border edge nearest to (px, py) and the parameter of the nearest point on it.
  std::pair<std::size_t, double> nearest_border(double px, double py) const;

  // The border loop, counterclockwise in the plane: its surface points.
  const std::vector<Vec3>& border() const { return border_; }
  // A size of the surface: the diameter of its border's box in the plane.
  double extent() const { return extent_; }

 private:
  // The triangle over (px, py) and its barycentric coordinates there (extended beyond the
  // border from the nearest border edge's triangle).
  std::size_t locate(double px, double py, std::array<double, 3>& bary) const;
  std::array<double, 3> barycentric(std::size_t t, double px, double py) const;

  std::vector<Vec3> points_;
  std::vector<std::array<double, 2>> plane_;  // the points' (x, y)
  std::vector<geometry::Triangle> triangles_;
  std::vector<Vec3> normals_;  // unit, per triangle
  std::vector<Vec3> border_;
  std::vector<std::array<double, 2>> border_plane_;
  std::vector<std::size_t> border_triangle_;  // the triangle of border edge k
  // A uniform grid over the plane box: the triangles whose boxes meet each cell.
  double lo_[2] = {0, 0}, cell_ = 1.0;
  std::size_t nx_ = 1, ny_ = 1;
  std::vector<std::size_t> cell_start_, cell_triangles_;
  double extent_ = 0.0;
};

}  // namespace crackmesh::cracks::detail
