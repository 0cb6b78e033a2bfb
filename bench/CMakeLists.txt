# Benchmarks and reference generators. Nothing here is a dependency of the solver or the tests.
add_executable(solver_bench solver_bench.cc)
target_link_libraries(solver_bench PRIVATE handeye_solver benchmark::benchmark handeye_warnings)

# Simulated dataset documents of any size, for timing `handeye solve` at scale (bench/scale_bench.sh).
add_executable(scale_dataset scale_dataset.cc)
target_link_libraries(scale_dataset PRIVATE handeye_solver handeye_warnings)

# Generator of tests/data/opencv_reference.json (OpenCV's calibrateHandEye on fixed simulated runs).
# Built only where OpenCV happens to be installed; the fixture it writes is checked in, so the
# cross-check test itself needs no OpenCV.
find_package(OpenCV QUIET COMPONENTS core calib3d)
if(OpenCV_FOUND)
  add_executable(opencv_reference opencv_reference.cc)
  target_include_directories(opencv_reference SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(opencv_reference PRIVATE handeye_solver ${OpenCV_LIBS} handeye_warnings)
  # The served solve's time against OpenCV's calibrateHandEye on the same data, same run.
  add_executable(opencv_speed opencv_speed.cc)
  target_include_directories(opencv_speed SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(opencv_speed PRIVATE handeye_solver ${OpenCV_LIBS} handeye_warnings)
endif()

# Accuracy against the Cramér–Rao bound (issue 5), with OpenCV's methods beside ours when OpenCV is
# installed (a benchmark dependency only).
add_executable(accuracy accuracy.cc noise_accuracy.cc)
target_link_libraries(accuracy PRIVATE handeye_solver handeye_warnings)
if(OpenCV_FOUND)
  target_compile_definitions(accuracy PRIVATE HANDEYE_HAVE_OPENCV)
  target_include_directories(accuracy SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(accuracy PRIVATE ${OpenCV_LIBS})
endif()

# Pairs stored per second through the store (1- and 100-pair transactions, FULL and NORMAL) beside a
# raw sqlite3 insert loop.
add_executable(storage_bench storage_bench.cc)
target_link_libraries(storage_bench PRIVATE handeye_storage SQLite::SQLite3 benchmark::benchmark
                      handeye_warnings)

# The reference server of bench/http_bench.sh: cpp-httplib answering a fixed JSON body on GET and
# POST, configured like handeyed (8 threads, keep-alive, TCP_NODELAY on the listening socket).
pkg_check_modules(HTTPLIB_BENCH REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(Threads REQUIRED)
add_executable(bare_http_server bare_server.cc)
target_link_libraries(bare_http_server PRIVATE PkgConfig::HTTPLIB_BENCH Threads::Threads
                      handeye_warnings)
