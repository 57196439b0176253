mg_add_core_library(mg_math SOURCES rotation.cpp units.cpp DEPS mg_base Eigen3::Eigen)
