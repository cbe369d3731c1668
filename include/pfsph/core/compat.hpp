#pragma once
//! \file compat.hpp
//! One code base for Kokkos 3.4.01 (Debian, CI) and Kokkos 4.x / 5.x (CUDA builds).
//! Everything version-dependent lives here; the rest of pfsph uses only these names.
//! \see shared/KOKKOS.md section 2 for the version table this header follows.

#include <Kokkos_Core.hpp>

#include <cstdio>

#ifndef KOKKOS_VERSION
#error "pfsph needs a Kokkos that defines KOKKOS_VERSION (3.4.01 or later)"
#endif

#ifndef KOKKOS_CLASS_LAMBDA
#define KOKKOS_CLASS_LAMBDA [ =, *this ] KOKKOS_FUNCTION
#endif

//! PFSPH_INLINE_CALLS, after a kernel lambda's parameters: every call inside it is inlined
//! (GCC and Clang on the host), so that the neighbour walks, their per-neighbour lambdas and the
//! smoothing kernel compile into one loop with the sums in registers. Without it GCC called
//! the per-neighbour lambda of compute_non_pressure out of line, once per pair (perf, 3D dam
//! break). nvcc inlines device lambdas itself.
#if ( defined( __GNUC__ ) || defined( __clang__ ) ) && !defined( __CUDACC__ )
#define PFSPH_INLINE_CALLS __attribute__( ( flatten ) )
#else
#define PFSPH_INLINE_CALLS
#endif

namespace pfsph
{

//! Math functions: `Kokkos::Experimental` before 3.7, `Kokkos` from 3.7 on.
#if KOKKOS_VERSION < 30700
namespace kmath = Kokkos::Experimental;
#else
namespace kmath = Kokkos;
#endif

template <class T>
KOKKOS_INLINE_FUNCTION constexpr T min( T a, T b )
{
    return b < a ? b : a;
}

template <class T>
KOKKOS_INLINE_FUNCTION constexpr T max( T a, T b )
{
    return a < b ? b : a;
}

template <class T>
KOKKOS_INLINE_FUNCTION constexpr T clamp( T x, T lo, T hi )
{
    return x < lo ? lo : ( hi < x ? hi : x );
}

template <class T>
KOKKOS_INLINE_FUNCTION constexpr T square( T x )
{
    return x * x;
}

//! pi in the requested precision (Kokkos::numbers exists only from 4.0).
template <class T>
constexpr T pi = T( 3.141592653589793238462643383279502884L );

//! True where the value is a finite number (no NaN, no infinity), usable in kernels.
template <class T>
KOKKOS_INLINE_FUNCTION bool is_finite( T x )
{
    return x == x && x - x == T( 0 );
}

//! Atomic add with both types pinned to T (3.4 deduces T from both arguments).
template <class T>
KOKKOS_INLINE_FUNCTION void atomic_add( T* where, T value )
{
    Kokkos::atomic_add( where, value );
}

template <class T>
KOKKOS_INLINE_FUNCTION T atomic_fetch_add( T* where, T value )
{
    return Kokkos::atomic_fetch_add( where, value );
}

template <class T>
KOKKOS_INLINE_FUNCTION void atomic_max( T* where, T value )
{
    Kokkos::atomic_fetch_max( where, value );
}

//! The qualifier of a custom reduction's join() parameters: `volatile` before Kokkos 3.7 (whose
//! joins go through volatile pointers), none from 3.7 on (4.x deprecates volatile joins).
#if KOKKOS_VERSION < 30700
#define PFSPH_JOIN_VOLATILE volatile
#else
#define PFSPH_JOIN_VOLATILE
#endif

//! RAII profiling region (Kokkos::Profiling::ScopedRegion exists only from 3.7).
class ScopedRegion
{
  public:
    explicit ScopedRegion( const char* name ) { Kokkos::Profiling::pushRegion( name ); }
    ~ScopedRegion() { Kokkos::Profiling::popRegion(); }
    ScopedRegion( const ScopedRegion& ) = delete;
    ScopedRegion& operator=( const ScopedRegion& ) = delete;
};

} // namespace pfsph
