# The world arbiter's rules (moves, links, radio gating, faults, the recorder) and the lockstep
# loop, over mitl::core; it sees agents only through mitl::AgentBus, never through agents/.
add_library(mitl_world STATIC
  src/journal_recorder.cpp
  src/link_index.cpp
  src/lockstep.cpp
  src/world.cpp)
add_library(mitl::world ALIAS mitl_world)
target_include_directories(mitl_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(Threads REQUIRED)
target_link_libraries(mitl_world PUBLIC mitl::core Threads::Threads)
set_target_properties(mitl_world PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(TARGET mitl::transport)
  add_executable(mitl-world main.cpp)
  target_link_libraries(mitl-world PRIVATE mitl::world mitl::transport CLI11::CLI11 nlohmann_json::nlohmann_json)
endif()
