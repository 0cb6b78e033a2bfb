find_package(GTest REQUIRED)
include(GoogleTest)

# handeye_add_test(name source... [LIBS lib...] [CONCURRENCY] [SLOW]): one GoogleTest binary
# registered with CTest. CONCURRENCY labels its tests `concurrency` and adds the binary to the
# target concurrency_tests: CI builds that target and runs those tests under ThreadSanitizer.
# SLOW labels them `slow` (tens of seconds in Release): `ctest -LE slow` leaves them out. Under
# AddressSanitizer or ThreadSanitizer they run a shortened form (testing::kSanitized in
# test_support.h); the full form runs in the Release pass.
add_custom_target(concurrency_tests)
set(HANDEYE_TEST_DEFINITIONS
    HANDEYE_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
    HANDEYE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    HANDEYE_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
    HANDEYE_BINARY_DIR="${PROJECT_BINARY_DIR}")
function(handeye_add_test name)
  cmake_parse_arguments(ARG "CONCURRENCY;SLOW" "" "LIBS" ${ARGN})
  # One label per test: gtest_discover_tests splits a list of labels into separate property
  # words. `ctest -L` matches a regular expression, so "concurrency-slow" is selected by both
  # `-L concurrency` and `-L slow` (and left out by `-LE slow`).
  set(properties)
  if(ARG_CONCURRENCY AND ARG_SLOW)
    set(properties PROPERTIES LABELS concurrency-slow)
  elseif(ARG_CONCURRENCY)
    set(properties PROPERTIES LABELS concurrency)
  elseif(ARG_SLOW)
    set(properties PROPERTIES LABELS slow)
  endif()
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  if(ARG_CONCURRENCY)
    add_dependencies(concurrency_tests ${name})
  endif()
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} handeye_test_support GTest::gtest_main
                        handeye_warnings)
  if(HANDEYE_PRECOMPILED_HEADERS)
    target_precompile_headers(${name} REUSE_FROM handeye_test_pch)
  endif()
  target_compile_definitions(${name} PRIVATE ${HANDEYE_TEST_DEFINITIONS})
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60 ${properties})
endfunction()

