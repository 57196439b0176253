mg_add_core_library(mg_base SOURCES error.cpp file.cpp text.cpp DEPS fmt::fmt)
