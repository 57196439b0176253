mg_add_core_library(mg_demo SOURCES demo.cpp DEPS mg_database mg_sensors mg_mocap mg_base)
