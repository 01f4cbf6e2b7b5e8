#pragma once
/// @file
/// Finite-MDP files: any discrete model as a Σ, in YAML or JSON (JSON is read
/// as YAML flow syntax):
///
///   states: [s0, s1, ...]          # unique names
///   actions: [up, down, ...]       # unique names
///   start: s0
///   goals: [s9]                    # entering a goal ends the episode
///   forbidden: [s4]                # optional: moves into them are refused
///   transitions:                   # for each (from, action): entries whose p sum to 1
///     - {from: s0, action: up, to: s1, p: 1.0, reward: -1}
///
/// A (from, action) pair without entries is not available in that state.
/// Every problem is an InputError `file:line:column: field: message`:
/// malformed YAML, missing or unknown keys, wrong types, unknown or duplicate
/// names, duplicate (from, action, to) entries, p outside (0, 1], non-finite
/// numbers, and pairs whose probabilities do not sum to 1 within 1e-9.

#include <cstdint>
#include <string>

#include "strata/planning/transition_system.h"

namespace strata {

inline constexpr double kMdpProbabilityTolerance = 1e-9;
/// Largest |reward| of a transition: a million steps of it stay far from overflow.
inline constexpr double kMdpMaxRewardMagnitude = 1e9;
/// Largest MDP file read (a million transitions are about 60 MB of YAML).
inline constexpr std::uintmax_t kMdpMaxFileBytes = 256u << 20;

/// Throws InputError.
TransitionSystem load_mdp_file(const std::string& path);
/// `source_name` is the file name used in error messages.
TransitionSystem load_mdp_text(const std::string& text, const std::string& source_name);

}  // namespace strata
