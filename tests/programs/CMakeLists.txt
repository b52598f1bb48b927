# Processes that only the DDS tests start; built with the tests, never installed.

# An agent that answers every observation by standing still (tests/integration/dds_*_test.cpp).
add_executable(mitl_dds_echo_agent echo_agent.cpp)
target_link_libraries(mitl_dds_echo_agent PRIVATE mitl::transport CLI11::CLI11)

# A hostile participant: garbage on every topic of a run (tests/integration/dds_rogue_test.cpp).
# It reuses the Fast DDS adapter's topic helpers (transport/fastdds/dds_util.hpp), so that its
# names cannot drift from the real ones.
add_executable(mitl-rogue
  rogue/rogue_main.cpp
  rogue/bad_decisions.cpp
  rogue/bad_observations.cpp
  rogue/bad_status_control.cpp
  rogue/flood.cpp
  rogue/flood_cyclone.cpp
  rogue/flood_fastdds.cpp
  rogue/malformed.cpp
  rogue/replay.cpp
  rogue/report.cpp
  rogue/rogue.cpp
  rogue/selection.cpp)
target_include_directories(mitl-rogue PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mitl-rogue PRIVATE mitl::transport mitl_transport_fastdds CLI11::CLI11)
# The flood can also be written by Cyclone (an outsider with only the IDL and idlc).
if(MITL_WITH_CYCLONE)
  target_compile_definitions(mitl-rogue PRIVATE MITL_ROGUE_WITH_CYCLONE)
  target_include_directories(mitl-rogue PRIVATE ${PROJECT_SOURCE_DIR}/transport/cyclone ${CMAKE_BINARY_DIR}/gen)
  find_package(CycloneDDS REQUIRED)
  target_link_libraries(mitl-rogue PRIVATE mitl_transport_cyclone mitl_idl_cyclone CycloneDDS::ddsc)
endif()
