#pragma once
// All message types a tool knows by name (for `afford topic echo` of any project type).
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <afford/core/message_traits.hpp>

namespace afford {

class TypeRegistry {
 public:
  void add(const TypeSupport& support) { types_.emplace(std::string(support.name), &support); }
  /// nullptr when the type is not one of the registered ones.
  const TypeSupport* find(std::string_view name) const {
    auto it = types_.find(std::string(name));
    return it == types_.end() ? nullptr : it->second;
  }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& [n, s] : types_) out.push_back(n);
    return out;
  }

 private:
  std::map<std::string, const TypeSupport*> types_;
};

/// Every type of the project's IDL (generated: register_afford_msgs).
void register_afford_msgs(TypeRegistry& registry);

}  // namespace afford
