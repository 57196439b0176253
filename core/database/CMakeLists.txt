mg_add_core_library(mg_database SOURCES take.cpp import.cpp manifest.cpp project.cpp take_sync.cpp database.cpp session_import.cpp
  DEPS mg_search_settings mg_mocap mg_sensors mg_base nlohmann_json::nlohmann_json Threads::Threads)
