// Fills a cube of edge 1 (its surface triangulated here) with the advancing front
// of crackmesh::volume, improves and validates the mesh, and prints what it made:
//   fill_cube [SIZE]
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/mesh.h"
#include "crackmesh/geometry/quality.h"
#include "crackmesh/volume/improve.h"
#include "crackmesh/volume/mesher.h"
#include "crackmesh/volume/validate.h"

// The surface of the unit cube, each side an n x n grid of squares cut in two, wound outward.
crackmesh::geometry::SurfaceMesh cube_surface(int n) {
  crackmesh::geometry::SurfaceMesh cube;
  std::map<std::array<int, 3>, crackmesh::geometry::Index> id;
  auto point = [&](std::array<int, 3> g) {
    auto [it, fresh] = id.try_emplace(g, cube.nb_points());
    if (fresh) cube.points.push_back({double(g[0]) / n, double(g[1]) / n, double(g[2]) / n});
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          std::array<int, 3> g[4];
          for (int c = 0; c < 4; ++c) {
            g[c][axis] = side * n;
            g[c][u] = i + (c == 1 || c == 2);
            g[c][v] = j + (c >= 2);
          }
          const auto a = point(g[0]), b = point(g[1]), c = point(g[2]), d = point(g[3]);
          // (u, v, axis) is right-handed: counter-clockwise in (u, v) faces +axis.
          if (side == 1) {
            cube.triangles.push_back({a, b, c});
            cube.triangles.push_back({a, c, d});
          } else {
            cube.triangles.push_back({a, c, b});
            cube.triangles.push_back({a, d, c});
          }
        }
    }
  return cube;
}

int main(int argc, char** argv) {
  using namespace crackmesh;
  const double size = argc > 1 ? std::atof(argv[1]) : 0.1;
  if (!(size > 0.0 && size <= 1.0)) {
    std::fprintf(stderr, "usage: fill_cube [SIZE in (0, 1]]\n");
    return 2;
  }
  const geometry::SurfaceMesh cube = cube_surface(static_cast<int>(std::ceil(1.0 / size)));
  volume::MesherParams params;
  params.max_size = size;
  try {
    geometry::TetMesh mesh = volume::generate(cube, params);
    volume::improve(mesh);
    const volume::ValidationReport report = volume::validate(mesh, cube);
    if (!report.ok()) {
      std::fprintf(stderr, "fill_cube: %s\n", report.describe().c_str());
      return 1;
    }
    const geometry::QualityStats q = geometry::quality_stats(mesh);
    std::printf("tets %lld volume %.12f alpha_min %.3f\n", static_cast<long long>(q.tets), q.volume, q.alpha_min);
  } catch (const geometry::Error& e) {
    std::fprintf(stderr, "fill_cube: %s\n", e.what());
    return 1;
  }
  return 0;
}
