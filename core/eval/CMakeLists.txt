mg_add_core_library(mg_eval SOURCES test_stream.cpp evaluation.cpp DEPS mg_runtime mg_graph mg_database mg_sensors mg_base Eigen3::Eigen fmt::fmt)
