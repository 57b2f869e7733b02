#pragma once
// What core/ needs to know about a message type, without Fast DDS headers. Specialisations of
// MessageTraits and JsonCodec are generated from the IDL (scripts/idl_introspect.py).
#include <cstddef>
#include <memory>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

namespace eprosima::fastdds::dds {
class TopicDataType;
}

namespace afford {

/// How `to_json` renders samples. Long sequences (a point cloud has millions of floats) are cut to
/// their first `max_sequence` elements unless it is 0.
struct JsonOptions {
  std::size_t max_sequence = 16;
};

/// Type-erased DDS type support of one IDL struct. Function pointers, not virtuals, so that the
/// generated code defines it as a constant.
struct TypeSupport {
  std::string_view name;  ///< fully qualified IDL name, e.g. "afford::msg::Pose"
  bool keyed = false;     ///< has @key members (one DDS instance per key)
  /// The type's IDL with every type it uses and no #include: one text a reader that knows none of
  /// the project's files can parse (the Foxglove channels' and recordings' `omgidl` schemas).
  std::string_view idl;
  /// A new Fast DDS type support object (the caller owns it).
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> (*make_topic_type)() = nullptr;
  /// Renders a sample (pointing to an object of this type) as JSON.
  void (*to_json)(nlohmann::ordered_json& j, const void* sample,
                  const JsonOptions& options) = nullptr;
  /// A new default-valued sample of this type (for tools that publish any type).
  std::shared_ptr<void> (*make_sample)() = nullptr;
  /// Sets the members a JSON object names (the others keep their values). An unknown member, a
  /// value of the wrong type or out of the member's range is a std::invalid_argument naming its
  /// path ("primitives[1].type: 'PLANE' is none of PRIMITIVE_PLANE, PRIMITIVE_CYLINDER").
  void (*from_json)(const nlohmann::ordered_json& j, void* sample) = nullptr;
};

template <class T>
struct MessageTraits;  // generated for every IDL struct

template <class T>
struct JsonCodec;  // generated for every IDL struct and enum

/// A type generated from the project's IDL.
template <class T>
concept Message = requires {
  { MessageTraits<T>::support() } -> std::same_as<const TypeSupport&>;
};

}  // namespace afford
