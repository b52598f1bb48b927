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

# The same IDL -> C for the Cyclone DDS backend (MITL_WITH_CYCLONE), into its own directory
# ${CMAKE_BINARY_DIR}/gen/cyclone: idlc also writes mitl.h, and the two must not meet on one
# include path. Not CycloneDDS's idlc_generate(): it writes into the current binary directory
# and makes an INTERFACE library whose C sources every consumer compiles again, with our warnings.
# -t: no type information in the topic descriptors, as on the Fast DDS side (no -typeobject):
# endpoints match by type name ("mitl_wire::Observation", the same for both generators) and
# discovery carries no TYPE_INFORMATION.
if(MITL_WITH_CYCLONE)
  # idlc generates C; the rest of the project is C++ only.
  enable_language(C)
  find_package(CycloneDDS REQUIRED)
  find_program(CYCLONE_IDLC_EXECUTABLE idlc REQUIRED)  # Debian: cyclonedds-tools
  set(MITL_CYCLONE_GEN_DIR ${CMAKE_BINARY_DIR}/gen/cyclone)
  add_custom_command(
    OUTPUT ${MITL_CYCLONE_GEN_DIR}/mitl.c ${MITL_CYCLONE_GEN_DIR}/mitl.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${MITL_CYCLONE_GEN_DIR}
    COMMAND ${CYCLONE_IDLC_EXECUTABLE} -t -o ${MITL_CYCLONE_GEN_DIR} ${MITL_IDL_FILE}
    DEPENDS ${MITL_IDL_FILE}
    COMMENT "idlc mitl.idl"
    VERBATIM)
  add_library(mitl_idl_cyclone STATIC ${MITL_CYCLONE_GEN_DIR}/mitl.c ${MITL_CYCLONE_GEN_DIR}/mitl.h)
  add_library(mitl::idl_cyclone ALIAS mitl_idl_cyclone)
  # Generated, like the Fast DDS code above: no warnings, SYSTEM include.
  target_compile_options(mitl_idl_cyclone PRIVATE -w)
  target_include_directories(mitl_idl_cyclone SYSTEM PUBLIC ${MITL_CYCLONE_GEN_DIR})
  target_link_libraries(mitl_idl_cyclone PUBLIC CycloneDDS::ddsc)
  set_target_properties(mitl_idl_cyclone PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()
