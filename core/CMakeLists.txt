# libmitl-core: pure C++20, no middleware, no I/O threads (docs/design.md §3).
file(GLOB MITL_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(mitl_core STATIC ${MITL_CORE_SOURCES})
add_library(mitl::core ALIAS mitl_core)
target_include_directories(mitl_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mitl_core PRIVATE yaml-cpp nlohmann_json::nlohmann_json)
set_target_properties(mitl_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
