# DDS benchmarks. They need mitl::transport, while bench/CMakeLists.txt builds only the core
# benchmarks (bench/*_bench.cpp against mitl::core), so they are added from there with
#   if(TARGET mitl::transport) add_subdirectory(dds) endif()
# dds_pingpong: two processes (it forks/execs itself as the pong side); not part of ctest.
add_executable(dds_pingpong ${CMAKE_CURRENT_SOURCE_DIR}/../dds_pingpong.cpp)
target_link_libraries(dds_pingpong PRIVATE mitl::transport mitl_transport_fastdds)
