# The paper's simulation experiments (docs/conventions.md "Simulation scenarios") and the SVG plot
# writer they use; called by `handeye simulate paper`.
add_library(handeye_paper_experiments paper_experiments.cc scara_experiment.cc
                                      experiment_output.cc svg_plot.cc)
target_include_directories(handeye_paper_experiments PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(handeye_paper_experiments PUBLIC handeye_solver PRIVATE handeye_warnings)

# `handeye solve` as a library, so tests can run it in-process.
# `handeye simulate stream` is here too (a dataset generator, no experiment).
add_library(handeye_cli solve_command.cc solve_stream.cc suggest_command.cc
                        simulate_stream_command.cc)
target_include_directories(handeye_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(handeye_cli PUBLIC handeye_api PRIVATE handeye_warnings)

add_executable(handeye handeye_main.cc)
target_compile_definitions(handeye PRIVATE HANDEYE_VERSION="${PROJECT_VERSION}")
target_link_libraries(handeye PRIVATE handeye_cli handeye_paper_experiments handeye_backup_command
                      CLI11::CLI11
                      handeye_warnings)
install(TARGETS handeye RUNTIME DESTINATION bin)

# `handeye backup DB OUT` (tools/backup_command.h), on storage's online backup.
add_library(handeye_backup_command backup_command.cc)
target_include_directories(handeye_backup_command PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(handeye_backup_command PUBLIC handeye_storage PRIVATE handeye_warnings)
