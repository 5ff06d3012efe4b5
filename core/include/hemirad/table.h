// Helpers for the engine's constexpr tables (strategies, point sets,
// estimators): each row has an `id` equal to its index and a `name`.
#pragma once

#include <array>
#include <cstddef>
#include <iterator>
#include <utility>

namespace hemirad::detail {

template <class Row, size_t N, size_t... I>
constexpr std::array<const char*, N> tableNames(const Row (&t)[N], std::index_sequence<I...>) {
  return {t[I].name...};
}
/// The names of a table's rows, by index.
template <class Row, size_t N>
constexpr std::array<const char*, N> tableNames(const Row (&t)[N]) {
  return tableNames(t, std::make_index_sequence<N>{});
}
/// Whether every row's id is its index.
template <class Row, size_t N>
constexpr bool rowsInOrder(const Row (&t)[N]) {
  for (size_t i = 0; i < N; ++i)
    if (static_cast<size_t>(t[i].id) != i) return false;
  return true;
}

}  // namespace hemirad::detail
