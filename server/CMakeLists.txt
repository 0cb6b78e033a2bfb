# The daemon: HTTP, background solving, configuration, main.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)

add_library(handeye_server
  config.cc
  daemon.cc
  handlers_ops.cc
  handlers_poses.cc
  handlers_sessions.cc
  handlers_solves.cc
  http_util.cc
  metrics.cc
  routes.cc
  session_json.cc
  session_solver.cc
  solve_scheduler.cc
  status_cache.cc
)
target_include_directories(handeye_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(handeye_server
  PUBLIC handeye_api handeye_storage handeye_openapi PkgConfig::HTTPLIB spdlog::spdlog
         nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE CLI11::CLI11 handeye_warnings)

add_executable(handeyed main.cc)
target_link_libraries(handeyed PRIVATE handeye_server handeye_warnings)
install(TARGETS handeyed RUNTIME DESTINATION bin)
