# One GoogleTest executable per tests/unit/<module>_test.cpp, label "unit".
include(GoogleTest)
file(GLOB MITL_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*_test.cpp)
# transport_* and dds_* tests need the DDS transport (transport/tests.cmake links it to them).
if(NOT MITL_WITH_DDS)
  list(FILTER MITL_UNIT_TESTS EXCLUDE REGEX "/(transport|dds)_[^/]*$")
endif()
foreach(src ${MITL_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE mitl::core GTest::gtest GTest::gtest_main GTest::gmock nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE MITL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             MITL_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(name MATCHES "^transport_")
    # Creates DDS participants: serialized with the process tests that watch /dev/shm.
    gtest_discover_tests(${name} PROPERTIES LABELS unit RESOURCE_LOCK dds DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

# Integration tests run the real executables (label "integration").
file(GLOB MITL_INTEGRATION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/integration/*_test.cpp)
if(NOT MITL_WITH_DDS)
  list(FILTER MITL_INTEGRATION_TESTS EXCLUDE REGEX "/(transport|dds|launch)_[^/]*$")
endif()
foreach(src ${MITL_INTEGRATION_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE mitl::core GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE MITL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             MITL_BINARY_DIR="${PROJECT_BINARY_DIR}"
                                             MITL_CLI="$<TARGET_FILE:mitl>")
  add_dependencies(${name} mitl)
  foreach(exe mitl-world mitl-heavy mitl-agile)
    if(TARGET ${exe})
      add_dependencies(${name} ${exe})
    endif()
  endforeach()
  # Tests that start DDS processes share /dev/shm and the machine's ports: one at a time.
  if(name MATCHES "^(launch|dds)_")
    gtest_discover_tests(${name} PROPERTIES LABELS integration RESOURCE_LOCK dds DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS integration DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

# The case study across network namespaces (label "netns"; needs root, else skipped).
if(MITL_WITH_DDS)
  add_subdirectory(netns)
endif()

if(MITL_FUZZ)
  add_subdirectory(fuzz)
endif()
