strata_add_library(knowledge
  SOURCES experience_store.cc situation.cc nearest_neighbors.cc knowledge_base.cc
          knowledge_store.cc
  PUBLIC_DEPS strata_core Eigen3::Eigen
  PRIVATE_DEPS SQLite::SQLite3 nanoflann::nanoflann)

strata_add_test(strata_knowledge_test
  SOURCES test/experience_store_test.cc test/knowledge_base_test.cc test/nearest_neighbors_test.cc
  DEPS strata_knowledge SQLite::SQLite3)
