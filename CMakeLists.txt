cmake_minimum_required(VERSION 3.25)
project(handeye VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HANDEYE_WERROR "Treat compiler warnings as errors (CI builds)" OFF)
set(HANDEYE_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
option(HANDEYE_BUILD_TESTS "Build the test suite" ON)
option(HANDEYE_BUILD_BENCH "Build the benchmarks" ON)
option(HANDEYE_FUZZ "Build the libFuzzer targets (clang)" OFF)
# About half of a translation unit's compile time here is parsing Eigen, nlohmann/json and
# GoogleTest; precompiled, each is parsed once per library (once for all the tests).
option(HANDEYE_PRECOMPILED_HEADERS "Precompile the heavy third-party headers" ON)

add_library(handeye_warnings INTERFACE)
target_compile_options(handeye_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
                       # Embedded assets (OpenAPI, dashboard) are long string literals; GCC and
                       # Clang take any length, the 65536 of -Wpedantic is a portability note.
                       -Wno-overlength-strings)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports false -Wrestrict, -Wstringop-overflow and -Warray-bounds positives inside
  # std::string's inlined memcpy at -O3 (GCC bugs 105329, 105651), more often with precompiled
  # headers; ASan checks the real bounds at run time.
  target_compile_options(handeye_warnings INTERFACE -Wno-restrict -Wno-stringop-overflow
                         -Wno-array-bounds)
endif()
if(HANDEYE_WERROR)
  target_compile_options(handeye_warnings INTERFACE -Werror)
endif()
if(HANDEYE_SANITIZE)
  # -O1 with line tables: all the sanitizers' reports need, and under half the compile time of
  # -O2 -g (full debug info's variable tracking dominates on the large test files).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -gline-tables-only -DNDEBUG")
  else()
    set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g1 -DNDEBUG")
  endif()
  add_compile_options(-fsanitize=${HANDEYE_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${HANDEYE_SANITIZE})
endif()
if(HANDEYE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HANDEYE_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage for the fuzzers in all our code
endif()

# handeye_precompile(target header...): precompiled headers for a library of several files.
function(handeye_precompile target)
  if(HANDEYE_PRECOMPILED_HEADERS)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

add_subdirectory(solver)
add_subdirectory(storage)
add_subdirectory(api)
add_subdirectory(tools)
add_subdirectory(server)

if(HANDEYE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HANDEYE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(HANDEYE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
add_subdirectory(deploy)
