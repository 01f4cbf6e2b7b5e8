#pragma once
/// @file
/// The scenario's `knowledge_base:` block. The knowledge layer owns these fields.

#include <string>

#include "strata/core/params.h"

namespace strata {

struct KnowledgeConfig {
  bool enabled = true;
  int capacity = 100000;  ///< situations kept before the oldest are evicted

  void visit_params(ParamVisitor& v) {
    v.field("enabled", enabled, "use the knowledge base");
    v.field("capacity", capacity, "stored situations before eviction", {.min = 1, .max = 10000000});
  }
};

}  // namespace strata
