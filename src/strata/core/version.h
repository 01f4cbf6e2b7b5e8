#pragma once
/// @file
/// The library's version, from the CMake project.

namespace strata {

/// "MAJOR.MINOR.PATCH".
const char* version();

}  // namespace strata
