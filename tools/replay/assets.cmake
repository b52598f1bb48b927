# The replay page's sources (replay.html, replay.css, replay.js) compiled into `mitl`: a header
# generated at build time, regenerated when any of them changes. Included from
# tools/CMakeLists.txt after the mitl target is defined.
set(MITL_REPLAY_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/replay/replay.html
  ${CMAKE_CURRENT_SOURCE_DIR}/replay/replay.css
  ${CMAKE_CURRENT_SOURCE_DIR}/replay/replay.js)
set(MITL_REPLAY_HEADER ${CMAKE_CURRENT_BINARY_DIR}/replay_generated/replay_assets.hpp)
add_custom_command(
  OUTPUT ${MITL_REPLAY_HEADER}
  COMMAND ${CMAKE_COMMAND} -DSRC_DIR=${CMAKE_CURRENT_SOURCE_DIR}/replay -DOUT=${MITL_REPLAY_HEADER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/replay/embed_assets.cmake
  DEPENDS ${MITL_REPLAY_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/replay/embed_assets.cmake
  COMMENT "Embedding the replay page (tools/replay/)"
  VERBATIM)
target_sources(mitl PRIVATE ${MITL_REPLAY_HEADER})
target_include_directories(mitl PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/replay_generated)
