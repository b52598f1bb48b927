# The `mitl` command line: one file per subcommand, main() only dispatches.
add_executable(mitl
  check_command.cpp
  cli_support.cpp
  decompose_command.cpp
  experiment_command.cpp
  experiment_runner.cpp
  generate_command.cpp
  launch_command.cpp
  main.cpp
  plan_command.cpp
  planning_study.cpp
  netns_hosts.cpp
  process_group.cpp
  render_command.cpp
  replay_command.cpp
  replay_page.cpp
  run_summary.cpp
  shm_ports.cpp
  sim_command.cpp
  svg_writer.cpp
  sweep_report.cpp
  task_command.cpp
  trace_command.cpp
  trace_reader.cpp)
target_link_libraries(mitl PRIVATE mitl::agents mitl::world mitl::protocol CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(mitl PRIVATE MITL_VERSION="${PROJECT_VERSION}")
include(replay/assets.cmake)
if(MITL_WITH_CYCLONE)
  target_compile_definitions(mitl PRIVATE MITL_HAVE_CYCLONE=1)
endif()
