# libmitl-core: pure C++20, no middleware, no I/O threads (docs/design.md §3). One folder per
# module under src/, mirrored by include/mitl/<module>/:
#   base      errors, results, diagnostics
#   model     cells, grid, regions, scenario (YAML), weighted transition system, messages, links,
#             timed paths
#   formula   MITL formulas, parser, missions, monitor, verdicts
#   planning  synthesis (exact DP, brute-force oracle), replanning, centralized baseline
#   exchange  decomposition into tasks and requests, sweeps and the exchange bound
#   experiment  campaigns (`mitl experiment`): parser, run matrix, run metrics, statistics, results
#   trace     the recording and its JSON trace format: writer, reader, checker
#   journal   the run journal: an MCAP writer and reader (from the specification), the journal's
#             channels written as the run goes, and read back into a trace
#   runtime   the ports between world and agents (AgentBus, WorldLink, Agent), InMemoryBus
add_library(mitl_core STATIC
  src/base/diagnostic.cpp
  src/model/grid.cpp
  src/model/link.cpp
  src/model/region.cpp
  src/model/scenario.cpp
  src/model/scenario_tasks.cpp
  src/model/scenario_generator.cpp
  src/model/timed_path.cpp
  src/model/wts.cpp
  src/model/yaml_reader.cpp
  src/formula/formula.cpp
  src/formula/formula_lexer.cpp
  src/formula/formula_parser.cpp
  src/formula/mission.cpp
  src/formula/monitor.cpp
  src/formula/verdict.cpp
  src/formula/term_timeline.cpp
  src/planning/central.cpp
  src/planning/central_scenario.cpp
  src/planning/replan.cpp
  src/planning/synth.cpp
  src/planning/synth_brute_force.cpp
  src/exchange/decompose.cpp
  src/exchange/task_intake.cpp
  src/exchange/task_arrivals.cpp
  src/exchange/agile_plan.cpp
  src/exchange/scenario_sweep.cpp
  src/exchange/sweep.cpp
  src/experiment/campaign.cpp
  src/experiment/experiment_stats.cpp
  src/experiment/experiment_summary.cpp
  src/experiment/fault_spec.cpp
  src/experiment/hosts_file.cpp
  src/experiment/planning_study.cpp
  src/experiment/planning_study_run.cpp
  src/experiment/results_table.cpp
  src/experiment/run_matrix.cpp
  src/experiment/run_metrics.cpp
  src/experiment/run_result.cpp
  src/trace/json_fields.cpp
  src/trace/replan_checker.cpp
  src/trace/trace.cpp
  src/trace/trace_check.cpp
  src/trace/trace_event_reader.cpp
  src/trace/trace_reader.cpp
  src/journal/journal_json.cpp
  src/journal/journal_reader.cpp
  src/journal/journal_schemas.cpp
  src/journal/journal_writer.cpp
  src/journal/mcap_reader.cpp
  src/journal/mcap_writer.cpp
  src/runtime/agent_history.cpp
  src/runtime/in_memory_bus.cpp
  src/runtime/replay_bus.cpp
  src/runtime/promising_agent.cpp)
add_library(mitl::core ALIAS mitl_core)
target_include_directories(mitl_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
find_package(ZLIB REQUIRED)  # crc32() for MCAP's CRC-32 fields
target_link_libraries(mitl_core PRIVATE yaml-cpp nlohmann_json::nlohmann_json ZLIB::ZLIB)
set_target_properties(mitl_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
