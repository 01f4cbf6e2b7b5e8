#include "strata/experiment/experience.h"

#include <filesystem>
#include <system_error>

#include "strata/core/error.h"
#include "strata/knowledge/experience_store.h"

namespace strata {

std::string experience_path(const ExperienceChoice& choice) {
  return choice.path.empty() ? default_experience_path() : choice.path;
}

std::unique_ptr<ExperienceStore> open_experience(const ExperienceChoice& choice,
                                                 std::string& note) {
  note.clear();
  if (!choice.use) return nullptr;
  const std::string path = experience_path(choice);
  const bool in_memory = path == ":memory:";
  if (choice.read_only && !in_memory && !std::filesystem::exists(path)) {
    note = "experience: " + path + " (absent; read-only, nothing read)";
    return nullptr;
  }
  if (const auto dir = std::filesystem::path(path).parent_path(); !in_memory && !dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) {
      throw InputError({path, 0, 0}, "--experience", "cannot create folder: " + ec.message());
    }
  }
  auto store = std::make_unique<ExperienceStore>(path);
  note = "experience: " + store->path() + (choice.read_only ? " (read-only)" : "");
  return store;
}

}  // namespace strata
