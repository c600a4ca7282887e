// Bad input: every malformed file gives one Error naming the file and the line or
// record, never a crash and never a partial mesh.
#include <gtest/gtest.h>

#include <cstring>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "test_support.h"

using namespace crackmesh::geometry;
using crackmesh::test::TempDir;
using crackmesh::test::write_text;

namespace {

// Reads `text` as a file named `name` and returns the error message ("" if none).
template <class Reader>
std::string error_of(const TempDir& dir, const std::string& name, const std::string& text, Reader read,
                     ErrorCode expected = ErrorCode::FileFormat) {
  const auto path = dir / name;
  write_text(path, text);
  try {
    read(path);
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), expected) << e.what();
    return e.what();
  }
  return "";
}

std::string surface_error(const TempDir& d, const std::string& name, const std::string& text) {
  return error_of(d, name, text, [](const auto& p) { return read_surface(p); });
}
std::string volume_error(const TempDir& d, const std::string& name, const std::string& text,
                         ErrorCode expected = ErrorCode::FileFormat) {
  return error_of(d, name, text, [](const auto& p) { return read_volume(p); }, expected);
}

// "path:line: ..." with the given line.
::testing::AssertionResult names_line(const std::string& message, const TempDir& d, const std::string& name, int line) {
  const std::string prefix = (d / name).string() + ":" + std::to_string(line) + ": ";
  if (message.rfind(prefix, 0) == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "expected \"" << prefix << "...\", got \"" << message << "\"";
}

const std::string OFF_OK = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

std::string binary_stl(std::uint32_t declared, std::uint32_t actual, float bad = 0.0f) {
  std::string s(80, ' ');
  s.append(reinterpret_cast<const char*>(&declared), 4);
  for (std::uint32_t t = 0; t < actual; ++t) {
    float v[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, bad};
    s.append(reinterpret_cast<const char*>(v), sizeof v);
    s.append(2, '\0');
  }
  return s;
}

}  // namespace

TEST(BadInput, MissingFile) {
  TempDir d;
  try {
    read_surface(d / "nope.stl");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::FileNotFound);
    EXPECT_NE(std::string(e.what()).find("nope.stl"), std::string::npos);
  }
}

TEST(BadInput, EmptyFiles) {
  TempDir d;
  for (const std::string name : {"e.stl", "e.obj", "e.off", "e.mesh"})
    EXPECT_NE(surface_error(d, name, "").find("empty file"), std::string::npos) << name;
  for (const std::string name : {"e.msh", "e.vtu", "e.inp"})
    EXPECT_NE(volume_error(d, name, "").find("empty file"), std::string::npos) << name;
}

TEST(BadInput, UnknownExtension) {
  TempDir d;
  EXPECT_NE(error_of(d, "x.ply", "ply", [](const auto& p) { return read_surface(p); }, ErrorCode::UnsupportedFormat)
                .find("unknown surface format \".ply\""),
            std::string::npos);
}

TEST(BadInput, TruncatedBinaryStl) {
  TempDir d;
  std::string s = binary_stl(3, 3);
  s.resize(s.size() - 20);
  const std::string m = surface_error(d, "t.stl", s);
  EXPECT_NE(m.find("truncated binary STL"), std::string::npos) << m;
  EXPECT_NE(m.find("triangle record 2 is incomplete"), std::string::npos) << m;
  EXPECT_NE(surface_error(d, "h.stl", std::string(40, 'x')).find("the header alone needs 84"), std::string::npos);
}

TEST(BadInput, BinaryStlNaN) {
  TempDir d;
  const std::string m = surface_error(d, "n.stl", binary_stl(2, 2, std::nanf("")));
  EXPECT_NE(m.find("triangle record 0 vertex 2 has a non-finite coordinate"), std::string::npos) << m;
}

TEST(BadInput, AsciiStl) {
  TempDir d;
  const std::string head = "solid x\nfacet normal 0 0 1\n outer loop\n";
  EXPECT_TRUE(names_line(surface_error(d, "a.stl", head + "  vertex 0 0 abc\n"), d, "a.stl", 4));
  EXPECT_TRUE(names_line(surface_error(d, "b.stl", head + "  vertex 0 0 nan\n"), d, "b.stl", 4));
  EXPECT_TRUE(names_line(surface_error(d, "c.stl", head + "  vertex 0 0 0\n  vertex 1 0 0\n"), d, "c.stl", 5));
}

