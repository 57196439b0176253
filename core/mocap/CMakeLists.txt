mg_add_core_library(mg_mocap
  SOURCES skeleton.cpp motion.cpp marker_set.cpp bvh.cpp asf_amc.cpp c3d.cpp nexus_csv.cpp
  DEPS mg_math mg_base Eigen3::Eigen)
