mg_add_core_library(mg_runtime SOURCES local_search.cpp online_search.cpp match_search.cpp synthesizer.cpp playback.cpp DEPS mg_graph mg_database mg_sensors mg_base Eigen3::Eigen fmt::fmt)
