mg_add_core_library(mg_devices SOURCES hid_capture.cpp transport.cpp fake_wiimote.cpp wiimote.cpp wiimote_driver.cpp DEPS mg_base fmt::fmt Eigen3::Eigen)
