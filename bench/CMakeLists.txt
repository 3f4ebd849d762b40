find_package(benchmark REQUIRED)

add_executable(canyon_bench orbit_bench.cpp)
target_link_libraries(canyon_bench PRIVATE canyon::gnss benchmark::benchmark)
target_compile_definitions(canyon_bench PRIVATE
  CANYON_SHARED_DATASETS="${CANYON_SHARED_DATASETS}")
canyon_warnings(canyon_bench)

add_executable(canyon_raytrace_bench raytrace_bench.cpp)
target_link_libraries(canyon_raytrace_bench PRIVATE canyon::raytrace canyon::city canyon::gnss
                                                    benchmark::benchmark)
target_compile_definitions(canyon_raytrace_bench PRIVATE
  CANYON_SHARED_DATASETS="${CANYON_SHARED_DATASETS}")
canyon_warnings(canyon_raytrace_bench)

add_executable(canyon_receiver_bench receiver_bench.cpp)
target_link_libraries(canyon_receiver_bench PRIVATE canyon::receiver benchmark::benchmark)
canyon_warnings(canyon_receiver_bench)

find_package(OpenMP REQUIRED)
add_executable(canyon_layer_fix_bench layer_fix_bench.cpp)
target_link_libraries(canyon_layer_fix_bench PRIVATE canyon::predict canyon::receiver canyon::raytrace
                                                     canyon::city canyon::gnss benchmark::benchmark
                                                     OpenMP::OpenMP_CXX)
target_compile_definitions(canyon_layer_fix_bench PRIVATE
  CANYON_SHARED_DATASETS="${CANYON_SHARED_DATASETS}")
canyon_warnings(canyon_layer_fix_bench)

add_executable(canyon_banded_bench banded_bench.cpp)
target_link_libraries(canyon_banded_bench PRIVATE canyon::raytrace canyon::city canyon::gnss
                                                  benchmark::benchmark)
target_compile_definitions(canyon_banded_bench PRIVATE
  CANYON_SHARED_DATASETS="${CANYON_SHARED_DATASETS}")
canyon_warnings(canyon_banded_bench)

add_executable(canyon_receiver_model_bench receiver_model_bench.cpp)
target_link_libraries(canyon_receiver_model_bench PRIVATE canyon::predict canyon::receiver
                                                          benchmark::benchmark)
canyon_warnings(canyon_receiver_model_bench)

# Issue 24's measurements (not a Google Benchmark: it prints the tables of docs/forecast.md).
add_executable(canyon_forecast_study forecast_study.cpp)
target_link_libraries(canyon_forecast_study PRIVATE canyon::raytrace canyon::city canyon::gnss)
target_compile_definitions(canyon_forecast_study PRIVATE
  CANYON_SHARED_DATASETS="${CANYON_SHARED_DATASETS}")
canyon_warnings(canyon_forecast_study)

# Issue 23 groundwork (prints a table for docs/benchmarks.md).
add_executable(canyon_coherence_study coherence_study.cpp)
target_link_libraries(canyon_coherence_study PRIVATE canyon::raytrace canyon::city canyon::gnss)
target_compile_definitions(canyon_coherence_study PRIVATE
  CANYON_SHARED_DATASETS="${CANYON_SHARED_DATASETS}")
canyon_warnings(canyon_coherence_study)
