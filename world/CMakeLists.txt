add_executable(mitl-world main.cpp)
target_link_libraries(mitl-world PRIVATE mitl::core mitl::transport CLI11::CLI11 nlohmann_json::nlohmann_json)
