# One process per robot. The same main() serves both kinds; MITL_AGENT_KIND says which kind the
# executable accepts, so `mitl-heavy --robot R0` is refused instead of silently running R0.
foreach(kind heavy agile)
  add_executable(mitl-${kind} agent_main.cpp)
  target_link_libraries(mitl-${kind} PRIVATE mitl::core mitl::transport CLI11::CLI11)
  target_compile_definitions(mitl-${kind} PRIVATE MITL_AGENT_KIND="${kind}")
endforeach()
