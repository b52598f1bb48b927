# DDS benchmarks. They need mitl::transport, while bench/CMakeLists.txt builds only the core
# benchmarks (bench/*_bench.cpp against mitl::core), so they are added from there with
#   if(TARGET mitl::transport) add_subdirectory(dds) endif()
# dds_pingpong: two processes (it forks/execs itself as the pong side); not part of ctest.
# Each side on Fast DDS or, with MITL_WITH_CYCLONE, Cyclone DDS (--ping-vendor/--pong-vendor).
add_executable(dds_pingpong ${CMAKE_CURRENT_SOURCE_DIR}/../dds_pingpong.cpp)
target_include_directories(dds_pingpong PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dds_pingpong PRIVATE mitl::transport mitl_transport_fastdds)

if(TARGET mitl_transport_cyclone)
  # The Cyclone side in a library of its own: idlc's mitl.h (gen/cyclone) and fastddsgen's
  # (gen/fastdds) must not meet on one include path. It reuses the transport's Cyclone
  # participant and QoS (transport/cyclone, whose include directory is private to its target)
  # so that the benchmark cannot drift from what the run uses.
  find_package(CycloneDDS REQUIRED)
  add_library(dds_pingpong_cyclone STATIC cyclone_pingpong.cpp)
  target_include_directories(dds_pingpong_cyclone PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                  PRIVATE ${PROJECT_SOURCE_DIR}/transport/cyclone)
  target_link_libraries(dds_pingpong_cyclone PUBLIC mitl::transport
                                             PRIVATE mitl_transport_cyclone mitl_idl_cyclone CycloneDDS::ddsc)
  target_link_libraries(dds_pingpong PRIVATE dds_pingpong_cyclone)
  target_compile_definitions(dds_pingpong PRIVATE MITL_HAVE_CYCLONE=1)
endif()
