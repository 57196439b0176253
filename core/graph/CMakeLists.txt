# OpenBLAS picks its GEMM kernels for the processor at run time (Debian builds it with
# DYNAMIC_ARCH), so the package stays portable and the distance stage gets AVX-512 where it exists.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OPENBLAS REQUIRED IMPORTED_TARGET openblas)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
# Header-only k-d tree for the approximate candidate search (approximate_search.h).
find_package(nanoflann REQUIRED)
mg_add_core_library(mg_graph
  SOURCES alignment.cpp distance.cpp approximate_search.cpp motion_graph.cpp graph_build.cpp graph_file.cpp packed_column.cpp
  DEPS mg_database mg_base Eigen3::Eigen PkgConfig::OPENBLAS PkgConfig::ZSTD nanoflann::nanoflann Threads::Threads nlohmann_json::nlohmann_json)
# The distance epilogue takes square roots of sums of squares (never negative): without errno
# the compiler can vectorise them; -O3 because GCC 12 vectorises only cheap loops at -O2.
set_source_files_properties(distance.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-O3")
