mg_add_core_library(mg_sensors SOURCES sensor_stream.cpp accel_csv.cpp DEPS mg_math mg_base Eigen3::Eigen)
