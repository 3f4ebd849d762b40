find_package(GTest REQUIRED)
include(GoogleTest)

# Test helpers: paths to the shared data and to scratch files.
add_library(canyon_test_support STATIC support/test_data.cpp)
target_include_directories(canyon_test_support PUBLIC support)
target_compile_definitions(canyon_test_support PUBLIC
  CANYON_SHARED_DATASETS="${CANYON_SHARED_DATASETS}")
target_link_libraries(canyon_test_support PUBLIC GTest::gtest)

function(canyon_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} canyon_test_support GTest::gtest_main)
  canyon_warnings(${name})
  # Labelled by executable: the asan preset runs a subset of executables (see CMakePresets.json).
  # TIMEOUT: for executables with a long reference computation (the preset's default is 600 s).
  if(ARG_TIMEOUT)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name} TIMEOUT ${ARG_TIMEOUT})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
  endif()
endfunction()

canyon_test(core_tests
  SOURCES core/csv_test.cpp core/top_values_test.cpp core/seeded_normal_test.cpp
  DEPS canyon::core)
# The choice tables (core/choices.hpp) and the enums that use them.
canyon_test(choices_tests SOURCES core/choices_test.cpp DEPS canyon::core canyon::city canyon::store)

canyon_test(geo_tests
  SOURCES geo/ellipsoid_test.cpp geo/time_test.cpp geo/crs_test.cpp geo/geoid_test.cpp
  DEPS canyon::geo GDAL::GDAL)

canyon_test(gnss_tests
  SOURCES
    gnss/precise_orbit_test.cpp
    gnss/multi_gnss_test.cpp
    gnss/almanac_test.cpp
    gnss/rinex_reader_test.cpp
    gnss/civil_message_test.cpp
    gnss/extrapolation_test.cpp
    gnss/sp3_orbit_test.cpp
    gnss/bad_input_test.cpp
    gnss/signal_geometry_test.cpp
    gnss/rinex_obs_test.cpp
    gnss/atmosphere_test.cpp
  DEPS canyon::gnss)
