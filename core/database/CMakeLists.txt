mg_add_core_library(mg_database SOURCES take.cpp import.cpp manifest.cpp
  DEPS mg_mocap mg_sensors mg_base)