add_library(handeye_test_support INTERFACE)
target_include_directories(handeye_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(handeye_test_support INTERFACE handeye_solver GTest::gtest)

# The precompiled headers every test binary reuses (parsed once instead of once per test): a
# target of its own with the tests' flags, include paths and definitions.
add_library(handeye_test_pch OBJECT pch_anchor.cc)
target_link_libraries(handeye_test_pch PRIVATE handeye_test_support nlohmann_json::nlohmann_json
                      handeye_warnings)
target_compile_definitions(handeye_test_pch PRIVATE ${HANDEYE_TEST_DEFINITIONS})
if(HANDEYE_PRECOMPILED_HEADERS)
  target_precompile_headers(handeye_test_pch PRIVATE <gtest/gtest.h> <nlohmann/json.hpp>
                            <Eigen/Dense> <Eigen/Geometry> <algorithm> <chrono> <cmath>
                            <filesystem> <map> <string> <thread> <vector>)
endif()

handeye_add_test(geometry_test geometry_test.cc)
handeye_add_test(solver_accuracy_test solver_accuracy_test.cc)
handeye_add_test(motion_selection_test motion_selection_test.cc)
handeye_add_test(motion_selection_accuracy_test motion_selection_accuracy_test.cc SLOW)
handeye_add_test(pose_forms_test pose_forms_test.cc LIBS handeye_api)
handeye_add_test(idq_reference_test idq_reference_test.cc SLOW)
handeye_add_test(pose_json_test pose_json_test.cc LIBS handeye_api)
handeye_add_test(degeneracy_test degeneracy_test.cc)
handeye_add_test(chebyshev_lp_test chebyshev_lp_test.cc)
handeye_add_test(four_axis_test four_axis_test.cc LIBS handeye_api)
handeye_add_test(four_axis_interfaces_test four_axis_interfaces_test.cc LIBS handeye_cli)
handeye_add_test(units_check_test units_check_test.cc)
handeye_add_test(paper_experiments_test paper_experiments_test.cc LIBS handeye_paper_experiments)
handeye_add_test(dataset_json_test dataset_json_test.cc LIBS handeye_api)
handeye_add_test(real_data_test real_data_test.cc LIBS nlohmann_json::nlohmann_json)
handeye_add_test(solve_command_test solve_command_test.cc LIBS handeye_cli)
add_dependencies(solve_command_test handeye)
target_compile_definitions(solve_command_test PRIVATE HANDEYE_VERSION="${PROJECT_VERSION}")
handeye_add_test(stream_cli_test stream_cli_test.cc LIBS handeye_cli)
add_dependencies(stream_cli_test handeye)
handeye_add_test(opencv_crosscheck_test opencv_crosscheck_test.cc LIBS nlohmann_json::nlohmann_json)
# The opencv export read by cv::FileStorage, where OpenCV's core module is installed (Debian's
# libopencv-core-dev; OpenCV is not a dependency: export_readback_test reads it everywhere).
find_package(OpenCV QUIET COMPONENTS core)
if(OpenCV_FOUND)
  set(HANDEYE_OPENCV_CORE_INCLUDE ${OpenCV_INCLUDE_DIRS})
  set(HANDEYE_OPENCV_CORE_LIBRARY ${OpenCV_LIBS})
else()
  find_path(HANDEYE_OPENCV_CORE_INCLUDE opencv2/core.hpp PATH_SUFFIXES opencv4)
  find_library(HANDEYE_OPENCV_CORE_LIBRARY opencv_core)
endif()
if(HANDEYE_OPENCV_CORE_INCLUDE AND HANDEYE_OPENCV_CORE_LIBRARY)
  handeye_add_test(opencv_filestorage_test opencv_filestorage_test.cc
                   LIBS handeye_api ${HANDEYE_OPENCV_CORE_LIBRARY})
  target_include_directories(opencv_filestorage_test SYSTEM PRIVATE
                             ${HANDEYE_OPENCV_CORE_INCLUDE})
endif()
handeye_add_test(storage_test storage_test.cc LIBS handeye_storage SQLite::SQLite3)
handeye_add_test(storage_received_codec_test storage_received_codec_test.cc LIBS handeye_storage)
handeye_add_test(storage_streams_test storage_streams_test.cc LIBS handeye_storage)
# The PostgreSQL store alone (tests/postgres_fixture.h starts a server per binary; skipped where
# PostgreSQL is not installed). storage_test and storage_streams_test run on both engines.
handeye_add_test(storage_postgres_test storage_postgres_test.cc LIBS handeye_storage CONCURRENCY)
handeye_add_test(storage_open_test storage_open_test.cc LIBS handeye_storage SQLite::SQLite3
                 CONCURRENCY)
# The crash test kills storage_crash_child again and again (HANDEYE_BINARY_DIR/tests/...).
add_executable(storage_crash_child storage_crash_child.cc)
target_link_libraries(storage_crash_child PRIVATE handeye_storage handeye_test_support
                      handeye_warnings)
handeye_add_test(storage_crash_test storage_crash_test.cc LIBS handeye_storage)
add_dependencies(storage_crash_test storage_crash_child)
handeye_add_test(storage_integrity_test storage_integrity_test.cc LIBS handeye_storage CONCURRENCY)
handeye_add_test(storage_files_test storage_files_test.cc LIBS handeye_storage)
handeye_add_test(storage_backup_test storage_backup_test.cc LIBS handeye_backup_command)
handeye_add_test(openapi_test openapi_test.cc LIBS handeye_openapi handeye_api)
handeye_add_test(refine_test refine_test.cc LIBS handeye_api nlohmann_json::nlohmann_json)
handeye_add_test(eiv_stop_cost_test eiv_stop_cost_test.cc)
handeye_add_test(warm_start_test warm_start_test.cc LIBS handeye_api nlohmann_json::nlohmann_json)
handeye_add_test(verification_test verification_test.cc)
handeye_add_test(guided_calibration_test guided_calibration_test.cc SLOW)
handeye_add_test(suggest_command_test suggest_command_test.cc LIBS handeye_cli)
handeye_add_test(noise_model_test noise_model_test.cc LIBS handeye_api)
handeye_add_test(noise_acceptance_test noise_acceptance_test.cc SLOW)
handeye_add_test(noise_json_test noise_json_test.cc LIBS handeye_cli)
# The daemon: integration tests that start the real handeyed (HANDEYE_BINARY_DIR/server/handeyed).
# They talk HTTP with cpp-httplib's client (the imported target is per directory, so found here too).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
function(handeye_add_daemon_test name)
  handeye_add_test(${name} ${name}.cc ${ARGN}
                   LIBS PkgConfig::HTTPLIB nlohmann_json::nlohmann_json handeye_solver)
  add_dependencies(${name} handeyed)
endfunction()
handeye_add_daemon_test(daemon_flow_test)
handeye_add_daemon_test(daemon_errors_test)
handeye_add_daemon_test(daemon_auth_test)
handeye_add_daemon_test(daemon_lifecycle_test CONCURRENCY)
handeye_add_daemon_test(daemon_load_test CONCURRENCY SLOW)
handeye_add_daemon_test(daemon_fault_test CONCURRENCY SLOW)
handeye_add_daemon_test(daemon_disk_full_test)
handeye_add_daemon_test(daemon_slow_client_test CONCURRENCY)
handeye_add_daemon_test(daemon_hostile_test)
handeye_add_daemon_test(daemon_guidance_test)
handeye_add_daemon_test(daemon_four_axis_test)
handeye_add_daemon_test(daemon_guard_test)
handeye_add_daemon_test(daemon_shutdown_test CONCURRENCY)
handeye_add_daemon_test(daemon_idle_connections_test CONCURRENCY)
handeye_add_daemon_test(daemon_tls_test CONCURRENCY)
find_package(OpenSSL REQUIRED)
target_link_libraries(daemon_tls_test PRIVATE OpenSSL::SSL)
handeye_add_daemon_test(daemon_integrity_test CONCURRENCY)
target_link_libraries(daemon_integrity_test PRIVATE SQLite::SQLite3)  # tests/sqlite_pages.h
handeye_add_daemon_test(daemon_intake_test)
target_compile_definitions(daemon_intake_test PRIVATE HANDEYE_VERSION="${PROJECT_VERSION}")
handeye_add_daemon_test(daemon_streams_test)
# Two handeyed on one PostgreSQL database, one killed again and again (tests/postgres_fixture.h;
# skipped where PostgreSQL is not installed).
handeye_add_daemon_test(daemon_postgres_test CONCURRENCY SLOW)

# The dashboard in a real browser (tests/dashboard: Debian's chromium, headless, driven by
# playwright-core from npm) against a real handeyed; skipped (77) when chromium, node or the npm
# install is missing. Screenshots land in ${PROJECT_BINARY_DIR}/dashboard-screenshots.
add_test(NAME dashboard_browser_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/run_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(dashboard_browser_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
                     RUN_SERIAL TRUE)

# Deployment (deploy/): `cmake --install` into temporary prefixes gives the tree the systemd units
# name, and deploy/Dockerfile passes hadolint or the built-in lint (no Docker engine runs here).
add_test(NAME install_layout_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_layout_test.sh ${PROJECT_BINARY_DIR}
                 ${CMAKE_COMMAND})
set_tests_properties(install_layout_test PROPERTIES TIMEOUT 180)
add_test(NAME dockerfile_lint_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dockerfile_lint_test.sh
                 ${PROJECT_SOURCE_DIR}/deploy/Dockerfile ${PROJECT_BINARY_DIR})
set_tests_properties(dockerfile_lint_test PROPERTIES TIMEOUT 180)

# Every Markdown document (and docs/conventions.md section) a source file cites is in the repository.
add_test(NAME doc_references_test
         COMMAND ${PROJECT_SOURCE_DIR}/deploy/check-doc-refs.sh ${PROJECT_SOURCE_DIR})

# SolveAndRecord (server/session_solver.h) on a real store, without HTTP.
handeye_add_test(session_solver_test session_solver_test.cc LIBS handeye_server SQLite::SQLite3)
handeye_add_test(status_cache_test status_cache_test.cc LIBS handeye_server)
handeye_add_test(lru_map_test lru_map_test.cc LIBS handeye_server)
handeye_add_test(solve_pruning_test solve_pruning_test.cc LIBS handeye_server)
handeye_add_test(background_solve_test background_solve_test.cc LIBS handeye_server CONCURRENCY)
handeye_add_test(solve_scheduler_test solve_scheduler_test.cc LIBS handeye_server CONCURRENCY)
handeye_add_test(calibration_cache_test calibration_cache_test.cc LIBS handeye_server)
handeye_add_test(motion_residuals_test motion_residuals_test.cc LIBS handeye_server SQLite::SQLite3)
handeye_add_test(problems_test problems_test.cc LIBS handeye_server)
handeye_add_test(config_keys_test config_keys_test.cc LIBS handeye_server CLI11::CLI11)
# `handeye solve --format ...` read back by PyYAML and xml.etree and compared with the JSON X to
# 1e-9 (both configurations, m and mm); the document sizes (issue 12). Skipped (77) without PyYAML.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME export_readback_test
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/export_readback_test.py
                   $<TARGET_FILE:handeye> ${PROJECT_SOURCE_DIR}/examples)
  set_tests_properties(export_readback_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  # The README's curl worked example against a real handeyed: every output it shows (issue 12).
  add_test(NAME readme_example_test
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/readme_example_test.py
                   $<TARGET_FILE:handeyed> ${PROJECT_SOURCE_DIR})
  set_tests_properties(readme_example_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
handeye_add_test(stream_alignment_test stream_alignment_test.cc LIBS nlohmann_json::nlohmann_json SLOW)
