#pragma once
//! \file test_support.hpp
//! Shared pieces of the pfsph core tests: the (dimension, precision) configurations that every
//! TYPED_TEST runs over, tolerances by precision, host copies of Views and particle layouts
//! (lattice blocks, random clouds). Header-only; included by the test_*.cpp files.

#include <pfsph/core/vec.hpp>

#include <Kokkos_Core.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace pfsph_test
{

//! One test configuration: spatial dimension and floating-point type.
template <int Dim, class Scalar>
struct Case
{
    static constexpr int dim = Dim;
    using scalar_type = Scalar;
    using vec_type = pfsph::Vec<Dim, Scalar>;
};

using Case2d = Case<2, double>;
using Case3d = Case<3, double>;
using Case2f = Case<2, float>;
using Case3f = Case<3, float>;

//! Every (dimension, precision) configuration, for TYPED_TEST_SUITE.
using AllCases = ::testing::Types<Case2d, Case3d, Case2f, Case3f>;

//! Readable names for TYPED_TEST output: "2D_double", "3D_float".
struct CaseNames
{
    template <class T>
    static std::string GetName( int )
    {
        return std::to_string( T::dim ) + "D_" +
               ( std::is_same<typename T::scalar_type, double>::value ? "double" : "float" );
    }
};

//! `dbl` in double, `flt` in float.
template <class Scalar>
constexpr double tolerance( double dbl, double flt )
{
    return std::is_same<Scalar, double>::value ? dbl : flt;
}

//! Host copy of any View.
template <class View>
auto host_copy( const View& v )
{
    return Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), v );
}

template <int Dim, class Scalar>
pfsph::Vec<Dim, Scalar> make_vec( double x, double y, double z = 0.0 )
{
    pfsph::Vec<Dim, Scalar> v{};
    v[0] = Scalar( x );
    v[1] = Scalar( y );
    if ( Dim == 3 )
        v[Dim - 1] = Scalar( z );
    return v;
}

template <int Dim, class Scalar>
pfsph::Vec<Dim, Scalar> constant_vec( double c )
{
    return make_vec<Dim, Scalar>( c, c, c );
}

//! Lattice points lo + dx * (i, j, k), i < n[0], j < n[1] (, k < n[2]).
template <int Dim, class Scalar>
std::vector<pfsph::Vec<Dim, Scalar>> lattice_block( const pfsph::Vec<Dim, Scalar>& lo,
                                                    const int ( &n )[3], double dx )
{
    std::vector<pfsph::Vec<Dim, Scalar>> points;
    const int nz = Dim == 3 ? n[2] : 1;
    for ( int k = 0; k < nz; ++k )
        for ( int j = 0; j < n[1]; ++j )
            for ( int i = 0; i < n[0]; ++i )
                points.push_back(
                    make_vec<Dim, Scalar>( double( lo[0] ) + i * dx, double( lo[1] ) + j * dx,
                                           Dim == 3 ? double( lo[Dim - 1] ) + k * dx : 0.0 ) );
    return points;
}

//! `count` uniform random points in the box [lo, hi].
template <int Dim, class Scalar>
std::vector<pfsph::Vec<Dim, Scalar>> random_cloud( std::mt19937& rng,
                                                   const pfsph::Vec<Dim, Scalar>& lo,
                                                   const pfsph::Vec<Dim, Scalar>& hi, int count )
{
    std::vector<pfsph::Vec<Dim, Scalar>> points( count );
    for ( auto& p : points )
        for ( int d = 0; d < Dim; ++d )
        {
            std::uniform_real_distribution<double> u{ double( lo[d] ), double( hi[d] ) };
            p[d] = Scalar( u( rng ) );
        }
    return points;
}

//! Lattice with every point moved by a uniform random offset of at most `jitter` per axis.
template <int Dim, class Scalar>
std::vector<pfsph::Vec<Dim, Scalar>> jittered_block( std::mt19937& rng,
                                                     const pfsph::Vec<Dim, Scalar>& lo,
                                                     const int ( &n )[3], double dx, double jitter )
{
    auto points = lattice_block<Dim, Scalar>( lo, n, dx );
    std::uniform_real_distribution<double> u( -jitter, jitter );
    for ( auto& p : points )
        for ( int d = 0; d < Dim; ++d )
            p[d] = Scalar( double( p[d] ) + u( rng ) );
    return points;
}

//! Copies host points into a device View of vectors.
template <int Dim, class Scalar, class MemorySpace = Kokkos::DefaultExecutionSpace::memory_space>
Kokkos::View<pfsph::Vec<Dim, Scalar>*, Kokkos::LayoutRight, MemorySpace>
to_view( const std::vector<pfsph::Vec<Dim, Scalar>>& points, const std::string& label )
{
    Kokkos::View<pfsph::Vec<Dim, Scalar>*, Kokkos::LayoutRight, MemorySpace> v( label,
                                                                                points.size() );
    auto h = Kokkos::create_mirror_view( v );
    for ( std::size_t i = 0; i < points.size(); ++i )
        h( i ) = points[i];
    Kokkos::deep_copy( v, h );
    return v;
}

//! `f()` throws std::invalid_argument whose message contains `fragment`.
template <class F>
void expect_invalid( F&& f, const std::string& fragment )
{
    try
    {
        f();
        ADD_FAILURE() << "no exception; expected std::invalid_argument mentioning \"" << fragment
                      << "\"";
    }
    catch ( const std::invalid_argument& e )
    {
        EXPECT_NE( std::string( e.what() ).find( fragment ), std::string::npos )
            << "message \"" << e.what() << "\" does not mention \"" << fragment << "\"";
    }
}

template <int Dim, class Scalar>
bool finite( const pfsph::Vec<Dim, Scalar>& v )
{
    for ( int d = 0; d < Dim; ++d )
        if ( !std::isfinite( double( v[d] ) ) )
            return false;
    return true;
}

} // namespace pfsph_test
