#include "strata/hybrid/person_model.h"

#include <algorithm>
#include <stdexcept>
#include <string_view>

#include "strata/hybrid/person.h"

namespace strata {
namespace {

struct Entry {
  const char* name;
  std::unique_ptr<PersonModel> (*factory)(const PersonParams&);
};

// Sorted by name.
constexpr Entry kModels[] = {
    {kRecordedPersonModel, &make_recorded_walker},
    {"route", &make_route_walker},
    {"social_force", &make_social_force},
    {"stop_and_go", &make_stop_and_go},
};

}  // namespace

std::vector<std::string> person_model_names() {
  std::vector<std::string> out;
  for (const Entry& e : kModels) out.emplace_back(e.name);
  return out;
}

std::vector<std::string> route_person_model_names() {
  std::vector<std::string> out;
  for (const Entry& e : kModels) {
    if (std::string_view(e.name) != kRecordedPersonModel) out.emplace_back(e.name);
  }
  return out;
}

std::unique_ptr<PersonModel> make_person_model(const PersonParams& params) {
  for (const Entry& e : kModels) {
    if (params.model == e.name) return e.factory(params);
  }
  throw std::invalid_argument("person '" + params.name + "': unknown model '" + params.model + "'");
}

}  // namespace strata