target_compile_definitions(gnss_tests PRIVATE CANYON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

canyon_test(raytrace_tests
  SOURCES raytrace/analytic_test.cpp raytrace/engines_agree_test.cpp raytrace/city_load_test.cpp
          raytrace/shadow_raster_test.cpp raytrace/grid_tracer_parts_test.cpp raytrace/convex_ring_test.cpp
          raytrace/terrain_test.cpp raytrace/lod2_columns_test.cpp
          raytrace/banded_layer_test.cpp raytrace/sloping_layer_test.cpp raytrace/diffraction_test.cpp raytrace/double_reflection_test.cpp
          raytrace/sky_view_test.cpp
  DEPS canyon::raytrace canyon::city canyon::gnss
  # The CGAL reference engine over 9.2 M pairs of the Manhattan layer takes ~6 min alone on 2
  # cores, and runs beside other tests.
  TIMEOUT 1500)
# The shadow raster and the grid tracer's parts are internal to libs/raytrace: their tests read
# the private headers.
target_include_directories(raytrace_tests PRIVATE "${PROJECT_SOURCE_DIR}/libs/raytrace/src")

# End-to-end checks of the CLI: exit codes, messages, output columns.
add_test(NAME cli.sky COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/sky_cli_test.sh"
                              "$<TARGET_FILE:canyon>" "${CANYON_SHARED_DATASETS}")
# RINEX 4 navigation: the shared RINEX 3 file rewritten as RINEX 4 gives the same sky.
add_test(NAME cli.sky_rinex4 COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/sky_rinex4_test.sh"
                                     "$<TARGET_FILE:canyon>" "${CANYON_SHARED_DATASETS}")
add_test(NAME cli.nightly COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/nightly_test.sh"
                                  "$<TARGET_FILE:canyon>" "${PROJECT_SOURCE_DIR}" "${CANYON_SHARED_DATASETS}")
# The exit-status convention, every subcommand (README, "Exit status").
add_test(NAME cli.exit_status COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/exit_status_test.sh"
                                      "$<TARGET_FILE:canyon>" "${CANYON_SHARED_DATASETS}")
add_test(NAME cli.city_probe COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/city_probe_cli_test.sh"
                                     "$<TARGET_FILE:canyon>" "${CANYON_SHARED_DATASETS}")

# The second demo city (jobs/shibuya.toml) on a reduced grid.
add_test(NAME cli.shibuya COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/shibuya_cli_test.sh"
                                  "$<TARGET_FILE:canyon>" "${PROJECT_SOURCE_DIR}" "${CANYON_SHARED_DATASETS}")

canyon_test(city_tests
  SOURCES city/contact_points_test.cpp city/load_bounds_test.cpp city/terrain_test.cpp
          city/snap_test.cpp city/plateau_test.cpp city/kml_test.cpp
  DEPS canyon::city canyon::geo GDAL::GDAL)

find_package(SQLite3 REQUIRED)
canyon_test(store_tests
  SOURCES store/store_test.cpp store/table_schema_test.cpp store/slot_choice_test.cpp
  DEPS canyon::store canyon::core GDAL::GDAL SQLite::SQLite3)
# The table declarations are internal to libs/store: their test reads the private headers.
target_include_directories(store_tests PRIVATE "${PROJECT_SOURCE_DIR}/libs/store/src")

canyon_test(plan_tests
  SOURCES plan/search_test.cpp plan/smoothing_test.cpp plan/search3d_test.cpp
          plan/potential_field_test.cpp
  DEPS canyon::plan canyon::core)
# The open-list test reads libs/plan's private header.
target_include_directories(plan_tests PRIVATE "${PROJECT_SOURCE_DIR}/libs/plan/src")

canyon_test(receiver_tests
  SOURCES receiver/envelope_test.cpp receiver/position_fix_test.cpp receiver/profile_test.cpp
          receiver/signal_test.cpp receiver/link_budget_test.cpp receiver/overbound_test.cpp
          receiver/error_model_test.cpp receiver/protection_level_test.cpp
  DEPS canyon::receiver canyon::predict)
add_test(NAME cli.envelope COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/envelope_cli_test.sh"
                                   "$<TARGET_FILE:canyon>")

canyon_test(validate_tests
  SOURCES validate/rank_statistics_test.cpp validate/session_statistics_test.cpp
          validate/session_ceiling_test.cpp validate/obs_residuals_test.cpp
          validate/obs_integrity_test.cpp
  DEPS canyon_validate)
# The validation stage end to end: outputs, bad sites files.
add_test(NAME cli.validate COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/validate_cli_test.sh"
                                   "$<TARGET_FILE:canyon>" "${CANYON_SHARED_DATASETS}")
# validate --obs on the shared receiver recording and the KML model.
add_test(NAME cli.validate_obs COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/validate_obs_cli_test.sh"
                                       "$<TARGET_FILE:canyon>" "${CANYON_SHARED_DATASETS}")
# canyon report --validation on a validate --obs directory (plots, tables, the page in Chromium).
add_test(NAME cli.report_obs COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/report_obs_cli_test.sh"
                                     "$<TARGET_FILE:canyon>" "${CANYON_SHARED_DATASETS}")

canyon_test(pipeline_tests
  SOURCES pipeline/job_file_test.cpp pipeline/map_test.cpp pipeline/plan_test.cpp
          pipeline/map_variables_test.cpp
          pipeline/report_test.cpp
  DEPS canyon_job canyon_map canyon_planner canyon_report canyon_gis canyon::store canyon::city
       GDAL::GDAL nlohmann_json::nlohmann_json)
target_compile_definitions(pipeline_tests PRIVATE CANYON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME cli.map COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/map_cli_test.sh"
                              "$<TARGET_FILE:canyon>" "${CANYON_SHARED_DATASETS}")
# [integrity]: the protection-level bands against canyon probe --error-model at cell centres,
# with an error model fitted from the shared Tsim Sha Tsui recording (~1 min).
add_test(NAME cli.map_integrity COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/map_integrity_test.sh"
                                        "$<TARGET_FILE:canyon>" "${CANYON_SHARED_DATASETS}")
set_tests_properties(cli.map_integrity PROPERTIES TIMEOUT 600)

# time.epoch_placement end to end: the map's percentiles of centred epochs equal the probe's
# under type 5; stratified epochs are the same on a re-run (~1 min).
add_test(NAME cli.epoch_placement COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/epoch_placement_test.sh"
                                          "$<TARGET_FILE:canyon>" "${CANYON_SHARED_DATASETS}")
set_tests_properties(cli.epoch_placement PROPERTIES TIMEOUT 600)

# A real single-node Slurm cluster runs the demo job as a 4-task array (needs root and the Slurm
# packages scripts/setup installs; ~1 min).
add_test(NAME cluster.slurm_array COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cluster/slurm_array_test.sh"
                                          "$<TARGET_FILE:canyon>" "${PROJECT_SOURCE_DIR}")
set_tests_properties(cluster.slurm_array PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
# The demo store + plan (jobs/demo.toml, jobs/demo-manifest.csv), built once for the tests below.
set(CANYON_DEMO_FIXTURE "${CMAKE_CURRENT_BINARY_DIR}/demo-fixture")
add_test(NAME fixture.demo COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/demo_fixture.sh"
                                   "$<TARGET_FILE:canyon>" "${PROJECT_SOURCE_DIR}" "${CANYON_DEMO_FIXTURE}")
set_tests_properties(fixture.demo PROPERTIES FIXTURES_SETUP demo TIMEOUT 900)
add_test(NAME cli.plan COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/plan_cli_test.sh"
                               "$<TARGET_FILE:canyon>" "${PROJECT_SOURCE_DIR}" "${CANYON_DEMO_FIXTURE}")
set_tests_properties(cli.plan PROPERTIES FIXTURES_REQUIRED demo)
# Ground-control missions (QGroundControl .plan, QGC WPL 110, KML) parsed back against the
# routes and the store's rasters (~1 min).
add_test(NAME cli.plan_mission COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/plan_mission_test.sh"
                                       "$<TARGET_FILE:canyon>" "${PROJECT_SOURCE_DIR}" "${CANYON_DEMO_FIXTURE}")
set_tests_properties(cli.plan_mission PROPERTIES FIXTURES_REQUIRED demo TIMEOUT 600)
# The per-metre CP cost gives the same routes' figures at 1, 2 and 4 m (~1 min).
add_test(NAME cli.plan_resolution
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/plan_resolution_test.sh"
                 "$<TARGET_FILE:canyon>" "${PROJECT_SOURCE_DIR}")
set_tests_properties(cli.plan_resolution PROPERTIES TIMEOUT 900)
# canyon probe at cell centres of the demo store equals the map's cells (one per-cell model).
add_test(NAME cli.probe_equals_map
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/probe_equals_map_test.sh"
                 "$<TARGET_FILE:canyon>" "${PROJECT_SOURCE_DIR}" "${CANYON_DEMO_FIXTURE}")
set_tests_properties(cli.probe_equals_map PROPERTIES FIXTURES_REQUIRED demo)
add_test(NAME cli.validate_store
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/validate_store_test.sh"
                 "$<TARGET_FILE:canyon>" "${PROJECT_SOURCE_DIR}" "${CANYON_DEMO_FIXTURE}")
set_tests_properties(cli.validate_store PROPERTIES FIXTURES_REQUIRED demo)
# The HTML report of the demo, opened in headless Chromium (skipped only without Chromium).
add_test(NAME cli.report COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/report_cli_test.sh"
                                 "$<TARGET_FILE:canyon>" "${PROJECT_SOURCE_DIR}" "${CANYON_DEMO_FIXTURE}"
                                 "${CANYON_SHARED_DATASETS}")
set_tests_properties(cli.report PROPERTIES FIXTURES_REQUIRED demo SKIP_RETURN_CODE 77)

# The demo store's QGIS project and the plan's routes opened, checked and rendered in real QGIS
# (Debian's python3-qgis under the system python, offscreen; ~40 s). PNGs in qgis-renders/.
add_test(NAME gis.qgis_project
         COMMAND env QT_QPA_PLATFORM=offscreen
                 /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/gis/qgis_project_test.py"
                 "${CANYON_DEMO_FIXTURE}/store" "${CANYON_DEMO_FIXTURE}/plan"
                 "${CMAKE_CURRENT_BINARY_DIR}/qgis-renders")
set_tests_properties(gis.qgis_project PROPERTIES FIXTURES_REQUIRED demo TIMEOUT 600)

# canyon store export: COGs checked with GDAL against the store's mosaics, the STAC catalogue
# against the STAC 1.0.0 and extension schemas vendored in schemas/vendor/ (system python:
# Debian's python3-gdal, -numpy, -jsonschema; ~20 s).
add_test(NAME gis.stac_export
         COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/gis/stac_export_test.py"
                 "$<TARGET_FILE:canyon>" "${CANYON_DEMO_FIXTURE}/store"
                 "${CMAKE_CURRENT_BINARY_DIR}/stac-export" "${PROJECT_SOURCE_DIR}/schemas")
set_tests_properties(gis.stac_export PROPERTIES FIXTURES_REQUIRED demo TIMEOUT 600)

# Faults during map runs: kill -9 trials, a full disk (tmpfs), readers during rewrites (~3 min).
add_test(NAME reliability.map_faults
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/reliability/map_faults_test.sh"
                 "$<TARGET_FILE:canyon>" "${CANYON_SHARED_DATASETS}" 20
                 "${CMAKE_CURRENT_BINARY_DIR}/reliability-figures.csv")
set_tests_properties(reliability.map_faults PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

# Store safety: symlinked slots, others' files, paths out of the store, two writers, height
# labels, mixed jobs, read-only mounts, a killed --force rewrite, a 3,000-row manifest in bounded
# memory with ids of any text (~2 min; uses the demo fixture; mounts need root, else skipped).
add_test(NAME reliability.store_safety
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/reliability/store_safety_test.sh"
                 "$<TARGET_FILE:canyon>" "${CANYON_SHARED_DATASETS}" "${CANYON_DEMO_FIXTURE}"
                 "${PROJECT_SOURCE_DIR}")
set_tests_properties(reliability.store_safety PROPERTIES FIXTURES_REQUIRED demo TIMEOUT 900
                                                         RUN_SERIAL TRUE)

# Every CLI test script ends with its verdict (issue 39: one that never called `finish` passed
# with all its checks failing); the lint's self-test shows it refuses such scripts.
add_test(NAME cli.verdicts COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/verdict_lint.sh"
                                   "${CMAKE_CURRENT_SOURCE_DIR}")
add_test(NAME cli.verdicts_self_test
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/verdict_lint.sh" --self-test)
