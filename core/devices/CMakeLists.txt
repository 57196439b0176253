mg_add_core_library(mg_devices SOURCES hid_capture.cpp wiimote.cpp DEPS mg_base fmt::fmt Eigen3::Eigen)
