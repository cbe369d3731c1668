#pragma once
//! \file version.hpp
//! pfsph version numbers. CMake checks that they match `project( pfsph VERSION ... )` in the
//! top-level CMakeLists.txt; change both together.

#define PFSPH_VERSION_MAJOR 0
#define PFSPH_VERSION_MINOR 1
#define PFSPH_VERSION_PATCH 0

//! One comparable number MMmmpp, as KOKKOS_VERSION: 0.1.0 -> 100, 1.2.3 -> 10203.
#define PFSPH_VERSION                                                                              \
    ( PFSPH_VERSION_MAJOR * 10000 + PFSPH_VERSION_MINOR * 100 + PFSPH_VERSION_PATCH )

#define PFSPH_IMPL_STRINGIFY2( x ) #x
#define PFSPH_IMPL_STRINGIFY( x ) PFSPH_IMPL_STRINGIFY2( x )

namespace pfsph
{

constexpr int version_major = PFSPH_VERSION_MAJOR;
constexpr int version_minor = PFSPH_VERSION_MINOR;
constexpr int version_patch = PFSPH_VERSION_PATCH;
constexpr int version = PFSPH_VERSION;

//! The version as "major.minor.patch".
inline const char* version_string()
{
    return PFSPH_IMPL_STRINGIFY( PFSPH_VERSION_MAJOR ) "." PFSPH_IMPL_STRINGIFY(
        PFSPH_VERSION_MINOR ) "." PFSPH_IMPL_STRINGIFY( PFSPH_VERSION_PATCH );
}

} // namespace pfsph
