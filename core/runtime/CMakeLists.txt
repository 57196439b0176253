# The search settings are plain data on their own target, so that the project (mg_database) can
# store them without depending on the searches.
mg_add_core_library(mg_search_settings SOURCES search_settings.cpp DEPS mg_base fmt::fmt)
mg_add_core_library(mg_runtime SOURCES local_search.cpp paper_search.cpp frame_table.cpp acceptance.cpp window_distances.cpp match_search.cpp synthesizer.cpp playback.cpp search_trace.cpp live_runner.cpp
  DEPS mg_search_settings mg_graph mg_database mg_sensors mg_base Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json)
# The match search's running window sums are the live path's hot loop (docs/performance.md): GCC
# vectorises it only when asked below -O3. Each SIMD lane is one database frame, summing its
# channels in the scalar order, so the sums are the same to the bit with or without.
set_source_files_properties(window_distances.cpp PROPERTIES COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-ftree-vectorize>")
