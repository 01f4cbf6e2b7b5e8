strata_add_library(knowledge
  SOURCES experience_store.cc
  PUBLIC_DEPS strata_core
  PRIVATE_DEPS SQLite::SQLite3)

strata_add_test(strata_knowledge_test
  SOURCES test/experience_store_test.cc
  DEPS strata_knowledge)
