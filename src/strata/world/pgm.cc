// PGM (Netpbm greyscale) reading for ros_map.h: P5 binary and P2 ASCII.
// (load_ros_map sends a file with the PNG signature to read_png instead.)
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "strata/core/error.h"
#include "strata/world/ros_map.h"

namespace strata {
namespace {

// Reads the file byte by byte while tracking the 1-based line and column of
// the next byte, so header problems can be reported where they are.
class PgmReader {
 public:
  PgmReader(std::streambuf* buf, std::string file) : buf_(buf), file_(std::move(file)) {}

  int peek() { return buf_->sgetc(); }
  int get() {
    const int c = buf_->sbumpc();
    if (c == '\n') {
      ++line_;
      column_ = 1;
    } else if (c != std::char_traits<char>::eof()) {
      ++column_;
    }
    return c;
  }
  static bool is_eof(int c) { return c == std::char_traits<char>::eof(); }
  static bool is_space(int c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
  }

  SourceLocation here() const { return {file_, line_, column_}; }
  [[noreturn]] void fail(const SourceLocation& at, const std::string& message) const {
    throw InputError(at, "image", message);
  }
  [[noreturn]] void fail_here(const std::string& message) const { fail(here(), message); }

  // Whitespace and `#` comments up to the next token of the header.
  void skip_header_space() {
    while (true) {
      const int c = peek();
      if (is_space(c)) {
        get();
      } else if (c == '#') {
        while (!is_eof(peek()) && peek() != '\n') get();
      } else {
        return;
      }
    }
  }

  // An unsigned decimal; `what` names it in errors. `start` receives where
  // the token began.
  long read_number(const char* what, bool allow_comments, SourceLocation* start) {
    if (allow_comments) {
      skip_header_space();
    } else {
      while (is_space(peek())) get();
    }
    *start = here();
    int c = peek();
    if (is_eof(c)) {
      throw InputError({file_}, "image",
                       std::string("truncated file: expected ") + what + ", found the end");
    }
    if (!std::isdigit(c)) {
      fail(*start, std::string("expected ") + what + " (a non-negative integer), found " +
                       token_at_cursor());
    }
    long value = 0;
    while (std::isdigit(c = peek())) {
      value = value * 10 + (c - '0');
      if (value > 1'000'000'000L) fail(*start, std::string(what) + " is absurdly large");
      get();
    }
    if (!is_eof(c) && !is_space(c) && !(allow_comments && c == '#')) {
      fail_here(std::string("expected whitespace after ") + what + ", found " + printable(c));
    }
    return value;
  }

  // The offending token (up to whitespace, at most 16 bytes) for messages;
  // reading it is fine because an error follows.
  std::string token_at_cursor() {
    std::string t;
    for (int c = peek(); t.size() < 16 && !is_eof(c) && !is_space(c); c = peek()) {
      if (c < 0x20 || c >= 0x7f) break;
      t.push_back(static_cast<char>(c));
      buf_->sbumpc();
    }
    return t.empty() ? printable(peek()) : "'" + t + "'";
  }

  static std::string printable(int c) {
    if (c >= 0x20 && c < 0x7f) return std::string("'") + static_cast<char>(c) + "'";
    char buf[16];
    std::snprintf(buf, sizeof buf, "byte 0x%02x", c & 0xff);
    return buf;
  }

  const std::string& file() const { return file_; }
  std::streambuf* buf() { return buf_; }

 private:
  std::streambuf* buf_;
  std::string file_;
  int line_ = 1;
  int column_ = 1;
};

void check_sample(const PgmReader& r, const SourceLocation& at, long v, int maxval) {
  if (v > maxval) {
    r.fail(at, "pixel value " + std::to_string(v) + " exceeds maxval " + std::to_string(maxval));
  }
}

}  // namespace

PgmImage read_pgm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError({path}, "image", std::string("cannot open: ") + std::strerror(errno));
  }
  PgmReader r(in.rdbuf(), path);
  PgmImage img;

