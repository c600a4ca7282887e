// Shared helpers for the test suites: temporary folders, running commands, and the
// mesh comparisons the round-trip tests use.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <optional>
#include <cstdlib>
#include <cstring>
#include <sys/wait.h>
#include <unistd.h>

#include "crackmesh/geometry/mesh.h"

namespace crackmesh::test {

namespace fs = std::filesystem;

// A fresh folder under the system temp dir, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string("crackmesh_") + (info ? info->test_suite_name() : "t") + "_" +
                       (info ? info->name() : "x") + "_" + std::to_string(::getpid()) + "_" +
                       std::to_string(serial()++);  // (two in one test are two folders)
    std::replace(name.begin(), name.end(), '/', '_');
    path_ = fs::temp_directory_path() / name;
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  fs::path operator/(const std::string& name) const { return path_ / name; }
  static int& serial() {
    static int next = 0;
    return next;
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

inline void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

inline std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs a shell command, capturing its output.
inline CommandResult run_command(const std::string& command) {
  CommandResult r;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) r.output.append(buffer, n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline bool has_python_module(const std::string& module) {
  return run_command("/usr/bin/python3 -c 'import " + module + "'").exit_code == 0;
}

// The benchmark surfaces of shared/tools/make_corpus.py at their small size, made once per
// test program in a temporary folder; empty when the tool or gmsh's python module is absent.
inline std::optional<fs::path> small_corpus() {
  static const std::optional<fs::path> dir = []() -> std::optional<fs::path> {
    const std::string tool = std::string(CRACKMESH_SHARED_DIR) + "/tools/make_corpus.py";
    if (!fs::exists(tool)) return std::nullopt;
    const fs::path out = fs::temp_directory_path() / ("crackmesh_corpus_" + std::to_string(::getpid()));
    if (run_command("/usr/bin/python3 " + tool + " " + out.string() + " --res s").exit_code != 0) return std::nullopt;
    std::atexit([] { std::error_code ec; fs::remove_all(fs::temp_directory_path() / ("crackmesh_corpus_" + std::to_string(::getpid())), ec); });
    return out;
  }();
  return dir;
}

// Boundary triangles in a canonical form: each rotated to start at its smallest id
// (winding kept), sorted with its patch.
inline std::vector<std::array<geometry::Index, 4>> canonical_boundary(const geometry::TetMesh& m) {
  std::vector<std::array<geometry::Index, 4>> out;
  for (std::size_t t = 0; t < m.boundary.size(); ++t) {
    auto f = m.boundary[t];
    while (f[0] > f[1] || f[0] > f[2]) f = {f[1], f[2], f[0]};
    out.push_back({m.boundary_patch[t], f[0], f[1], f[2]});
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Points compared bit for bit.
inline bool same_points(const std::vector<geometry::Vec3>& a, const std::vector<geometry::Vec3>& b) {
  if (a.size() != b.size()) return false;
  return std::memcmp(a.data(), b.data(), a.size() * sizeof(geometry::Vec3)) == 0;
}

}  // namespace crackmesh::test
