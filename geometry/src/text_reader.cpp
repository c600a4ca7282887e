#include "text_reader.h"

#include <algorithm>
#include <fstream>
#include <sstream>

namespace crackmesh::geometry::io_detail {

std::string read_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error(ErrorCode::FileNotFound, path.string() + ": no such file");
  if (std::filesystem::is_directory(path, ec))
    throw Error(ErrorCode::FileNotFound, path.string() + ": is a directory, not a mesh file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::FileNotFound, path.string() + ": cannot open for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return std::move(ss).str();
}

std::string quoted(std::string_view token) {
  std::string s(token.substr(0, 40));
  if (token.size() > 40) s += "...";
  return "\"" + s + "\"";
}

void TextReader::skip_space() {
  while (pos_ < text_.size()) {
    const char ch = text_[pos_];
    if (ch == '\n') {
      ++line_;
      ++pos_;
    } else if (ch == ' ' || ch == '\t' || ch == '\r' || ch == '\f' || ch == '\v') {
      ++pos_;
    } else if (comment_ != '\0' && ch == comment_) {
      while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    } else {
      break;
    }
  }
}

std::string_view TextReader::next() {
  skip_space();
  // At the end of the file, errors point at the last line that had content.
  token_line_ = pos_ < text_.size() ? line_ : last_token_line_;
  const std::size_t start = pos_;
  while (pos_ < text_.size()) {
    const char ch = text_[pos_];
    if (ch == ' ' || ch == '\t' || ch == '\n' || ch == '\r' || ch == '\f' || ch == '\v') break;
    if (comment_ != '\0' && ch == comment_) break;
    ++pos_;
  }
  if (pos_ > start) last_token_line_ = token_line_;
  return std::string_view(text_).substr(start, pos_ - start);
}

std::string_view TextReader::peek() {
  const std::size_t pos = pos_;
  const int line = line_, token_line = token_line_, last = last_token_line_;
  const std::string_view t = next();
  pos_ = pos;
  line_ = line;
  token_line_ = token_line;
  last_token_line_ = last;
  return t;
}

bool TextReader::at_end() {
  skip_space();
  return pos_ >= text_.size();
}

void TextReader::skip_line() {
  while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
}

std::string_view TextReader::rest_of_line() {
  while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
  const std::size_t start = pos_;
  while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  std::size_t end = pos_;
  while (end > start && (text_[end - 1] == '\r' || text_[end - 1] == ' ' || text_[end - 1] == '\t')) --end;
  token_line_ = line_;
  return std::string_view(text_).substr(start, end - start);
}

std::string_view TextReader::expect(std::string_view what) {
  const std::string_view t = next();
  if (t.empty()) fail("unexpected end of file, expected " + std::string(what));
  return t;
}

std::int64_t TextReader::expect_int(std::string_view what) {
  const std::string_view t = expect(what);
  std::int64_t value = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (ec != std::errc() || end != t.data() + t.size())
    fail("expected an integer for " + std::string(what) + ", got " + quoted(t));
  return value;
}

std::int64_t TextReader::expect_int_in(std::string_view what, std::int64_t lo, std::int64_t hi) {
  const std::int64_t v = expect_int(what);
  if (v < lo || v > hi)
    fail(std::string(what) + " is " + std::to_string(v) + ", out of range [" + std::to_string(lo) + ", " +
         std::to_string(hi) + "]");
  return v;
}

std::size_t TextReader::room_for(std::int64_t n, std::size_t bytes_each) const {
  const std::size_t fits = (text_.size() - pos_) / std::max<std::size_t>(bytes_each, 1);
  return n < 0 ? 0 : std::min(static_cast<std::size_t>(n), fits);
}

double TextReader::expect_double(std::string_view what) {
  std::string_view t = expect(what);
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (ec == std::errc::result_out_of_range) fail(std::string(what) + " is out of the range of a double: " + quoted(t));
  if (ec != std::errc() || end != t.data() + t.size())
    fail("expected a number for " + std::string(what) + ", got " + quoted(t));
  return value;
}

double TextReader::expect_finite(std::string_view what) {
  const double v = expect_double(what);
  if (!std::isfinite(v)) fail(std::string(what) + " is not a finite number");
  return v;
}

Vec3 TextReader::expect_point(std::string_view what) {
  const std::string w(what);
  const double x = expect_finite(w + " x");
  const double y = expect_finite(w + " y");
  const double z = expect_finite(w + " z");
  return {x, y, z};
}

void TextReader::fail(const std::string& message) const { fail_at(token_line_, message); }

void TextReader::fail_at(int line, const std::string& message) const {
  throw Error(ErrorCode::FileFormat, path_ + ":" + std::to_string(line) + ": " + message);
}

}  // namespace crackmesh::geometry::io_detail
