# Tests mirror the modules: unit/<module>/<name>_test.cpp (label "unit"), integration/ (label
# "integration": real processes), netns/ (label "netns": several network namespaces, root),
# fuzz/ (libFuzzer, MITL_FUZZ=ON), programs/ (processes only the tests start: an echo agent and
# a hostile participant). Every source is listed: nothing is picked up by a glob.
include(GoogleTest)

# mitl_add_test(NAME SOURCE LABEL [DDS] LIBS ...): one GoogleTest executable registered with ctest.
# DDS: it creates DDS participants or processes, so it is serialized with the others that do
# (they share /dev/shm and the machine's ports).
function(mitl_add_test name src label)
  cmake_parse_arguments(T "DDS" "" "LIBS" ${ARGN})
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main GTest::gmock
                                        nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE MITL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             MITL_BINARY_DIR="${PROJECT_BINARY_DIR}"
                                             MITL_CLI="$<TARGET_FILE:mitl>")
  if(label STREQUAL "integration")
    add_dependencies(${name} mitl)
  endif()
  if(T_DDS)
    gtest_discover_tests(${name} PROPERTIES LABELS ${label} RESOURCE_LOCK dds DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# ---- unit: core ----
foreach(t agile_plan campaign central decompose exchange_bound experiment_stats formula_parser formula_printer hosts_file link mission monitor multi_agile replan scenario
          planning_campaign scenario_generator scenario_sweep soundness online_task task_arrivals sweep synth term_timeline timed_path trace trace_reader mcap)
  mitl_add_test(${t}_test unit/core/${t}_test.cpp unit LIBS mitl::core mitl::world mitl::agents)
endforeach()
# ---- unit: world (with the agents over InMemoryBus) ----
foreach(t world simulation lookahead link_index journal restart)
  mitl_add_test(${t}_test unit/world/${t}_test.cpp unit LIBS mitl::world mitl::agents)
endforeach()
# ---- unit: protocol (the sessions and the wire rules, no DDS) ----
foreach(t convert run_secret world_session agent_session task_desk)
  mitl_add_test(protocol_${t}_test unit/protocol/${t}_test.cpp unit LIBS mitl::protocol)
endforeach()

# ---- integration: the command line ----
foreach(t cli experiment experiment_planning generate journal_node render replay)
  mitl_add_test(${t}_test integration/${t}_test.cpp integration LIBS mitl::world mitl::agents mitl::protocol)
endforeach()

if(MITL_WITH_DDS)
  add_subdirectory(programs)
  # ---- unit: transport (DDS participants in the test process) ----
  foreach(t guarded_type profiles wire_size)
    mitl_add_test(transport_${t}_test unit/transport/${t}_test.cpp unit DDS LIBS mitl::transport mitl_transport_fastdds)
    target_compile_definitions(transport_${t}_test PRIVATE MITL_DDS_PROFILE_DIR="${PROJECT_SOURCE_DIR}/deploy/dds")
  endforeach()
  # ---- integration: DDS processes ----
  foreach(t dds_bus dds_rogue dds_secret experiment_launch launch)
    mitl_add_test(${t}_test integration/${t}_test.cpp integration DDS
                  LIBS mitl::world mitl::agents mitl::transport mitl_transport_fastdds)
    target_compile_definitions(${t}_test PRIVATE
      MITL_DDS_ECHO_AGENT="$<TARGET_FILE:mitl_dds_echo_agent>"
      MITL_DDS_ROGUE="$<TARGET_FILE:mitl-rogue>"
      MITL_DDS_WORLD="$<TARGET_FILE:mitl-world>"
      MITL_DDS_PROFILE_DIR="${PROJECT_SOURCE_DIR}/deploy/dds")
    add_dependencies(${t}_test mitl_dds_echo_agent mitl-rogue mitl-world mitl-heavy mitl-agile mitl-operator)
  endforeach()
  # ---- integration: discovery without multicast (--discovery server | peers, deploy/dds files) ----
  mitl_add_test(discovery_test integration/discovery_test.cpp integration DDS LIBS mitl_transport_fastdds)
  target_compile_definitions(discovery_test PRIVATE MITL_WORLD_EXE="$<TARGET_FILE:mitl-world>"
                                                    MITL_HEAVY_EXE="$<TARGET_FILE:mitl-heavy>"
                                                    MITL_AGILE_EXE="$<TARGET_FILE:mitl-agile>")
  if(MITL_WITH_CYCLONE)
    target_compile_definitions(discovery_test PRIVATE MITL_HAVE_CYCLONE=1)
  endif()
  add_dependencies(discovery_test mitl-world mitl-heavy mitl-agile)
  # The case study across network namespaces (label "netns"; needs root, else skipped).
  add_subdirectory(netns)
endif()

if(MITL_FUZZ)
  add_subdirectory(fuzz)
endif()