TEST(BadInput, Off) {
  TempDir d;
  EXPECT_TRUE(names_line(surface_error(d, "a.off", "OFX\n"), d, "a.off", 1));
  // Wrong counts: the header declares more faces than there are.
  std::string m = surface_error(d, "b.off", "OFF\n4 5 0\n" + OFF_OK.substr(10));
  EXPECT_TRUE(names_line(m, d, "b.off", 10));
  EXPECT_NE(m.find("the header declares 5 faces"), std::string::npos) << m;
  // More content than declared.
  m = surface_error(d, "c.off", "OFF\n4 3 0\n" + OFF_OK.substr(10));
  EXPECT_NE(m.find("unexpected content after the 3 faces"), std::string::npos) << m;
  // Non-numeric coordinate, NaN, index out of range, a quad.
  EXPECT_TRUE(names_line(surface_error(d, "d.off", "OFF\n4 4 0\n0 0 0\n1 x 0\n"), d, "d.off", 4));
  m = surface_error(d, "e.off", "OFF\n4 4 0\n0 0 0\n1 nan 0\n");
  EXPECT_NE(m.find("vertex 1 (the header declares 4) y is not a finite number"), std::string::npos) << m;
  m = surface_error(d, "f.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 9\n");
  EXPECT_TRUE(names_line(m, d, "f.off", 7));
  EXPECT_NE(m.find("is 9, out of range [0, 3]"), std::string::npos) << m;
  EXPECT_NE(surface_error(d, "g.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n4 0 1 2 3\n")
                .find("face 0 has 4 vertices; only triangles are supported"),
            std::string::npos);
}

// Found by fuzzing (scripts/fuzz.sh off): a header declaring 432 million vertices made the
// reader reserve 10 GB before reading any. What a header declares is reserved only as far
// as the file can hold it; the reading fails where the file ends.
TEST(BadInput, CountsTheFileCannotHold) {
  TempDir d;
  std::string m = surface_error(d, "h.off", "OFF 000000000000000432033480 1 0\n0 0 0\n");
  EXPECT_EQ(m, (d / "h.off").string() + ":2: unexpected end of file, expected vertex 1 (the header declares 432033480) x");
  m = surface_error(d, "i.mesh", "MeshVersionFormatted 1\nDimension 3\nVertices 99999999\n0 0 0 0\n");
  EXPECT_NE(m.find("vertex 2 of 99999999"), std::string::npos) << m;
  m = volume_error(d, "j.msh", "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 2000000000 1 2000000000\n");
  EXPECT_NE(m.find("j.msh:"), std::string::npos) << m;
}

TEST(BadInput, Obj) {
  TempDir d;
  EXPECT_TRUE(names_line(surface_error(d, "a.obj", "v 0 0 0\nv 1 0 0\nv 0 1 zz\n"), d, "a.obj", 3));
  EXPECT_TRUE(names_line(surface_error(d, "b.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"), d, "b.obj", 4));
  EXPECT_TRUE(names_line(surface_error(d, "c.obj", "v 0 0 0\nv inf 0 0\n"), d, "c.obj", 2));
  EXPECT_NE(surface_error(d, "e.obj", "v 0 0 0\n").find("contains no triangles"), std::string::npos);
}

TEST(BadInput, Medit) {
  TempDir d;
  const std::string head = "MeshVersionFormatted 2\nDimension 3\n";
  std::string m = surface_error(d, "a.mesh", head + "Vertices\n3\n0 0 0 0\n1 0 0 0\n");
  EXPECT_NE(m.find("unexpected end of file"), std::string::npos) << m;
  m = surface_error(d, "b.mesh", head + "Vertices\n3\n0 0 0 0\n1 0 0 0\n0 1 0 0\nTriangles\n1\n1 2 4 0\nEnd\n");
  EXPECT_TRUE(names_line(m, d, "b.mesh", 10));
  EXPECT_NE(m.find("out of range [1, 3]"), std::string::npos) << m;
  EXPECT_TRUE(names_line(surface_error(d, "c.mesh", head + "Vertices\n1\n0 nan 0 0\n"), d, "c.mesh", 5));
  EXPECT_TRUE(names_line(surface_error(d, "e.mesh", head + "Bogus\n1\n"), d, "e.mesh", 3));
  EXPECT_NE(volume_error(d, "f.mesh", head + "Vertices\n1\n0 0 0 0\nEnd\n").find("contains no tetrahedra"),
            std::string::npos);
}

