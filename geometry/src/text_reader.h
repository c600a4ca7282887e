// Private: a whitespace tokenizer over a whole text file, with line numbers for errors.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/vec3.h"

namespace crackmesh::geometry::io_detail {

// Reads the whole file; throws FileNotFound when it cannot be opened.
std::string read_file(const std::filesystem::path& path);

class TextReader {
 public:
  // `comment` starts a comment running to the end of the line ('\0' for none).
  TextReader(const std::filesystem::path& path, std::string text, char comment = '#')
      : path_(path.string()), text_(std::move(text)), comment_(comment) {}

  // Next token, or an empty view at the end of the file.
  std::string_view next();
  // Next token; FileFormat error naming `what` at the end of the file.
  std::string_view expect(std::string_view what);
  // Next token without consuming it.
  std::string_view peek();
  // Skips the rest of the current line.
  void skip_line();
  // The rest of the current line (trimmed), consumed.
  std::string_view rest_of_line();
  bool at_end();

  std::int64_t expect_int(std::string_view what);
  // An integer in [lo, hi].
  std::int64_t expect_int_in(std::string_view what, std::int64_t lo, std::int64_t hi);
  // How many of `n` items, each written in at least `bytes_each` bytes, the rest of the file
  // can hold: what to reserve for a count a header declares (a header may lie; the reading
  // then fails where the file ends, naming the line).
  std::size_t room_for(std::int64_t n, std::size_t bytes_each) const;
  double expect_double(std::string_view what);       // any value, NaN included
  double expect_finite(std::string_view what);       // a finite value
  Vec3 expect_point(std::string_view what);          // three finite values

  int line() const { return token_line_; }
  [[noreturn]] void fail(const std::string& message) const;
  [[noreturn]] void fail_at(int line, const std::string& message) const;
  const std::string& path() const { return path_; }

 private:
  void skip_space();

  std::string path_;
  std::string text_;
  char comment_;
  std::size_t pos_ = 0;
  int line_ = 1;        // line of pos_
  int token_line_ = 1;  // line of the last token returned
  int last_token_line_ = 1;  // line of the last non-empty token
};

std::string quoted(std::string_view token);

}  // namespace crackmesh::geometry::io_detail