  const SourceLocation magic_at = r.here();
  const int m0 = r.get(), m1 = r.get();
  if (m0 != 'P' || (m1 != '5' && m1 != '2')) {
    std::string found;
    if (PgmReader::is_eof(m0)) {
      found = "an empty file";
    } else if (m0 == 0x89 && m1 == 'P') {
      found = "a PNG signature cut short";  // a whole one goes to read_png
    } else {
      // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on `" " + string`.
      const bool both_text = !PgmReader::is_eof(m1) && std::isprint(m0) && std::isprint(m1);
      if (both_text) {
        found = "'";
        found += static_cast<char>(m0);
        found += static_cast<char>(m1);
        found += "'";
      } else {
        found = PgmReader::printable(m0);
        if (!PgmReader::is_eof(m1)) {
          found += ' ';
          found += PgmReader::printable(m1);
        }
      }
    }
    r.fail(magic_at,
           "not a PGM or PNG image: expected magic P5 (binary) or P2 (ASCII), or the PNG "
           "signature, found " +
               found);
  }
  img.ascii = m1 == '2';
  if (!PgmReader::is_eof(r.peek()) && !PgmReader::is_space(r.peek()) && r.peek() != '#') {
    r.fail_here("expected whitespace after the magic number, found " +
                PgmReader::printable(r.peek()));
  }

  SourceLocation width_at, height_at, maxval_at;
  const long width = r.read_number("the width", true, &width_at);
  const long height = r.read_number("the height", true, &height_at);
  if (width <= 0) r.fail(width_at, "width must be positive, found " + std::to_string(width));
  if (height <= 0) r.fail(height_at, "height must be positive, found " + std::to_string(height));
  if (width > kMaxGridSide || height > kMaxGridSide) {
    r.fail(width > kMaxGridSide ? width_at : height_at,
           std::to_string(width) + " x " + std::to_string(height) + " pixels is above the cap of " +
               std::to_string(kMaxGridSide) + " per side");
  }
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (n > kMaxGridCells) {
    r.fail(width_at, std::to_string(width) + " x " + std::to_string(height) +
                         " pixels is above the cap of " + std::to_string(kMaxGridCells) + " cells");
  }
  const long maxval = r.read_number("maxval", true, &maxval_at);
  if (maxval < 1 || maxval > 65535) {
    r.fail(maxval_at, "maxval must be 1..65535, found " + std::to_string(maxval));
  }
  img.width = static_cast<int>(width);
  img.height = static_cast<int>(height);
  img.maxval = static_cast<int>(maxval);
  if (r.peek() == '#') {
    r.fail_here(
        "expected one whitespace byte after maxval, found '#' (a comment must come before it)");
  }

  if (img.ascii) {
    img.samples.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      while (PgmReader::is_space(r.peek())) r.get();
      if (PgmReader::is_eof(r.peek())) {
        throw InputError({path}, "image",
                         "truncated pixel data: expected " + std::to_string(n) + " values, found " +
                             std::to_string(i));
      }
      SourceLocation at;
      const long v = r.read_number("a pixel value", false, &at);
      check_sample(r, at, v, img.maxval);
      img.samples.push_back(static_cast<std::uint16_t>(v));
    }
    return img;
  }

  // Exactly one whitespace byte separates maxval from binary data.
  if (!PgmReader::is_space(r.get())) {
    throw InputError({path}, "image", "truncated file: no pixel data after the header");
  }
  const std::size_t bytes_per_sample = img.maxval > 255 ? 2 : 1;
  const std::size_t want = n * bytes_per_sample;
  std::string raw(want, '\0');
  const std::size_t got =
      static_cast<std::size_t>(r.buf()->sgetn(raw.data(), static_cast<std::streamsize>(want)));
  if (got < want) {
    throw InputError({path}, "image",
                     "truncated pixel data: expected " + std::to_string(want) + " bytes for " +
                         std::to_string(width) + " x " + std::to_string(height) +
                         " pixels, found " + std::to_string(got));
  }
  img.samples.resize(n);
  const auto* b = reinterpret_cast<const unsigned char*>(raw.data());
  for (std::size_t i = 0; i < n; ++i) {
    const long v = bytes_per_sample == 2 ? (long{b[2 * i]} << 8) | b[2 * i + 1] : long{b[i]};
    if (v > img.maxval) {
      throw InputError({path}, "image",
                       "pixel (" + std::to_string(i % img.width) + ", " +
                           std::to_string(i / img.width) + ") value " + std::to_string(v) +
                           " exceeds maxval " + std::to_string(img.maxval));
    }
    img.samples[i] = static_cast<std::uint16_t>(v);
  }
  return img;
}

}  // namespace strata
