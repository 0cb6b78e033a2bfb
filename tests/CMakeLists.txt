find_package(GTest REQUIRED)
include(GoogleTest)

# handeye_add_test(name source... [LIBS lib...]): one GoogleTest binary registered with CTest.
function(handeye_add_test name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} handeye_test_support GTest::gtest_main
                        handeye_warnings)
  target_compile_definitions(${name} PRIVATE
    HANDEYE_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
    HANDEYE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    HANDEYE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60)
endfunction()

add_library(handeye_test_support INTERFACE)
target_include_directories(handeye_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(handeye_test_support INTERFACE handeye_solver GTest::gtest)

handeye_add_test(geometry_test geometry_test.cc)
handeye_add_test(solver_accuracy_test solver_accuracy_test.cc)
handeye_add_test(pose_forms_test pose_forms_test.cc LIBS handeye_api)
handeye_add_test(idq_reference_test idq_reference_test.cc)
handeye_add_test(pose_json_test pose_json_test.cc LIBS handeye_api)
handeye_add_test(degeneracy_test degeneracy_test.cc)
handeye_add_test(paper_experiments_test paper_experiments_test.cc LIBS handeye_paper_experiments)
handeye_add_test(dataset_json_test dataset_json_test.cc LIBS handeye_api)
handeye_add_test(real_data_test real_data_test.cc LIBS nlohmann_json::nlohmann_json)
handeye_add_test(solve_command_test solve_command_test.cc LIBS handeye_cli)
handeye_add_test(opencv_crosscheck_test opencv_crosscheck_test.cc LIBS nlohmann_json::nlohmann_json)
handeye_add_test(storage_test storage_test.cc LIBS handeye_storage)
handeye_add_test(storage_open_test storage_open_test.cc LIBS handeye_storage SQLite::SQLite3)
# The crash test kills storage_crash_child again and again (HANDEYE_BINARY_DIR/tests/...).
add_executable(storage_crash_child storage_crash_child.cc)
target_link_libraries(storage_crash_child PRIVATE handeye_storage handeye_test_support
                      handeye_warnings)
handeye_add_test(storage_crash_test storage_crash_test.cc LIBS handeye_storage)
add_dependencies(storage_crash_test storage_crash_child)
handeye_add_test(storage_backup_test storage_backup_test.cc LIBS handeye_backup_command)
handeye_add_test(openapi_test openapi_test.cc LIBS handeye_openapi)
