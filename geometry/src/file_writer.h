// Private: buffered output to a temporary file, renamed onto the target on commit().
// Destroying an uncommitted writer removes the temporary file, so a failed write leaves
// nothing behind. Numbers are formatted with std::to_chars (shortest exact round trip).
#pragma once

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

namespace crackmesh::geometry::io_detail {

class FileWriter {
 public:
  explicit FileWriter(const std::filesystem::path& target, bool binary = false);
  ~FileWriter();
  FileWriter(const FileWriter&) = delete;
  FileWriter& operator=(const FileWriter&) = delete;

  FileWriter& operator<<(std::string_view s) {
    buffer_.append(s);
    maybe_flush();
    return *this;
  }
  FileWriter& operator<<(char c) {
    buffer_.push_back(c);
    maybe_flush();
    return *this;
  }
  FileWriter& operator<<(double v) {
    char tmp[32];
    const auto res = std::to_chars(tmp, tmp + sizeof tmp, v);
    buffer_.append(tmp, res.ptr);
    maybe_flush();
    return *this;
  }
  FileWriter& operator<<(std::int64_t v) {
    char tmp[24];
    const auto res = std::to_chars(tmp, tmp + sizeof tmp, v);
    buffer_.append(tmp, res.ptr);
    maybe_flush();
    return *this;
  }
  FileWriter& operator<<(int v) { return *this << static_cast<std::int64_t>(v); }
  FileWriter& operator<<(std::size_t v) { return *this << static_cast<std::int64_t>(v); }
  void write_bytes(const void* data, std::size_t n) {
    buffer_.append(static_cast<const char*>(data), n);
    maybe_flush();
  }

  // Flushes, closes and renames onto the target; throws Error{FileWrite} on failure.
  void commit();

 private:
  void maybe_flush() {
    if (buffer_.size() >= (1u << 20)) flush();
  }
  void flush();

  std::filesystem::path target_;
  std::filesystem::path temp_;
  std::FILE* file_ = nullptr;
  std::string buffer_;
  bool committed_ = false;
};

}  // namespace crackmesh::geometry::io_detail
