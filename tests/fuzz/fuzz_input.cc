#include "fuzz_input.h"

#include <unistd.h>

#include <fstream>

namespace strata::fuzz {

std::vector<std::string> split_input(const std::uint8_t* data, std::size_t size,
                                     std::string_view separator) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> parts;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t at = text.find(separator, begin);
    if (at == std::string_view::npos) break;
    parts.emplace_back(text.substr(begin, at - begin));
    begin = at + separator.size();
  }
  parts.emplace_back(text.substr(begin));
  return parts;
}

const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    auto p = std::filesystem::temp_directory_path() /
             ("strata-fuzz-" + std::to_string(static_cast<long>(getpid())));
    std::filesystem::create_directories(p);
    return p;
  }();
  return dir;
}

std::string write_scratch(const std::string& name, std::string_view bytes) {
  const auto path = scratch_dir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path.string();
}

}  // namespace strata::fuzz
