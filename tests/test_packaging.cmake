# Packaging test, run by ctest as `cmake -DMODE=... -P test_packaging.cmake`.
#
# MODE=install:      installs the pfsph build tree PFSPH_BINARY_DIR (headers and CMake package
#                    files only) into a staging prefix, moves the prefix elsewhere (the package
#                    must be relocatable), checks that no installed CMake file names the source
#                    or build tree, then builds tests/consumer with find_package(pfsph).
# MODE=subdirectory: builds tests/consumer with add_subdirectory(<pfsph source tree>).
# Either way the consumer program is run. Any failing step fails the test.
cmake_minimum_required(VERSION 3.16)

foreach(var MODE PFSPH_SOURCE_DIR PFSPH_BINARY_DIR WORK_DIR GENERATOR)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "test_packaging.cmake: ${var} not set")
  endif()
endforeach()
if(NOT BUILD_TYPE)
  set(BUILD_TYPE Release)
endif()

function(step what)
  execute_process(COMMAND ${ARGN}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    list(JOIN ARGN " " command)
    message(FATAL_ERROR "packaging (${MODE}): ${what} failed (${rc})\n$ ${command}\n${out}")
  endif()
  message(STATUS "packaging (${MODE}): ${what}: ok")
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

set(consumer_args "")
if(MODE STREQUAL "install")
  set(stage "${WORK_DIR}/stage")
  set(prefix "${WORK_DIR}/prefix")
  step("install" ${CMAKE_COMMAND} --install "${PFSPH_BINARY_DIR}" --config ${BUILD_TYPE}
    --prefix "${stage}" --component pfsph_development)
  file(RENAME "${stage}" "${prefix}")

  foreach(expected include/pfsph/version.hpp)
    if(NOT EXISTS "${prefix}/${expected}")
      message(FATAL_ERROR "packaging (install): ${expected} was not installed")
    endif()
  endforeach()
  file(GLOB_RECURSE config_files "${prefix}/*.cmake")
  set(have_config FALSE)
  foreach(file IN LISTS config_files)
    if(file MATCHES "/pfsphConfig\\.cmake$")
      set(have_config TRUE)
    endif()
    file(READ "${file}" text)
    foreach(path "${PFSPH_SOURCE_DIR}" "${PFSPH_BINARY_DIR}" "${stage}")
      string(FIND "${text}" "${path}" at)
      if(NOT at EQUAL -1)
        message(FATAL_ERROR "packaging (install): ${file} names ${path}: not relocatable")
      endif()
    endforeach()
  endforeach()
  if(NOT have_config)
    message(FATAL_ERROR "packaging (install): no pfsphConfig.cmake installed")
  endif()
  list(APPEND consumer_args "-DCMAKE_PREFIX_PATH=${prefix}")
elseif(MODE STREQUAL "subdirectory")
  list(APPEND consumer_args -DCONSUMER_USE_SUBDIRECTORY=ON "-DPFSPH_SOURCE_DIR=${PFSPH_SOURCE_DIR}")
else()
  message(FATAL_ERROR "test_packaging.cmake: MODE must be install or subdirectory")
endif()

# Consumers name their Kokkos the usual way: Kokkos_ROOT if the pfsph build had it, else the
# Kokkos_DIR that pfsph's configure found.
if(KOKKOS_ROOT)
  list(APPEND consumer_args "-DKokkos_ROOT=${KOKKOS_ROOT}")
elseif(Kokkos_DIR)
  list(APPEND consumer_args "-DKokkos_DIR=${Kokkos_DIR}")
endif()
foreach(var Eigen3_DIR MAKE_PROGRAM CXX_COMPILER CXX_FLAGS)
  if(NOT "${${var}}" STREQUAL "")
    if(var STREQUAL "Eigen3_DIR")
      list(APPEND consumer_args "-D${var}=${${var}}")
    else()
      list(APPEND consumer_args "-DCMAKE_${var}=${${var}}")
    endif()
  endif()
endforeach()
if(EXPECT_IO)
  list(APPEND consumer_args -DCONSUMER_EXPECT_IO=ON)
endif()

set(build "${WORK_DIR}/build")
step("configure consumer" ${CMAKE_COMMAND} -S "${PFSPH_SOURCE_DIR}/tests/consumer" -B "${build}"
  -G "${GENERATOR}" -DCMAKE_BUILD_TYPE=${BUILD_TYPE} ${consumer_args})
step("build consumer" ${CMAKE_COMMAND} --build "${build}" --config ${BUILD_TYPE})
step("run consumer" "${build}/bin/pfsph_consumer")
message(STATUS "packaging (${MODE}): consumer said: ${step_output}")
