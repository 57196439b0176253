mg_add_core_library(mg_graph SOURCES alignment.cpp DEPS mg_database mg_base Eigen3::Eigen)
