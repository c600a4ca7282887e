#include "structured_box.h"

#include <algorithm>
#include <map>
#include <utility>

#include "crackmesh/geometry/predicates.h"

namespace crackmesh::samples {

using geometry::Index;
using geometry::Vec3;

geometry::TetMesh structured_box(const BoxParams& p) {
  geometry::TetMesh mesh;
  const int nx = p.nx, ny = p.ny, nz = p.nz;
  const Vec3 h{p.size.x / nx, p.size.y / ny, p.size.z / nz};
  auto id = [&](int i, int j, int k) { return static_cast<Index>(i + (nx + 1) * (j + (ny + 1) * k)); };
  // A small linear congruential generator: the same mesh on every platform.
  std::uint64_t state = 0x2545F4914F6CDD1Dull ^ p.seed;
  auto uniform = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) * 0x1p-53 * 2.0 - 1.0;
  };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        Vec3 q{i * h.x, j * h.y, k * h.z};
        const bool interior = i > 0 && i < nx && j > 0 && j < ny && k > 0 && k < nz;
        if (interior && p.jitter > 0.0) {
          q.x += p.jitter * h.x * uniform();
          q.y += p.jitter * h.y * uniform();
          q.z += p.jitter * h.z * uniform();
        }
        mesh.points.push_back(q);
      }
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& perm : perms) {
          int c[3] = {0, 0, 0};
          geometry::Tet t;
          t[0] = id(i, j, k);
          for (int s = 0; s < 3; ++s) {
            c[perm[s]] = 1;
            t[s + 1] = id(i + c[0], j + c[1], k + c[2]);
          }
          const auto& P = mesh.points;
          if (geometry::orient3d(P[t[0]], P[t[1]], P[t[2]], P[t[3]]) < 0) std::swap(t[1], t[2]);
          mesh.tets.push_back(t);
          mesh.region.push_back(0);
        }
  // Boundary: faces used by one tet, outward as the tet winds them.
  std::map<std::array<Index, 3>, std::pair<int, geometry::Triangle>> faces;
  for (const geometry::Tet& t : mesh.tets)
    for (const auto& lf : geometry::TET_FACES) {
      const geometry::Triangle f{t[lf[0]], t[lf[1]], t[lf[2]]};
      std::array<Index, 3> key = f;
      std::sort(key.begin(), key.end());
      auto& e = faces[key];
      e.first += 1;
      e.second = f;
    }
  const double eps[3] = {1e-9 * h.x, 1e-9 * h.y, 1e-9 * h.z};
  for (const auto& [key, e] : faces) {
    if (e.first != 1) continue;
    const auto& P = mesh.points;
    const Vec3 c = (P[key[0]] + P[key[1]] + P[key[2]]) / 3.0;
    Index patch = 0;
    for (int a = 0; a < 3; ++a) {
      if (c[a] < eps[a]) patch = 2 * a;
      if (c[a] > p.size[a] - eps[a]) patch = 2 * a + 1;
    }
    mesh.boundary.push_back(e.second);
    mesh.boundary_patch.push_back(patch);
  }
  return mesh;
}

geometry::SurfaceMesh boundary_surface(const geometry::TetMesh& mesh) {
  geometry::SurfaceMesh s;
  s.points = mesh.points;
  s.triangles = mesh.boundary;
  s.patch = mesh.boundary_patch;
  s.patch_names = mesh.patch_names;
  return s;
}

}  // namespace crackmesh::samples
