canyon_library(plan
  SOURCES src/search.cpp src/moving_ai.cpp
  PUBLIC_DEPS canyon::core)
