# Small helpers every layer uses: errors, text formatting, angles, log rows, the RK4
# step, the parallel loop.  Eigen only: no files, no YAML.
heli_add_library(common
  SOURCES option_table.cc parallel_for.cc text.cc
  PUBLIC heli_flight Eigen3::Eigen
  PRIVATE Threads::Threads)
