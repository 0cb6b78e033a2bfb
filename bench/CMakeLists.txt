# Benchmarks and reference generators. Nothing here is a dependency of the solver or the tests.
add_executable(solver_bench solver_bench.cc)
target_link_libraries(solver_bench PRIVATE handeye_solver benchmark::benchmark handeye_warnings)

# Generator of tests/data/opencv_reference.json (OpenCV's calibrateHandEye on fixed simulated runs).
# Built only where OpenCV happens to be installed; the fixture it writes is checked in, so the
# cross-check test itself needs no OpenCV.
find_package(OpenCV QUIET COMPONENTS core calib3d)
if(OpenCV_FOUND)
  add_executable(opencv_reference opencv_reference.cc)
  target_include_directories(opencv_reference SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(opencv_reference PRIVATE handeye_solver ${OpenCV_LIBS} handeye_warnings)
endif()

# Pairs stored per second through the store (1- and 100-pair transactions, FULL and NORMAL) beside a
# raw sqlite3 insert loop.
add_executable(storage_bench storage_bench.cc)
target_link_libraries(storage_bench PRIVATE handeye_storage SQLite::SQLite3 benchmark::benchmark
                      handeye_warnings)
