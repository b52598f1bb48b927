file(GLOB MITL_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(mitl ${MITL_CLI_SOURCES})
target_link_libraries(mitl PRIVATE mitl::core mitl::run_secret CLI11::CLI11 nlohmann_json::nlohmann_json)
