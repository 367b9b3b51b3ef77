// Ordered name -> value list of every run parameter, stored as attributes of /parameters.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace densus {

class RunParameters {
 public:
  using Value = std::variant<double, std::int64_t, std::string>;
  void set(const std::string& name, Value v) {
    for (auto& [k, old] : items_)
      if (k == name) {
        old = std::move(v);
        return;
      }
    items_.emplace_back(name, std::move(v));
  }
  const std::vector<std::pair<std::string, Value>>& items() const { return items_; }

 private:
  std::vector<std::pair<std::string, Value>> items_;
};

}  // namespace densus
