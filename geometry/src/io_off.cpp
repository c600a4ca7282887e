// Object File Format: "OFF", counts, vertices, faces ("3 i j k", trailing colour values
// ignored). OFF has no patches.
#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "file_writer.h"
#include "io_common.h"
#include "text_reader.h"

namespace crackmesh::geometry {

SurfaceMesh read_off(const std::filesystem::path& path) {
  std::string data = io_detail::read_file(path);
  if (data.empty()) throw Error(ErrorCode::FileFormat, path.string() + ": empty file");
  io_detail::TextReader in(path, std::move(data), '#');
  const std::string_view magic = in.expect("the OFF header");
  if (magic != "OFF") in.fail("expected the header \"OFF\", got " + io_detail::quoted(magic));
  const std::int64_t nv = in.expect_int_in("the vertex count", 0, INT32_MAX);
  const std::int64_t nf = in.expect_int_in("the face count", 0, INT32_MAX);
  in.expect_int("the edge count");
  in.skip_line();
  SurfaceMesh mesh;
  mesh.points.reserve(in.room_for(nv, 6));  // "0 0 0\n"
  for (std::int64_t v = 0; v < nv; ++v) {
    mesh.points.push_back(
        in.expect_point("vertex " + std::to_string(v) + " (the header declares " + std::to_string(nv) + ")"));
    in.skip_line();
  }
  mesh.triangles.reserve(in.room_for(nf, 8));  // "3 0 0 0\n"
  for (std::int64_t f = 0; f < nf; ++f) {
    const std::string face = "face " + std::to_string(f);
    const std::int64_t n = in.expect_int(face + " vertex count (the header declares " + std::to_string(nf) + " faces)");
    if (n != 3) in.fail(face + " has " + std::to_string(n) + " vertices; only triangles are supported");
    Triangle tri;
    for (int k = 0; k < 3; ++k) tri[k] = static_cast<Index>(in.expect_int_in(face + " vertex index", 0, nv - 1));
    in.skip_line();
    mesh.triangles.push_back(tri);
  }
  if (!in.at_end()) {
    in.next();
    in.fail("unexpected content after the " + std::to_string(nf) + " faces the header declares");
  }
  mesh.patch.assign(mesh.triangles.size(), 0);
  io_detail::check_indices(path.string(), mesh.nb_points(), mesh.triangles);
  return mesh;
}

void write_off(const SurfaceMesh& mesh, const std::filesystem::path& path) {
  io_detail::FileWriter out(path);
  out << "OFF\n" << mesh.points.size() << ' ' << mesh.triangles.size() << " 0\n";
  for (const Vec3& p : mesh.points) out << p.x << ' ' << p.y << ' ' << p.z << '\n';
  for (const Triangle& t : mesh.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  out.commit();
}

}  // namespace crackmesh::geometry
