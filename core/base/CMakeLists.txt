mg_add_core_library(mg_base SOURCES error.cpp file.cpp json_file.cpp output_guard.cpp text.cpp DEPS fmt::fmt nlohmann_json::nlohmann_json)
