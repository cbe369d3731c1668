# pfsph tests.
#
# Every tests/test_<name>.cpp (except test_main.cpp) becomes the executable and ctest test
# <name> = test_<name>, linked with GoogleTest, pfsph::pfsph, pfsph::io (where it exists) and
# tests/test_main.cpp (which holds a Kokkos::ScopeGuard for the whole run, so test files have
# no main). PFSPH_SOURCE_DIR is the repository root, e.g. PFSPH_SOURCE_DIR "/scenes/x.json".
# Each test runs with OMP_NUM_THREADS=2, OMP_PROC_BIND=false and a 600 s timeout.
#
# Besides: packaging_install and packaging_subdirectory build tests/consumer against an
# installed pfsph and through add_subdirectory; header_self_contained compiles every public
# header on its own.
find_package(GTest REQUIRED)

set(pfsph_test_libraries pfsph::pfsph GTest::gtest)
if(TARGET GTest::gmock)
  list(APPEND pfsph_test_libraries GTest::gmock)
endif()
if(TARGET pfsph::io)
  list(APPEND pfsph_test_libraries pfsph::io)
endif()

# test_main.cpp is compiled once and shared by every test executable.
add_library(pfsph_test_main OBJECT test_main.cpp)
target_link_libraries(pfsph_test_main PUBLIC Kokkos::kokkos GTest::gtest)
target_compile_features(pfsph_test_main PUBLIC cxx_std_17)

set(pfsph_test_environment "OMP_PROC_BIND=false;OMP_NUM_THREADS=2;OMP_WAIT_POLICY=passive")

# Release builds compile the tests at -O2 instead of -O3: 28 % less compile time (the build is
# most of the CI's time) for about the same run time (docs/SETUP.md). Examples, benchmarks and
# the runner keep -O3, and so do CUDA builds (nvcc_wrapper warns about a second -O flag).
set(pfsph_test_optimization "")
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND NOT "CUDA" IN_LIST Kokkos_DEVICES)
  set(pfsph_test_optimization "$<$<CONFIG:Release>:-O2>")
endif()

file(GLOB pfsph_test_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")
list(REMOVE_ITEM pfsph_test_sources "${CMAKE_CURRENT_SOURCE_DIR}/test_main.cpp")
foreach(source IN LISTS pfsph_test_sources)
  get_filename_component(name "${source}" NAME_WE)
  pfsph_add_program(${name} SOURCES "${source}" LIBRARIES pfsph_test_main ${pfsph_test_libraries})
  target_compile_definitions(${name} PRIVATE PFSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE ${pfsph_test_optimization})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "${pfsph_test_environment}"
    TIMEOUT 600
    PROCESSORS 2)
endforeach()

# --- packaging: find_package(pfsph) from an install, and add_subdirectory ---------------------
if(PFSPH_INSTALL)
  set(pfsph_packaging_modes install subdirectory)
else()
  set(pfsph_packaging_modes subdirectory)
endif()
foreach(mode IN LISTS pfsph_packaging_modes)
  add_test(NAME packaging_${mode}
    COMMAND ${CMAKE_COMMAND}
      -DMODE=${mode}
      -DPFSPH_SOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DPFSPH_BINARY_DIR=${PROJECT_BINARY_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/packaging_${mode}
      -DEXPECT_IO=${PFSPH_HAS_IO}
      -DGENERATOR=${CMAKE_GENERATOR}
      -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
      -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
      -DCXX_FLAGS=${CMAKE_CXX_FLAGS}
      -DBUILD_TYPE=$<CONFIG>
      -DKokkos_DIR=${Kokkos_DIR}
      -DEigen3_DIR=${Eigen3_DIR}
      -DKOKKOS_ROOT=${Kokkos_ROOT}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/test_packaging.cmake)
  set_tests_properties(packaging_${mode} PROPERTIES TIMEOUT 600 LABELS packaging)
endforeach()

# --- every public header compiles on its own (and twice in one file) --------------------------
file(GLOB_RECURSE pfsph_public_headers CONFIGURE_DEPENDS
  RELATIVE "${PROJECT_SOURCE_DIR}/include" "${PROJECT_SOURCE_DIR}/include/pfsph/*.hpp")
list(FILTER pfsph_public_headers EXCLUDE REGEX "/impl/")
set(pfsph_header_checks "")
foreach(header IN LISTS pfsph_public_headers)
  string(MAKE_C_IDENTIFIER "${header}" stem)
  set(check "${CMAKE_CURRENT_BINARY_DIR}/header_check/${stem}.cpp")
  set(text "#include <${header}>\n#include <${header}>\n")
  if(EXISTS "${check}")
    file(READ "${check}" old)
  else()
    set(old "")
  endif()
  if(NOT old STREQUAL text)
    file(WRITE "${check}" "${text}")
  endif()
  list(APPEND pfsph_header_checks "${check}")
endforeach()
if(pfsph_header_checks)
  add_library(pfsph_header_check OBJECT EXCLUDE_FROM_ALL ${pfsph_header_checks})
  target_link_libraries(pfsph_header_check PRIVATE ${pfsph_test_libraries} pfsph_warnings)
  add_test(NAME header_self_contained
    COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --config $<CONFIG>
      --target pfsph_header_check)
  set_tests_properties(header_self_contained PROPERTIES TIMEOUT 600 PROCESSORS 2)
endif()
