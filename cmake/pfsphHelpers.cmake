# CMake helpers for pfsph's own build (tests, apps, examples, benchmarks). Not installed.
include_guard(GLOBAL)
include(CheckCXXCompilerFlag)

# Fails the configure step when include/pfsph/version.hpp disagrees with project(VERSION).
function(pfsph_check_version_header header)
  file(STRINGS "${header}" lines REGEX "^#define PFSPH_VERSION_(MAJOR|MINOR|PATCH) +[0-9]+")
  set(found "")
  foreach(part MAJOR MINOR PATCH)
    set(value "")
    foreach(line IN LISTS lines)
      if(line MATCHES "^#define PFSPH_VERSION_${part} +([0-9]+)")
        set(value "${CMAKE_MATCH_1}")
      endif()
    endforeach()
    list(APPEND found "${value}")
  endforeach()
  list(JOIN found "." found)
  if(NOT found STREQUAL PROJECT_VERSION)
    message(FATAL_ERROR
      "pfsph: ${header} says version '${found}' but project() says ${PROJECT_VERSION}")
  endif()
endfunction()

# An INTERFACE target carrying the warning flags for pfsph's own programs; consumers of
# pfsph::pfsph never see them. Each flag is tried first, so a compiler that rejects one (or a
# wrapper such as Kokkos' nvcc_wrapper, which hands -W flags to the host compiler) still works.
function(pfsph_define_warnings target)
  add_library(${target} INTERFACE)
  foreach(flag -Wall -Wextra)
    string(MAKE_C_IDENTIFIER "PFSPH_CXX_HAS${flag}" var)
    check_cxx_compiler_flag(${flag} ${var})
    if(${var})
      target_compile_options(${target} INTERFACE $<$<COMPILE_LANGUAGE:CXX>:${flag}>)
    endif()
  endforeach()
endfunction()

# pfsph_add_program(<target> SOURCES <file>... [LIBRARIES <lib>...]
#                   [OUTPUT_NAME <name>] [OUTPUT_DIRECTORY <dir>])
# An executable of pfsph's own (warnings on, C++17).
function(pfsph_add_program target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "OUTPUT_NAME;OUTPUT_DIRECTORY" "SOURCES;LIBRARIES")
  add_executable(${target} ${arg_SOURCES})
  target_link_libraries(${target} PRIVATE ${arg_LIBRARIES} pfsph_warnings)
  target_compile_features(${target} PRIVATE cxx_std_17)
  if(arg_OUTPUT_NAME)
    set_target_properties(${target} PROPERTIES OUTPUT_NAME ${arg_OUTPUT_NAME})
  endif()
  if(arg_OUTPUT_DIRECTORY)
    set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${arg_OUTPUT_DIRECTORY})
  endif()
endfunction()

# `format` rewrites and `format-check` checks every C++ file of the repository with
# clang-format (the rules are in .clang-format).
function(pfsph_add_format_targets)
  find_program(PFSPH_CLANG_FORMAT NAMES clang-format)
  if(NOT PFSPH_CLANG_FORMAT)
    return()
  endif()
  set(files "")
  foreach(dir include apps examples benchmarks tests)
    file(GLOB_RECURSE found CONFIGURE_DEPENDS
      "${PROJECT_SOURCE_DIR}/${dir}/*.hpp" "${PROJECT_SOURCE_DIR}/${dir}/*.cpp")
    list(APPEND files ${found})
  endforeach()
  if(NOT files)
    return()
  endif()
  add_custom_target(format
    COMMAND ${PFSPH_CLANG_FORMAT} -i ${files}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    COMMENT "clang-format -i on pfsph's sources" VERBATIM)
  add_custom_target(format-check
    COMMAND ${PFSPH_CLANG_FORMAT} --dry-run -Werror ${files}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    COMMENT "clang-format --dry-run on pfsph's sources" VERBATIM)
endfunction()
