cmake_minimum_required(VERSION 3.16)

project(pfsph
  VERSION 0.1.0
  DESCRIPTION "Pairwise-force SPH (Yang et al., TVCG 2017), header-only, on Kokkos"
  LANGUAGES CXX)

# PROJECT_IS_TOP_LEVEL needs CMake 3.21.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(PFSPH_IS_TOP_LEVEL ON)
else()
  set(PFSPH_IS_TOP_LEVEL OFF)
endif()

option(PFSPH_BUILD_TESTS "Build the pfsph tests" ${PFSPH_IS_TOP_LEVEL})
option(PFSPH_BUILD_APPS "Build the pfsph command-line runner" ${PFSPH_IS_TOP_LEVEL})
option(PFSPH_BUILD_EXAMPLES "Build the pfsph examples" ${PFSPH_IS_TOP_LEVEL})
option(PFSPH_BUILD_BENCHMARKS "Build the pfsph benchmarks" ${PFSPH_IS_TOP_LEVEL})
option(PFSPH_ENABLE_IO "Provide pfsph::io (scene files and writers; needs nlohmann_json, ZLIB)" ON)
option(PFSPH_INSTALL "Generate pfsph's install rules" ON)
option(PFSPH_ENABLE_CLANG_TIDY "Run clang-tidy on pfsph's own programs while building" OFF)

if(PFSPH_IS_TOP_LEVEL)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
    set_property(CACHE CMAKE_BUILD_TYPE PROPERTY STRINGS Debug Release RelWithDebInfo MinSizeRel)
  endif()
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
endif()

include("${CMAKE_CURRENT_SOURCE_DIR}/cmake/pfsphHelpers.cmake")
pfsph_check_version_header("${CMAKE_CURRENT_SOURCE_DIR}/include/pfsph/version.hpp")

# --- dependencies ------------------------------------------------------------------------------
# No version: Kokkos 3.4 declares SameMajorVersion compatibility, 4.x/5.x AnyNewerVersion; the
# code checks KOKKOS_VERSION itself. Point CMake at a Kokkos with -DKokkos_ROOT=<prefix>.
# A parent project that builds Kokkos or Eigen itself (add_subdirectory) already has the targets.
if(NOT TARGET Kokkos::kokkos)
  find_package(Kokkos REQUIRED)
  message(STATUS "pfsph: Kokkos ${Kokkos_VERSION} (${Kokkos_DIR}), devices: ${Kokkos_DEVICES}")
endif()
if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
endif()

# --- the library -------------------------------------------------------------------------------
include(GNUInstallDirs)

add_library(pfsph INTERFACE)
add_library(pfsph::pfsph ALIAS pfsph)
target_include_directories(pfsph INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(pfsph INTERFACE cxx_std_17)
target_link_libraries(pfsph INTERFACE Kokkos::kokkos Eigen3::Eigen)

# Optional host-only layer: include/pfsph/scene and include/pfsph/io.
set(PFSPH_HAS_IO OFF)
if(PFSPH_ENABLE_IO)
  find_package(nlohmann_json 3 QUIET)
  find_package(ZLIB QUIET)
  if(nlohmann_json_FOUND AND ZLIB_FOUND)
    add_library(pfsph_io INTERFACE)
    add_library(pfsph::io ALIAS pfsph_io)
    set_target_properties(pfsph_io PROPERTIES EXPORT_NAME io)
    target_link_libraries(pfsph_io INTERFACE pfsph nlohmann_json::nlohmann_json ZLIB::ZLIB)
    set(PFSPH_HAS_IO ON)
  else()
    message(STATUS "pfsph: nlohmann_json or ZLIB not found, so no pfsph::io (and no apps)")
  endif()
endif()

# --- pfsph's own programs ----------------------------------------------------------------------
pfsph_define_warnings(pfsph_warnings)
if(PFSPH_ENABLE_CLANG_TIDY)
  find_program(PFSPH_CLANG_TIDY NAMES clang-tidy REQUIRED)
  set(CMAKE_CXX_CLANG_TIDY "${PFSPH_CLANG_TIDY}")
endif()

if(PFSPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PFSPH_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(PFSPH_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(PFSPH_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(PFSPH_IS_TOP_LEVEL)
  pfsph_add_format_targets()
endif()

# --- install and package -----------------------------------------------------------------------
if(PFSPH_INSTALL)
  include(CMakePackageConfigHelpers)
  set(PFSPH_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/pfsph"
    CACHE STRING "Where pfsphConfig.cmake is installed, relative to the prefix")
  mark_as_advanced(PFSPH_INSTALL_CMAKEDIR)

  install(DIRECTORY include/pfsph
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
    COMPONENT pfsph_development
    FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h" PATTERN "*.inl")

  install(TARGETS pfsph EXPORT pfsphTargets COMPONENT pfsph_development)
  install(EXPORT pfsphTargets
    NAMESPACE pfsph::
    DESTINATION ${PFSPH_INSTALL_CMAKEDIR}
    COMPONENT pfsph_development)
  # pfsph::io sits in a file of its own, so that consumers without nlohmann_json/ZLIB still get
  # pfsph::pfsph.
  if(PFSPH_HAS_IO)
    install(TARGETS pfsph_io EXPORT pfsphIoTargets COMPONENT pfsph_development)
    install(EXPORT pfsphIoTargets
      NAMESPACE pfsph::
      DESTINATION ${PFSPH_INSTALL_CMAKEDIR}
      COMPONENT pfsph_development)
  endif()

  configure_package_config_file(cmake/pfsphConfig.cmake.in
    "${CMAKE_CURRENT_BINARY_DIR}/pfsphConfig.cmake"
    INSTALL_DESTINATION ${PFSPH_INSTALL_CMAKEDIR})
  write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/pfsphConfigVersion.cmake"
    VERSION ${PROJECT_VERSION}
    COMPATIBILITY SameMajorVersion
    ARCH_INDEPENDENT)
  install(FILES
    "${CMAKE_CURRENT_BINARY_DIR}/pfsphConfig.cmake"
    "${CMAKE_CURRENT_BINARY_DIR}/pfsphConfigVersion.cmake"
    DESTINATION ${PFSPH_INSTALL_CMAKEDIR}
    COMPONENT pfsph_development)
endif()
