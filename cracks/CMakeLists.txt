crackmesh_library(cracks
  src/crack_spec.cpp
  src/crack_mesh.cpp
  src/insert.cpp
  src/breaking.cpp
  src/surface_crack.cpp
  src/surface_chart.cpp
  src/extend.cpp
  src/mouth_recut.cpp
)
target_link_libraries(cracks PUBLIC geometry surface PRIVATE CGAL::CGAL)
target_include_directories(cracks PRIVATE ${PROJECT_SOURCE_DIR}/geometry/private)

# crackmesh::fracture: stress-intensity factors (CalculiX, displacement correlation) and
# crack growth laws, on geometry types only.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
crackmesh_library(fracture
  src/fracture/sif.cpp
  src/fracture/growth.cpp
)
target_link_libraries(fracture PUBLIC geometry PRIVATE Eigen3::Eigen)
