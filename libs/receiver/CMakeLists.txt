canyon_library(receiver
  SOURCES src/correlation.cpp src/envelope.cpp src/pseudorange.cpp src/position_fix.cpp
          src/linear_fixer.cpp
  PUBLIC_DEPS canyon::geo Eigen3::Eigen)
