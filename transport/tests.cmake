# DDS tests. Their sources sit where tests/CMakeLists.txt globs them
# (tests/unit/transport_*_test.cpp, tests/integration/dds_*_test.cpp), so that file already
# creates one executable per source and registers it with ctest (gtest_discover_tests, label
# "unit" or "integration"), but it links only mitl::core. Defining the same targets here would
# clash, so instead we add what they need once the whole tree is configured: a call deferred to
# the end of the top-level CMakeLists (after add_subdirectory(tests)).
#
# Integration tests get MITL_DDS_ECHO_AGENT (the helper agent executable), MITL_DDS_ROGUE (the
# hostile participant) and MITL_DDS_WORLD (the world arbiter, for tests that run it without
# `mitl launch`); all get MITL_DDS_PROFILE_DIR (deploy/dds, the XML profiles).
function(mitl_transport_attach_tests)
  file(GLOB srcs CONFIGURE_DEPENDS
       ${PROJECT_SOURCE_DIR}/tests/unit/transport_*_test.cpp
       ${PROJECT_SOURCE_DIR}/tests/integration/dds_*_test.cpp)
  foreach(src ${srcs})
    get_filename_component(name ${src} NAME_WE)
    if(TARGET ${name})
      target_link_libraries(${name} PRIVATE mitl::transport)
      target_compile_definitions(${name} PRIVATE
        MITL_DDS_ECHO_AGENT="$<TARGET_FILE:mitl_dds_echo_agent>"
        MITL_DDS_ROGUE="$<TARGET_FILE:mitl-rogue>"
        MITL_DDS_WORLD="$<TARGET_FILE:mitl-world>"
        MITL_DDS_PROFILE_DIR="${PROJECT_SOURCE_DIR}/deploy/dds")
      add_dependencies(${name} mitl_dds_echo_agent mitl-rogue mitl-world)
    endif()
  endforeach()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL mitl_transport_attach_tests)
