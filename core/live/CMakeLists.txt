# The live session: a device manager's controllers through the live runner (mgtool live and the
# editor's Live dock both run it).
mg_add_core_library(mg_live SOURCES live_session.cpp live_recording.cpp live_calibration.cpp DEPS mg_runtime mg_devices mg_base fmt::fmt)
