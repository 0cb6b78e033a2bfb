# The daemon: HTTP, background solving, configuration, main.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED)

add_library(handeye_server
  config.cc
  config_keys.cc
  daemon.cc
  deadline_server.cc
  deadline_stream.cc
  handlers_ops.cc
  session_gauges.cc
  handlers_poses.cc
  handlers_streams.cc
  intake.cc
  stream_settings.cc
  stream_solver.cc
  stream_view.cc
  handlers_sessions.cc
  handlers_solves.cc
  handlers_verifications.cc
  handlers_suggestions.cc
  suggestions.cc
  drift.cc
  guidance_settings.cc
  solved_model.cc
  http_util.cc
  idle_connections.cc
  request_guard.cc
  metrics.cc
  pair_refusals.cc
  problems.cc
  routes.cc
  routes_checks.cc
  session_json.cc
  session_solver.cc
  solve_pruning.cc
  solve_scheduler.cc
  status_cache.cc
  warm_starts.cc
  tls_session.cc
  stored_repairs.cc
  calibration_views.cc
  calibration_cache.cc
  motion_residuals.cc
)
target_include_directories(handeye_server PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(handeye_server PRIVATE HANDEYE_VERSION="${PROJECT_VERSION}")
target_link_libraries(handeye_server
  PUBLIC handeye_api handeye_storage handeye_openapi PkgConfig::HTTPLIB spdlog::spdlog
         nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE OpenSSL::SSL CLI11::CLI11 handeye_warnings)
handeye_precompile(handeye_server ${PROJECT_SOURCE_DIR}/server/httplib_include.h <nlohmann/json.hpp>
                   <spdlog/spdlog.h> <Eigen/Dense> <Eigen/Geometry> <string> <vector>)

add_executable(handeyed main.cc)
target_link_libraries(handeyed PRIVATE handeye_server handeye_warnings)
install(TARGETS handeyed RUNTIME DESTINATION bin)

# The dashboard (server/ui/): its files become one generated ui_assets.cc (server/ui_assets.h),
# regenerated whenever one of them changes; served at / and /ui/{file}.
set(HANDEYE_UI_FILES index.html style.css app.js api.js geometry.js charts.js views.js guidance.js streams.js create.js)
set(ui_inputs "")
foreach(name IN LISTS HANDEYE_UI_FILES)
  list(APPEND ui_inputs ${CMAKE_CURRENT_SOURCE_DIR}/ui/${name})
endforeach()
string(REPLACE ";" "," ui_files_arg "${HANDEYE_UI_FILES}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/ui_assets.cc
  COMMAND ${CMAKE_COMMAND} -DINPUT_DIR=${CMAKE_CURRENT_SOURCE_DIR}/ui -DFILES=${ui_files_arg}
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/ui_assets.cc
          -P ${CMAKE_CURRENT_SOURCE_DIR}/ui/embed_ui.cmake
  DEPENDS ${ui_inputs} ${CMAKE_CURRENT_SOURCE_DIR}/ui/embed_ui.cmake
  COMMENT "Embedding the dashboard (server/ui)"
  VERBATIM)
add_library(handeye_ui STATIC ${CMAKE_CURRENT_BINARY_DIR}/ui_assets.cc ui_assets.h)
target_include_directories(handeye_ui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(handeye_ui PRIVATE handeye_warnings)
target_link_libraries(handeye_server PRIVATE handeye_ui)
