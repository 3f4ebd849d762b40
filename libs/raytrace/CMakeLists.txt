find_package(CGAL REQUIRED)
find_package(OpenMP REQUIRED)

canyon_library(raytrace
  SOURCES src/scene.cpp src/engine.cpp src/fast_engine.cpp src/reference_engine.cpp
          src/scene_frame.cpp src/shadow_raster.cpp src/grid_tracer.cpp
          src/face_shadow.cpp src/exit_height_raster.cpp src/banded_layer.cpp src/terrain_occluders.cpp
          src/diffraction.cpp src/double_reflection.cpp src/sky_view.cpp
  PUBLIC_DEPS canyon::city canyon::geo
  PRIVATE_DEPS CGAL::CGAL OpenMP::OpenMP_CXX)
# The inner loops are compiled for two instruction sets (src/hot_path.hpp): no multiply-add
# fusing, so that both give the same results bit for bit (Clang fuses within expressions by
# default).
target_compile_options(canyon_raytrace PRIVATE -ffp-contract=off)
