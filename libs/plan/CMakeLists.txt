canyon_library(plan
  SOURCES src/search.cpp src/moving_ai.cpp src/potential_field.cpp src/shortest_path_tree.cpp src/landmarks.cpp
          src/smoothing.cpp src/search3d.cpp
  PUBLIC_DEPS canyon::core)
