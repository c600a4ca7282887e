crackmesh_library(cracks
  src/crack_spec.cpp
  src/crack_mesh.cpp
  src/insert.cpp
  src/breaking.cpp
  src/surface_crack.cpp
  src/surface_chart.cpp
  src/extend.cpp
)
target_link_libraries(cracks PUBLIC geometry surface PRIVATE CGAL::CGAL)
