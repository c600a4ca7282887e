// Writes a procedural sample surface: make_surface KIND OUT [resolution]
//   KIND: box, sphere, torus, cube_void, hollow_sphere, two_boxes, plate, graded (closed), or
//   bent_crack (an open crack surface: samples/cracks/bent_semi_ellipse.obj is
//   `make_surface bent_crack samples/cracks/bent_semi_ellipse.obj 16`)
#include <cstdlib>
#include <iostream>
#include <string>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "surfaces.h"

using namespace crackmesh;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: make_surface box|sphere|torus|cube_void|hollow_sphere|two_boxes|plate|graded|bent_crack OUT "
                 "[resolution]\n";
    return 2;
  }
  const std::string kind = argv[1];
  const int n = argc > 3 ? std::atoi(argv[3]) : 8;
  geometry::SurfaceMesh s;
  if (kind == "box") {
    s = samples::box_surface({1, 1, 1}, n, n, n);
  } else if (kind == "sphere") {
    s = samples::sphere_surface({0, 0, 0}, 1.0, n);
  } else if (kind == "torus") {
    s = samples::torus_surface(1.0, 0.35, 4 * n, static_cast<int>(4 * n * 0.35) + 3);
  } else if (kind == "cube_void") {
    s = samples::box_surface({1, 1, 1}, n, n, n);
    auto c = samples::cylinder_surface({0.3, 0.25, 0.3}, {0.4, 0.5, 0.4}, 0.12, 0.55, std::max(8, 3 * n));
    samples::flip(c);
    samples::append(s, c, 6);
  } else if (kind == "hollow_sphere") {
    s = samples::sphere_surface({0, 0, 0}, 1.0, n);
    auto inner = samples::sphere_surface({0, 0, 0}, 0.5, n > 0 ? n - 1 : 0);
    samples::flip(inner);
    samples::append(s, inner, 1);
  } else if (kind == "two_boxes") {
    s = samples::box_surface({1, 1, 1}, n, n, n);
    auto b = samples::box_surface({1, 1, 1}, n, n, n);
    for (auto& p : b.points) p.x += 1.5;
    samples::append(s, b, 6);
  } else if (kind == "plate") {
    s = samples::box_surface({20, 20, 1}, 20 * n / 4, 20 * n / 4, std::max(1, n / 4));
  } else if (kind == "graded") {
    s = samples::box_surface({1, 1, 1}, n, n, n, 100.0);
  } else if (kind == "bent_crack") {
    // For a 100 x 100 x 10 plate: centred on its top face, 3.9 deep, 10 long, bent by 0.5.
    s = samples::bent_ellipse_crack(50, 0.02, 50, 10, 5, 3.9, n, 8 * n);
  } else {
    std::cerr << "make_surface: unknown kind " << kind << '\n';
    return 2;
  }
  try {
    geometry::write_surface(s, argv[2]);
  } catch (const geometry::Error& e) {
    std::cerr << "make_surface: " << e.what() << '\n';
    return 1;
  }
  std::cout << "wrote " << argv[2] << " (" << s.triangles.size() << " triangles)\n";
  return 0;
}
