# Wire types (mitl.idl) -> C++ with fastddsgen at build time, into ${CMAKE_BINARY_DIR}/gen/fastdds.
# No -typeobject: Cyclone 0.10 rejects the TYPE_INFORMATION parameter Fast DDS would announce
# (shared/notes/dds.md), and nothing here uses ContentFilteredTopic.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

set(MITL_IDL_FILE ${CMAKE_CURRENT_SOURCE_DIR}/mitl.idl)
set(MITL_GEN_DIR ${CMAKE_BINARY_DIR}/gen/fastdds)
set(MITL_GEN_SOURCES ${MITL_GEN_DIR}/mitl.cxx ${MITL_GEN_DIR}/mitlPubSubTypes.cxx)
set(MITL_GEN_HEADERS ${MITL_GEN_DIR}/mitl.h ${MITL_GEN_DIR}/mitlPubSubTypes.h)

add_custom_command(
  OUTPUT ${MITL_GEN_SOURCES} ${MITL_GEN_HEADERS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${MITL_GEN_DIR}
  COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -d ${MITL_GEN_DIR} ${MITL_IDL_FILE}
  DEPENDS ${MITL_IDL_FILE}
  WORKING_DIRECTORY ${MITL_GEN_DIR}
  COMMENT "fastddsgen mitl.idl"
  VERBATIM)

add_library(mitl_idl_fastdds STATIC ${MITL_GEN_SOURCES} ${MITL_GEN_HEADERS})
add_library(mitl::idl_fastdds ALIAS mitl_idl_fastdds)
# Generated code is not ours: no warnings for it, and SYSTEM so that its headers do not warn
# inside our -Wall -Wextra -Wpedantic translation units either.
target_compile_options(mitl_idl_fastdds PRIVATE -w)
target_include_directories(mitl_idl_fastdds SYSTEM PUBLIC ${MITL_GEN_DIR})
target_link_libraries(mitl_idl_fastdds PUBLIC fastrtps fastcdr)
set_target_properties(mitl_idl_fastdds PROPERTIES POSITION_INDEPENDENT_CODE ON)
