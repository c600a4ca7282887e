// Benchmark peer: Netgen's advancing front (nglib) on the same boundary triangles.
// usage: nglib_driver SURFACE.off OUT.mesh [maxh] [optsteps]
// Prints one line: "netgen tets=<n> points=<n> seconds=<generation time>".
// Built only by bench/run.py, never part of crackmesh.
#include <chrono>
#include <cstdio>
#include <cstdlib>

namespace nglib {
#include <nglib.h>
}

#include "crackmesh/geometry/io.h"

using namespace crackmesh;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: nglib_driver SURFACE OUT.mesh [maxh] [optsteps]\n");
    return 2;
  }
  const geometry::SurfaceMesh s = geometry::read_surface(argv[1]);
  nglib::Ng_Init();
  nglib::Ng_Mesh* mesh = nglib::Ng_NewMesh();
  for (const auto& p : s.points) {
    double x[3] = {p.x, p.y, p.z};
    nglib::Ng_AddPoint(mesh, x);
  }
  // Netgen takes the surface elements as wound here (normals out of the domain).
  for (const auto& t : s.triangles) {
    int pi[3] = {t[0] + 1, t[1] + 1, t[2] + 1};
    nglib::Ng_AddSurfaceElement(mesh, nglib::NG_TRIG, pi);
  }
  nglib::Ng_Meshing_Parameters mp;
  mp.maxh = argc > 3 ? std::atof(argv[3]) : 1e6;
  mp.optsteps_3d = argc > 4 ? std::atoi(argv[4]) : 3;
  mp.optvolmeshenable = mp.optsteps_3d > 0;
  const auto t0 = std::chrono::steady_clock::now();
  const nglib::Ng_Result r = nglib::Ng_GenerateVolumeMesh(mesh, &mp);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (r != nglib::NG_OK) {
    std::fprintf(stderr, "nglib_driver: Ng_GenerateVolumeMesh failed (%d)\n", static_cast<int>(r));
    return 1;
  }
  geometry::TetMesh out;
  const int np = nglib::Ng_GetNP(mesh), ne = nglib::Ng_GetNE(mesh);
  for (int i = 1; i <= np; ++i) {
    double x[3];
    nglib::Ng_GetPoint(mesh, i, x);
    out.points.push_back({x[0], x[1], x[2]});
  }
  for (int i = 1; i <= ne; ++i) {
    int pi[10];
    nglib::Ng_GetVolumeElement(mesh, i, pi);
    geometry::Tet t{pi[0] - 1, pi[1] - 1, pi[2] - 1, pi[3] - 1};
    // Netgen's tets are negatively oriented in our convention.
    std::swap(t[1], t[2]);
    out.tets.push_back(t);
    out.region.push_back(0);
  }
  geometry::write_medit_volume(out, argv[2]);
  std::printf("netgen tets=%d points=%d seconds=%.4f\n", ne, np, seconds);
  nglib::Ng_DeleteMesh(mesh);
  nglib::Ng_Exit();
  return 0;
}
