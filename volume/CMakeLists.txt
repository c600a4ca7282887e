crackmesh_library(volume
  src/validate.cpp
  src/size_field.cpp
  src/aabb_tree.cpp
  src/input_check.cpp
  src/front_mesher.cpp
  src/advancing_front.cpp
  src/backtracking.cpp
  src/kernel_point.cpp
  src/improver.cpp
  src/smoothing.cpp
  src/bad_tets.cpp
  src/edge_removal.cpp
  src/cavity_refill.cpp
  src/point_removal.cpp
  src/zone.cpp
)
target_link_libraries(volume PUBLIC geometry)
