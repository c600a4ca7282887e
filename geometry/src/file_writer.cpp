#include "file_writer.h"

#include <cerrno>
#include <cstring>
#include <random>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/stop.h"

namespace crackmesh::geometry::io_detail {
namespace {

[[noreturn]] void fail(const std::filesystem::path& p, const std::string& what) {
  throw Error(ErrorCode::FileWrite, p.string() + ": " + what);
}

}  // namespace

FileWriter::FileWriter(const std::filesystem::path& target, bool binary) : target_(target) {
  const std::filesystem::path dir = target.has_parent_path() ? target.parent_path() : ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) fail(target, "directory " + dir.string() + " does not exist");
  std::random_device rd;
  temp_ = target;
  temp_ += ".tmp" + std::to_string(rd() % 1000000);
  file_ = std::fopen(temp_.c_str(), binary ? "wb" : "w");
  if (!file_) fail(target, std::string("cannot open for writing: ") + std::strerror(errno));
  buffer_.reserve(1u << 21);
}

FileWriter::~FileWriter() {
  if (file_) std::fclose(file_);
  if (!committed_) {
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void FileWriter::flush() {
  check_stop();  // a stop while writing leaves no file (the temporary goes with the writer)
  if (buffer_.empty()) return;
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size())
    fail(target_, std::string("write failed: ") + std::strerror(errno));
  buffer_.clear();
}

void FileWriter::commit() {
  flush();
  const int rc = std::fclose(file_);
  file_ = nullptr;
  if (rc != 0) fail(target_, std::string("write failed: ") + std::strerror(errno));
  std::error_code ec;
  std::filesystem::rename(temp_, target_, ec);
  if (ec) fail(target_, "cannot rename the temporary file into place: " + ec.message());
  committed_ = true;
}

}  // namespace crackmesh::geometry::io_detail
