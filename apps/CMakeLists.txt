# One executable per apps/*.cpp (the runner is apps/pfsph_run.cpp), named after the file and
# linked with pfsph::io. Installed into <prefix>/bin.
file(GLOB pfsph_app_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
if(pfsph_app_sources AND NOT TARGET pfsph::io)
  message(STATUS "pfsph: apps skipped, they need pfsph::io (nlohmann_json and ZLIB)")
  return()
endif()

foreach(source IN LISTS pfsph_app_sources)
  get_filename_component(name "${source}" NAME_WE)
  pfsph_add_program(${name} SOURCES "${source}" LIBRARIES pfsph::io)
  if(PFSPH_INSTALL)
    install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT pfsph_runtime)
  endif()
endforeach()
