# mitl::protocol: the run protocol between the world and the agents, free of any middleware
# (docs/design.md §3): the wire samples as plain values, their validation and conversion to the
# core messages, the run's secret and proofs, and the two sessions (WorldSession, AgentSession)
# that hold every rule about whom to follow and what to accept. The DDS adapters in transport/
# only feed it values; its unit tests need no DDS.
# OpenSSL: HMAC-SHA256 for the run tag and the proofs (run_proof.cpp).
find_package(OpenSSL REQUIRED)
add_library(mitl_protocol STATIC
  src/agent_session.cpp
  src/convert.cpp
  src/log.cpp
  src/roster.cpp
  src/run_proof.cpp
  src/task_desk.cpp
  src/world_claims.cpp
  src/world_session.cpp
  src/wire_size.cpp)
add_library(mitl::protocol ALIAS mitl_protocol)
target_include_directories(mitl_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mitl_protocol PUBLIC mitl::core PRIVATE OpenSSL::Crypto)
set_target_properties(mitl_protocol PROPERTIES POSITION_INDEPENDENT_CODE ON)
