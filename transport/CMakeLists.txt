# mitl::transport: the only code that includes DDS headers (docs/design.md §3).
# tinyxml2 (a Fast DDS dependency) reads which participant profile an XML file marks default.
find_package(tinyxml2 REQUIRED)
# OpenSSL (a Fast DDS dependency): HMAC-SHA256 for the run tag and proofs (src/run_secret.hpp).
find_package(OpenSSL REQUIRED)
add_library(mitl_transport STATIC
  src/convert.cpp
  src/fastdds_bus.cpp
  src/fastdds_world_link.cpp
  src/log.cpp
  src/participant_factory.cpp
  src/roster.cpp)
add_library(mitl::transport ALIAS mitl_transport)
target_include_directories(mitl_transport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mitl_transport PUBLIC mitl::core mitl_idl_fastdds PRIVATE tinyxml2::tinyxml2 OpenSSL::Crypto)
set_target_properties(mitl_transport PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Helper agent process for the DDS integration tests (tests/integration/dds_*_test.cpp).
add_executable(mitl_dds_echo_agent echo_agent.cpp)
target_link_libraries(mitl_dds_echo_agent PRIVATE mitl::transport CLI11::CLI11)

# Hostile participant for tests/integration/dds_rogue_test.cpp: garbage on every topic of a run.
# It reuses the private topic helpers (src/dds_util.hpp), so that its names cannot drift.
add_executable(mitl-rogue
  rogue_main.cpp
  rogue/bad_decisions.cpp
  rogue/bad_observations.cpp
  rogue/bad_status_control.cpp
  rogue/malformed.cpp
  rogue/report.cpp
  rogue/rogue.cpp
  rogue/selection.cpp)
target_include_directories(mitl-rogue PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mitl-rogue PRIVATE mitl::transport CLI11::CLI11)

include(${CMAKE_CURRENT_SOURCE_DIR}/tests.cmake)
