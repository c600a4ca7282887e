// Writes the structured box sample: make_box_mesh OUT.(msh|vtu|inp|mesh) [n] [jitter]
#include <cstdlib>
#include <iostream>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "structured_box.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: make_box_mesh OUT.(msh|vtu|inp|mesh) [cells per axis] [jitter]\n";
    return 2;
  }
  crackmesh::samples::BoxParams p;
  p.nx = p.ny = p.nz = argc > 2 ? std::atoi(argv[2]) : 6;
  p.jitter = argc > 3 ? std::atof(argv[3]) : 0.12;
  p.size = {2.0, 1.0, 1.0};
  p.nx *= 2;
  try {
    const auto mesh = crackmesh::samples::structured_box(p);
    crackmesh::geometry::write_volume(mesh, argv[1]);
    std::cout << "wrote " << argv[1] << " (" << mesh.tets.size() << " tets)\n";
  } catch (const crackmesh::geometry::Error& e) {
    std::cerr << "make_box_mesh: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
