add_executable(mgtool main.cpp search_options.cpp info.cpp project.cpp bench.cpp bench_common.cpp bench_distance.cpp bench_build.cpp bench_candidates.cpp bench_search.cpp bench_live.cpp build.cpp demo.cpp eval.cpp play.cpp settings.cpp devices.cpp hid.cpp live.cpp record.cpp review.cpp graph_project.cpp)
target_link_libraries(mgtool PRIVATE mg_eval mg_live mg_review mg_runtime mg_graph mg_demo mg_devices mg_database CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt mg_options)
install(TARGETS mgtool RUNTIME DESTINATION bin)
