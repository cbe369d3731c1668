# One executable per benchmarks/*.cpp, named after the file (build/benchmarks/<name>), linked
# with pfsph::io (pfsph::pfsph without it) and given PFSPH_SOURCE_DIR to find scenes/.
# Files named gbench_*.cpp are Google Benchmark programs and also link benchmark::benchmark
# (they write their own main, to set up Kokkos); they are skipped if Google Benchmark is absent.
file(GLOB pfsph_benchmark_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
find_package(benchmark QUIET)

foreach(source IN LISTS pfsph_benchmark_sources)
  get_filename_component(name "${source}" NAME_WE)
  set(libraries pfsph::pfsph)
  if(TARGET pfsph::io)
    list(APPEND libraries pfsph::io)
  endif()
  if(name MATCHES "^gbench_")
    if(NOT TARGET benchmark::benchmark)
      message(STATUS "pfsph: ${name} skipped (Google Benchmark not found)")
      continue()
    endif()
    list(APPEND libraries benchmark::benchmark)
  endif()
  pfsph_add_program(${name} SOURCES "${source}" LIBRARIES ${libraries})
  target_compile_definitions(${name} PRIVATE PFSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
