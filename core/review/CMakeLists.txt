# Reviewing a graph's transitions: each played as the Synthesizer plays it, and measured.
mg_add_core_library(mg_review SOURCES transition_quality.cpp pruning_summary.cpp review_report.cpp DEPS mg_runtime mg_graph mg_database mg_mocap mg_base Eigen3::Eigen fmt::fmt)
