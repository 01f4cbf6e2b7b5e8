#include <string_view>

#include "strata/scenario/scenario.h"

namespace strata {
namespace detail {
std::string_view kitchen_yaml_text();  // generated from scenarios/kitchen.yaml
}  // namespace detail

std::string_view builtin_kitchen_yaml() {
  return detail::kitchen_yaml_text();
}

}  // namespace strata
