# Project-wide compile options: warnings, warnings-as-errors and sanitizers.
add_library(mg_options INTERFACE)
target_compile_options(mg_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Woverloaded-virtual -Wimplicit-fallthrough)
# Not -Wnull-dereference: GCC 12 reports false positives inside inlined libstdc++ (via CLI11) at -O2.
if(MG_WERROR)
  target_compile_options(mg_options INTERFACE -Werror)
endif()
if(MG_SANITIZE)
  target_compile_options(mg_options INTERFACE -fsanitize=${MG_SANITIZE} -fno-omit-frame-pointer
                         -fno-sanitize-recover=all)
  target_link_options(mg_options INTERFACE -fsanitize=${MG_SANITIZE})
endif()
if(MG_BUILD_FUZZ)
  # Coverage instrumentation in every library, so libFuzzer is guided through the readers and
  # not only through the small fuzz entry points.
  target_compile_options(mg_options INTERFACE -fsanitize=fuzzer-no-link)
endif()
