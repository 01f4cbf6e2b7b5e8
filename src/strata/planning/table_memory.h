#pragma once
/// @file
/// Storage for the planning layer's large tables (time-layered Q-tables reach
/// tens of megabytes on a crowd's Σ and are rebuilt on every (re)plan).

#include <cstddef>
#include <vector>

namespace strata {

/// Asks the system to back [p, p + bytes) by transparent huge pages where it
/// offers them, for a large table about to be filled: that takes one page
/// fault per 2 MiB instead of per 4 KiB, which dominated the replans' time.
/// A hint only: it changes the speed of the first touch, never the contents.
void advise_huge_pages(const void* p, std::size_t bytes);

/// Reserves room for n entries in the empty vector v, advised as above.
template <class T>
void reserve_table(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
  advise_huge_pages(v.data(), v.capacity() * sizeof(T));
}

/// A copy of `from` in storage reserved by reserve_table.
template <class T>
std::vector<T> copy_table(const std::vector<T>& from) {
  std::vector<T> out;
  reserve_table(out, from.size());
  out.assign(from.begin(), from.end());
  return out;
}

}  // namespace strata
