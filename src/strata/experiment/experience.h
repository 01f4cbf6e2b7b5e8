#pragma once
/// @file
/// Which experience store a command uses (`--experience PATH`,
/// `--no-experience`, `--experience-read-only`), opened in one place for
/// `strata run`, `strata campaign` and the Python module.

#include <memory>
#include <string>

namespace strata {

class ExperienceStore;

struct ExperienceChoice {
  bool use = true;         ///< false: --no-experience
  bool read_only = false;  ///< --experience-read-only
  std::string path;        ///< empty: default_experience_path()
};

/// The store chosen, created with its folder if needed; nullptr without one
/// (not used, or read-only and absent). `note` says which, for stderr
/// ("experience: PATH", "... (read-only)", "... (absent; read-only, nothing read)").
/// Throws InputError when the file cannot be opened.
std::unique_ptr<ExperienceStore> open_experience(const ExperienceChoice& choice, std::string& note);

/// The path the choice names (default_experience_path() when empty).
std::string experience_path(const ExperienceChoice& choice);

}  // namespace strata
