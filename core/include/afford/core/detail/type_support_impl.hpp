#pragma once
// Included only by generated *_traits.cpp files: builds a TypeSupport from the fastddsgen types.
#include <memory>
#include <string_view>

#include <fastdds/dds/topic/TopicDataType.hpp>

#include <afford/core/json_introspection.hpp>
#include <afford/core/message_traits.hpp>

namespace afford::detail {

template <class T, class PubSubType>
TypeSupport make_type_support(std::string_view name, bool keyed, std::string_view idl) {
  TypeSupport s;
  s.name = name;
  s.keyed = keyed;
  s.idl = idl;
  s.make_topic_type = []() -> std::unique_ptr<eprosima::fastdds::dds::TopicDataType> {
    return std::make_unique<PubSubType>();
  };
  s.to_json = [](nlohmann::ordered_json& j, const void* sample, const JsonOptions& o) {
    to_json_value(j, *static_cast<const T*>(sample), o);
  };
  s.make_sample = []() -> std::shared_ptr<void> { return std::make_shared<T>(); };
  s.from_json = [](const nlohmann::ordered_json& j, void* sample) {
    from_json_value(j, *static_cast<T*>(sample), "");
  };
  return s;
}

}  // namespace afford::detail
