// Format dispatch by file extension.
#include "crackmesh/geometry/io.h"

#include "crackmesh/geometry/error.h"
#include "file_writer.h"
#include "io_common.h"

namespace crackmesh::geometry {
namespace {

[[noreturn]] void unsupported(const std::filesystem::path& path, const char* kind, const char* list) {
  throw Error(ErrorCode::UnsupportedFormat, path.string() + ": unknown " + std::string(kind) + " format \"" +
                                                path.extension().string() + "\" (expected " + list + ")");
}

constexpr const char* SURFACE_LIST = ".stl, .obj, .off or .mesh";
constexpr const char* VOLUME_LIST = ".msh, .vtu, .inp or .mesh";

}  // namespace

bool is_surface_format(const std::filesystem::path& path) {
  const std::string e = io_detail::extension_of(path);
  return e == ".stl" || e == ".obj" || e == ".off" || e == ".mesh";
}

bool is_volume_format(const std::filesystem::path& path) {
  const std::string e = io_detail::extension_of(path);
  return e == ".msh" || e == ".vtu" || e == ".inp" || e == ".mesh";
}

void write_text(const std::filesystem::path& path, std::string_view text) {
  io_detail::FileWriter out(path);
  out << text;
  out.commit();
}

bool has_tetrahedra(const std::filesystem::path& path) {
  if (io_detail::extension_of(path) != ".mesh") return is_volume_format(path);
  try {
    read_medit_volume(path);
    return true;
  } catch (const Error& e) {
    if (std::string_view(e.what()).ends_with(": contains no tetrahedra")) return false;
    throw;
  }
}

SurfaceMesh read_surface(const std::filesystem::path& path) {
  const std::string e = io_detail::extension_of(path);
  if (e == ".stl") return read_stl(path);
  if (e == ".obj") return read_obj(path);
  if (e == ".off") return read_off(path);
  if (e == ".mesh") return read_medit_surface(path);
  unsupported(path, "surface", SURFACE_LIST);
}

void write_surface(const SurfaceMesh& mesh, const std::filesystem::path& path, StlEncoding stl_encoding) {
  const std::string e = io_detail::extension_of(path);
  if (e == ".stl") return write_stl(mesh, path, stl_encoding);
  if (e == ".obj") return write_obj(mesh, path);
  if (e == ".off") return write_off(mesh, path);
  if (e == ".mesh") return write_medit_surface(mesh, path);
  unsupported(path, "surface", SURFACE_LIST);
}

TetMesh read_volume(const std::filesystem::path& path) {
  const std::string e = io_detail::extension_of(path);
  if (e == ".msh") return read_msh(path);
  if (e == ".vtu") return read_vtu(path);
  if (e == ".inp") return read_inp(path);
  if (e == ".mesh") return read_medit_volume(path);
  unsupported(path, "volume", VOLUME_LIST);
}

void write_volume(const TetMesh& mesh, const std::filesystem::path& path) {
  const std::string e = io_detail::extension_of(path);
  if (e == ".msh") return write_msh(mesh, path);
  if (e == ".vtu") return write_vtu(mesh, path);
  if (e == ".inp") return write_inp(mesh, path);
  if (e == ".mesh") return write_medit_volume(mesh, path);
  unsupported(path, "volume", VOLUME_LIST);
}

}  // namespace crackmesh::geometry
