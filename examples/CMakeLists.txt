# One executable per examples/2d/*.cpp and examples/3d/*.cpp. The target of examples/2d/foo.cpp
# is example_2d_foo; its binary is build/examples/2d/foo. Examples link pfsph::pfsph, and
# pfsph::io where it exists (for writing output).
set(pfsph_example_libraries pfsph::pfsph)
if(TARGET pfsph::io)
  list(APPEND pfsph_example_libraries pfsph::io)
endif()

foreach(dim 2d 3d)
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${dim}/*.cpp")
  foreach(source IN LISTS sources)
    get_filename_component(name "${source}" NAME_WE)
    pfsph_add_program(example_${dim}_${name}
      SOURCES "${source}"
      LIBRARIES ${pfsph_example_libraries}
      OUTPUT_NAME ${name}
      OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/${dim}")
  endforeach()
endforeach()
