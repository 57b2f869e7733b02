#pragma once
// Generic JSON rendering of generated message types (used by generated code and by tools).
#include <array>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

#include <afford/core/message_traits.hpp>

namespace afford {

namespace detail {
template <class T>
struct is_vector : std::false_type {};
template <class T, class A>
struct is_vector<std::vector<T, A>> : std::true_type {};
template <class T>
struct is_std_array : std::false_type {};
template <class T, std::size_t N>
struct is_std_array<std::array<T, N>> : std::true_type {};
}  // namespace detail

template <class T>
void to_json_value(nlohmann::ordered_json& j, const T& v, const JsonOptions& o);

/// A sequence longer than the limit becomes {"size": N, "head": [first elements]} so that a reader
/// of the JSON can tell a cut sequence from a short one.
template <class Seq>
void sequence_to_json(nlohmann::ordered_json& j, const Seq& v, const JsonOptions& o) {
  const std::size_t n = v.size();
  const bool cut = o.max_sequence != 0 && n > o.max_sequence;
  const std::size_t shown = cut ? o.max_sequence : n;
  nlohmann::ordered_json arr = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < shown; ++i) to_json_value(arr.emplace_back(), v[i], o);
  if (cut) {
    j = nlohmann::ordered_json{{"size", n}, {"head", std::move(arr)}};
  } else {
    j = std::move(arr);
  }
}

template <class T>
void to_json_value(nlohmann::ordered_json& j, const T& v, const JsonOptions& o) {
  if constexpr (detail::is_vector<T>::value || detail::is_std_array<T>::value) {
    sequence_to_json(j, v, o);
  } else if constexpr (std::is_same_v<T, std::string> || std::is_same_v<T, bool>) {
    j = v;
  } else if constexpr (std::is_same_v<T, char> || std::is_same_v<T, signed char>) {
    j = static_cast<int>(v);
  } else if constexpr (std::is_same_v<T, unsigned char>) {
    j = static_cast<unsigned>(v);
  } else if constexpr (std::is_arithmetic_v<T>) {
    j = v;
  } else {
    JsonCodec<T>::to_json(j, v, o);
  }
}

}  // namespace afford
