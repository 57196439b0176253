find_package(benchmark REQUIRED)
add_executable(bench_readers bench_readers.cpp)
target_link_libraries(bench_readers PRIVATE mg_database mg_test_support benchmark::benchmark mg_options)
# Not a timing test: a short run only proves the benchmark still works on the real files.
add_test(NAME bench_readers_smoke COMMAND bench_readers --benchmark_min_time=0.01 --benchmark_filter=hdm05)
set_tests_properties(bench_readers_smoke PROPERTIES LABELS bench)
