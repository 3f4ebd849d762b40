# The per-cell prediction shared by the map stage and `canyon probe` (ray classes -> receiver ->
# fix), and the statistics of a cell over a slot's epochs.
canyon_library(predict
  SOURCES src/epoch_model.cpp
  PUBLIC_DEPS canyon::receiver canyon::raytrace Eigen3::Eigen)
