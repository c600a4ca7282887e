crackmesh_library(cracks
  src/crack_spec.cpp
)
target_link_libraries(cracks PUBLIC geometry surface)
