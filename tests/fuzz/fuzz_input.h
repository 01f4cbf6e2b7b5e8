#pragma once
// Helpers shared by the fuzz targets: an input split into parts, and a
// private folder for targets whose loaders read files.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace strata::fuzz {

/// Splits `data` at every occurrence of `separator` (a line of its own in the
/// corpus files, so that a person can read and write them).
std::vector<std::string> split_input(const std::uint8_t* data, std::size_t size,
                                     std::string_view separator);

/// A folder of this process's own under the temporary directory, created once.
const std::filesystem::path& scratch_dir();

/// Writes `bytes` to `scratch_dir() / name` and returns the path.
std::string write_scratch(const std::string& name, std::string_view bytes);

}  // namespace strata::fuzz
