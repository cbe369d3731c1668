# A minimal project that uses pfsph the two ways a user would:
#   installed:       cmake -S tests/consumer -B b -DCMAKE_PREFIX_PATH=<pfsph prefix> -DKokkos_ROOT=<kokkos>
#   add_subdirectory: cmake -S tests/consumer -B b -DCONSUMER_USE_SUBDIRECTORY=ON
#                       -DPFSPH_SOURCE_DIR=<pfsph source tree> -DKokkos_ROOT=<kokkos>
# tests/test_packaging.cmake drives both from ctest.
cmake_minimum_required(VERSION 3.16)
project(pfsph_consumer LANGUAGES CXX)

option(CONSUMER_USE_SUBDIRECTORY "Use pfsph through add_subdirectory instead of find_package" OFF)
option(CONSUMER_EXPECT_IO "Fail unless pfsph::io is available, and link it" OFF)
set(PFSPH_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../.." CACHE PATH "pfsph source tree")

if(CONSUMER_USE_SUBDIRECTORY)
  add_subdirectory("${PFSPH_SOURCE_DIR}" pfsph)
  foreach(target pfsph_run pfsph_test_main)
    if(TARGET ${target})
      message(FATAL_ERROR "pfsph as a subproject must not build its own programs (${target})")
    endif()
  endforeach()
else()
  find_package(pfsph 0.1 REQUIRED OPTIONAL_COMPONENTS io)
  message(STATUS "consumer: pfsph ${pfsph_VERSION} from ${pfsph_DIR}")
endif()

add_executable(pfsph_consumer main.cpp)
target_link_libraries(pfsph_consumer PRIVATE pfsph::pfsph)
if(CONSUMER_EXPECT_IO)
  if(NOT TARGET pfsph::io)
    message(FATAL_ERROR "consumer: pfsph::io expected but not available")
  endif()
  target_link_libraries(pfsph_consumer PRIVATE pfsph::io)
endif()
# bin/pfsph_consumer for every generator ($<0:> keeps multi-config generators from adding a
# per-configuration folder).
set_target_properties(pfsph_consumer PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/bin$<0:>")
