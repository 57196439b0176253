find_package(benchmark REQUIRED)
add_executable(bench_readers bench_readers.cpp)
target_link_libraries(bench_readers PRIVATE mg_database mg_test_support benchmark::benchmark mg_options)
# Not a timing test: a short run of every reader's benchmark only proves that each still parses
# its real file (the program fails when no benchmark ran, e.g. a filter that matches none).
add_test(NAME bench_readers_smoke COMMAND bench_readers --benchmark_min_time=0.01 --benchmark_filter=^read/)
set_tests_properties(bench_readers_smoke PROPERTIES LABELS bench)
