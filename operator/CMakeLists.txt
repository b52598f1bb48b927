# mitl-operator: live task injection (`mitl task` runs it), a Fast DDS participant.
add_executable(mitl-operator operator_main.cpp)
target_link_libraries(mitl-operator PRIVATE mitl::transport mitl_transport_fastdds mitl::core CLI11::CLI11)
