#pragma once
// Generic JSON rendering of generated message types (used by generated code and by tools).
#include <array>
#include <cstdint>
#include <limits>
#include <stdexcept>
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

/// "a.b" from "a" and "b"; "b" at the top.
inline std::string member_path(const std::string& path, const char* member) {
  return path.empty() ? std::string(member) : path + "." + member;
}

/// The error of a JSON value that is not what its member takes.
[[noreturn]] inline void json_mismatch(const std::string& path, const char* expected,
                                       const nlohmann::ordered_json& j) {
  throw std::invalid_argument((path.empty() ? std::string("the message") : path) + ": expected " +
                              expected + ", got " + j.dump());
}

namespace detail {
template <class T>
void integer_from_json(const nlohmann::ordered_json& j, T& v, const std::string& path) {
  if (!j.is_number_integer()) json_mismatch(path, "a whole number", j);
  bool fits = false;
  if (j.is_number_unsigned()) {
    fits = j.get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<T>::max());
  } else {
    const std::int64_t x = j.get<std::int64_t>();
    if constexpr (std::is_signed_v<T>)
      fits = x >= static_cast<std::int64_t>(std::numeric_limits<T>::min()) &&
             x <= static_cast<std::int64_t>(std::numeric_limits<T>::max());
    else
      fits = x >= 0 && static_cast<std::uint64_t>(x) <=
                           static_cast<std::uint64_t>(std::numeric_limits<T>::max());
  }
  if (!fits)
    throw std::invalid_argument(path + ": " + j.dump() + " is out of the member's range [" +
                                std::to_string(+std::numeric_limits<T>::min()) + ", " +
                                std::to_string(+std::numeric_limits<T>::max()) + "]");
  v = j.is_number_unsigned() ? static_cast<T>(j.get<std::uint64_t>())
                             : static_cast<T>(j.get<std::int64_t>());
}
}  // namespace detail

template <class T>
void from_json_value(const nlohmann::ordered_json& j, T& v, const std::string& path) {
  if constexpr (detail::is_vector<T>::value || detail::is_std_array<T>::value) {
    if (!j.is_array()) json_mismatch(path, "a list", j);
    if constexpr (detail::is_std_array<T>::value) {
      if (j.size() != v.size())
        throw std::invalid_argument(path + ": expected " + std::to_string(v.size()) +
                                    " elements, got " + std::to_string(j.size()));
    } else {
      v.resize(j.size());
    }
    for (std::size_t i = 0; i < j.size(); ++i)
      from_json_value(j[i], v[i], path + "[" + std::to_string(i) + "]");
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (!j.is_string()) json_mismatch(path, "a string", j);
    v = j.get<std::string>();
  } else if constexpr (std::is_same_v<T, bool>) {
    if (!j.is_boolean()) json_mismatch(path, "true or false", j);
    v = j.get<bool>();
  } else if constexpr (std::is_integral_v<T>) {
    detail::integer_from_json(j, v, path);
  } else if constexpr (std::is_floating_point_v<T>) {
    if (!j.is_number()) json_mismatch(path, "a number", j);
    v = j.get<T>();
  } else {
    JsonCodec<T>::from_json(j, v, path);
  }
}

}  // namespace afford
