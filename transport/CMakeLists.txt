# mitl::transport: the only code that includes DDS headers (docs/design.md §3). It pairs the
# middleware-free sessions of protocol/ with one adapter per vendor:
#   fastdds/  eProsima Fast DDS 2.9 (always)
#   cyclone/  Eclipse Cyclone DDS 0.10 through its C API (MITL_WITH_CYCLONE=ON)
# tinyxml2 (a Fast DDS dependency) reads which participant profile an XML file marks default.
find_package(tinyxml2 REQUIRED)

# The discovery modes (mitl/transport/discovery.hpp): no DDS, used by both vendors' participant
# creation and by the executables' flag checks, so a library of its own below all of them.
add_library(mitl_transport_discovery STATIC src/discovery.cpp)
target_include_directories(mitl_transport_discovery PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
set_target_properties(mitl_transport_discovery PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(mitl_transport_fastdds STATIC
  fastdds/fastdds_agent_adapter.cpp
  fastdds/fastdds_log.cpp
  fastdds/fastdds_operator.cpp
  fastdds/fastdds_wire.cpp
  fastdds/fastdds_world_adapter.cpp
  fastdds/participant_factory.cpp)
# fastdds/ is private to the transport, but the DDS tests, the rogue participant and the
# benchmarks reuse its topic and QoS helpers so that their names and QoS cannot drift.
target_include_directories(mitl_transport_fastdds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                                         ${CMAKE_CURRENT_SOURCE_DIR}/fastdds
                                                  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mitl_transport_fastdds PUBLIC mitl::protocol mitl_idl_fastdds mitl_transport_discovery
                                             PRIVATE tinyxml2::tinyxml2)
set_target_properties(mitl_transport_fastdds PROPERTIES POSITION_INDEPENDENT_CODE ON)

set(MITL_TRANSPORT_SOURCES src/dds_bus.cpp src/dds_world_link.cpp src/vendor.cpp)
if(MITL_WITH_CYCLONE)
  add_subdirectory(cyclone)
else()
  list(APPEND MITL_TRANSPORT_SOURCES src/no_cyclone.cpp)
endif()
add_library(mitl_transport STATIC ${MITL_TRANSPORT_SOURCES})
add_library(mitl::transport ALIAS mitl_transport)
target_include_directories(mitl_transport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mitl_transport PUBLIC mitl::protocol mitl_transport_discovery PRIVATE mitl_transport_fastdds)
if(MITL_WITH_CYCLONE)
  target_link_libraries(mitl_transport PRIVATE mitl_transport_cyclone)
  target_compile_definitions(mitl_transport PRIVATE MITL_HAVE_CYCLONE=1)
endif()
set_target_properties(mitl_transport PROPERTIES POSITION_INDEPENDENT_CODE ON)
