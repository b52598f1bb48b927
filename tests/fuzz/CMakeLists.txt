# One libFuzzer executable per tests/fuzz/<name>_fuzz.cpp, plus a short ctest smoke run of it
# (label "unit", so CI exercises every target for a few seconds). Only built with MITL_FUZZ=ON,
# which instruments everything with -fsanitize=fuzzer-no-link; the targets add libFuzzer's main.
set(MITL_FUZZ_TARGETS campaign_fuzz.cpp formula_fuzz.cpp journal_fuzz.cpp scenario_fuzz.cpp trace_fuzz.cpp wire_fuzz.cpp)
foreach(src ${MITL_FUZZ_TARGETS})
  get_filename_component(name ${src} NAME_WE)
  # wire_* targets decode DDS payloads: they need the transport (MITL_WITH_DDS=ON).
  if(name MATCHES "^wire_" AND NOT TARGET mitl::transport)
    continue()
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE mitl::core)
  if(name MATCHES "^wire_")
    target_link_libraries(${name} PRIVATE mitl::transport mitl_transport_fastdds)
  endif()
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE MITL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  # libFuzzer writes new inputs into its first corpus directory, so that one lives in the build
  # tree; a checked-in seed corpus (tests/fuzz/corpus/<name>/), when present, is read only.
  set(work_corpus ${CMAKE_CURRENT_BINARY_DIR}/${name}_corpus)
  file(MAKE_DIRECTORY ${work_corpus})
  set(corpus_dirs ${work_corpus})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    list(APPEND corpus_dirs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  endif()
  add_test(NAME ${name}_smoke
           COMMAND ${name} -max_total_time=10 -runs=200000 ${corpus_dirs}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(${name}_smoke PROPERTIES LABELS unit TIMEOUT 120)
endforeach()
