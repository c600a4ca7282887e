add_library(geometry
  src/mesh.cpp
  src/predicates.cpp
  src/intersect.cpp
  src/quality.cpp
  src/surface_check.cpp
  src/text_reader.cpp
  src/file_writer.cpp
  src/io_common.cpp
  src/io.cpp
  src/io_stl.cpp
  src/io_obj.cpp
  src/io_off.cpp
  src/io_medit.cpp
  src/io_msh.cpp
  src/io_vtu.cpp
  src/io_inp.cpp
)
add_library(crackmesh::geometry ALIAS geometry)
target_include_directories(geometry
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE src)
target_link_libraries(geometry PRIVATE CGAL::CGAL pugixml::pugixml)
set_target_properties(geometry PROPERTIES OUTPUT_NAME crackmesh_geometry POSITION_INDEPENDENT_CODE ON)
