# The robots' controllers: deterministic state machines over mitl::core (docs/design.md §3).
# The same objects run in `mitl sim` (InMemoryBus) and in one process per robot over DDS.
add_library(mitl_agents STATIC
  src/agile_agent.cpp
  src/heavy_agent.cpp
  src/make_agent.cpp
  src/shared_knowledge.cpp)
add_library(mitl::agents ALIAS mitl_agents)
target_include_directories(mitl_agents PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mitl_agents PUBLIC mitl::core)
set_target_properties(mitl_agents PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(TARGET mitl::transport)
  # One process per robot. The same main() serves both kinds; MITL_AGENT_KIND says which kind
  # the executable accepts, so `mitl-heavy --robot R0` is refused instead of silently running R0.
  foreach(kind heavy agile)
    add_executable(mitl-${kind} agent_main.cpp)
    target_link_libraries(mitl-${kind} PRIVATE mitl::agents mitl::transport CLI11::CLI11)
    target_compile_definitions(mitl-${kind} PRIVATE MITL_AGENT_KIND="${kind}")
  endforeach()
endif()
