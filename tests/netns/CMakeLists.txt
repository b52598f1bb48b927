# The paper case study with the world and the robots on three "hosts" (network namespaces
# joined by a bridge, made by `mitl launch --hosts deploy/hosts/three_hosts.yaml`), without
# faults, with a partition and with packet loss, label "netns". Needs root and iproute2 (the
# faults also nftables) at run time; skips otherwise.
add_executable(netns_test netns_test.cpp)
target_include_directories(netns_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(netns_test PRIVATE mitl::protocol GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(netns_test PRIVATE MITL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                              MITL_CLI="$<TARGET_FILE:mitl>"
                                              MITL_WORLD_EXE="$<TARGET_FILE:mitl-world>"
                                              MITL_HEAVY_EXE="$<TARGET_FILE:mitl-heavy>"
                                              MITL_AGILE_EXE="$<TARGET_FILE:mitl-agile>")
add_dependencies(netns_test mitl mitl-world mitl-heavy mitl-agile)
# RESOURCE_LOCK dds: serialized with the other tests that start DDS processes. TIMEOUT: the
# test gives up on a launch after 45 s (SIGTERM: the launch deletes its namespaces); a SIGKILLed
# test's launch gets SIGTERM too (PR_SET_PDEATHSIG), and a --hosts launch that was SIGKILLed
# itself has its namespaces removed by the next one.
gtest_discover_tests(netns_test PROPERTIES LABELS netns RESOURCE_LOCK dds TIMEOUT 60 DISCOVERY_TIMEOUT 60)
