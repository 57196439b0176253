mg_add_core_library(mg_runtime SOURCES online_search.cpp DEPS mg_graph mg_database mg_base Eigen3::Eigen)