TEST(BadInput, Msh) {
  TempDir d;
  const std::string fmt = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  const std::string nodes = "$Nodes\n1 4 1 4\n3 1 0 4\n1\n2\n3\n4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n$EndNodes\n";
  EXPECT_TRUE(names_line(volume_error(d, "a.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n",
                                      ErrorCode::UnsupportedFormat),
                         d, "a.msh", 2));
  std::string m = volume_error(d, "b.msh", fmt + "$Nodes\n1 4 1 4\n3 1 0 4\n1\n2\n3\n4\n0 0 0\n1 0 0\n0 1 0\n$EndNodes\n");
  EXPECT_TRUE(names_line(m, d, "b.msh", 14)) << m;
  m = volume_error(d, "c.msh", fmt + "$Nodes\n1 4 1 4\n3 1 0 4\n1\n2\n3\n4\n0 0 0\n1 0 0\n0 1 0\n0 0 nan\n$EndNodes\n");
  EXPECT_TRUE(names_line(m, d, "c.msh", 14)) << m;
  m = volume_error(d, "e.msh", fmt + nodes + "$Elements\n1 1 1 1\n3 1 4 1\n1 1 2 3 7\n$EndElements\n");
  EXPECT_TRUE(names_line(m, d, "e.msh", 19)) << m;
  EXPECT_NE(m.find("uses node 7, which $Nodes does not define"), std::string::npos) << m;
  m = volume_error(d, "f.msh", fmt + nodes + "$Elements\n1 2 1 2\n3 1 4 1\n1 1 2 3 4\n$EndElements\n");
  EXPECT_NE(m.find("declares 2 elements but its blocks hold 1"), std::string::npos) << m;
  m = volume_error(d, "g.msh", fmt + nodes + "$Elements\n1 1 1 1\n3 1 4 1\n1 1 2 x 4\n$EndElements\n");
  EXPECT_TRUE(names_line(m, d, "g.msh", 19)) << m;
}

TEST(BadInput, Inp) {
  TempDir d;
  const std::string nodes = "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n3, 0, 1, 0\n4, 0, 0, 1\n";
  std::string m = volume_error(d, "a.inp", nodes + "*ELEMENT, TYPE=C3D4\n1, 1, 2, 3, 9\n");
  EXPECT_TRUE(names_line(m, d, "a.inp", 7)) << m;
  EXPECT_TRUE(names_line(volume_error(d, "b.inp", "*NODE\n1, 0, zero, 0\n"), d, "b.inp", 2));
  EXPECT_TRUE(names_line(volume_error(d, "c.inp", "*NODE\n1, 0, nan, 0\n"), d, "c.inp", 2));
  EXPECT_TRUE(names_line(volume_error(d, "e.inp", nodes + "*ELEMENT, TYPE=C3D8\n", ErrorCode::UnsupportedFormat), d,
                         "e.inp", 6));
  m = volume_error(d, "f.inp", nodes + "*ELEMENT, TYPE=C3D4\n1, 1, 2, 3, 4\n*SURFACE, NAME=s\n1, S7\n");
  EXPECT_TRUE(names_line(m, d, "f.inp", 9)) << m;
}

TEST(BadInput, Vtu) {
  TempDir d;
  EXPECT_TRUE(names_line(volume_error(d, "a.vtu", "<VTKFile type=\"UnstructuredGrid\">\n<Unstr"), d, "a.vtu", 2));
  const std::string grid =
      "<VTKFile type=\"UnstructuredGrid\"><UnstructuredGrid><Piece NumberOfPoints=\"4\" NumberOfCells=\"1\">"
      "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0 1 0 0 0 1 0 0 0 1"
      "</DataArray></Points><Cells>"
      "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">0 1 2 CONN</DataArray>"
      "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">4</DataArray>"
      "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">10</DataArray>"
      "</Cells></Piece></UnstructuredGrid></VTKFile>\n";
  auto with = [&](const std::string& conn) { return std::string(grid).replace(grid.find("CONN"), 4, conn); };
  EXPECT_EQ(volume_error(d, "ok.vtu", with("3")), "");
  EXPECT_NE(volume_error(d, "b.vtu", with("4")).find("uses point 4, out of range [0, 3]"), std::string::npos);
  EXPECT_NE(volume_error(d, "c.vtu", with("q")).find("expected a number, got \"q\""), std::string::npos);
}
