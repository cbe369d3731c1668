#pragma once
//! \file vec.hpp
//! Small fixed-size vectors and matrices for kernels (device-safe aggregates).
//! Eigen stays on the host (setup, tests, reference checks); kernels use these types,
//! as shared/KOKKOS.md section 3.4 recommends.

#include <pfsph/core/compat.hpp>

#include <type_traits>

namespace pfsph
{

//! A Dim-vector of Scalar. An aggregate: `Vec<3, float> a{ { 1, 2, 3 } };`.
//! \tparam Dim spatial dimension (2 or 3)
//! \tparam Scalar float or double
template <int Dim, class Scalar>
struct Vec
{
    static_assert( Dim == 2 || Dim == 3, "pfsph supports Dim == 2 or 3" );
    using scalar_type = Scalar;
    static constexpr int dim = Dim;

    Scalar v[Dim];

    KOKKOS_INLINE_FUNCTION Scalar& operator[]( int d ) { return v[d]; }
    KOKKOS_INLINE_FUNCTION const Scalar& operator[]( int d ) const { return v[d]; }

    KOKKOS_INLINE_FUNCTION static Vec zero()
    {
        Vec r{};
        for ( int d = 0; d < Dim; ++d )
            r.v[d] = Scalar( 0 );
        return r;
    }

    KOKKOS_INLINE_FUNCTION Vec& operator+=( const Vec& o )
    {
        for ( int d = 0; d < Dim; ++d )
            v[d] += o.v[d];
        return *this;
    }
    KOKKOS_INLINE_FUNCTION Vec& operator-=( const Vec& o )
    {
        for ( int d = 0; d < Dim; ++d )
            v[d] -= o.v[d];
        return *this;
    }
    KOKKOS_INLINE_FUNCTION Vec& operator*=( Scalar s )
    {
        for ( int d = 0; d < Dim; ++d )
            v[d] *= s;
        return *this;
    }
};

template <int Dim, class Scalar>
KOKKOS_INLINE_FUNCTION Vec<Dim, Scalar> operator+( Vec<Dim, Scalar> a, const Vec<Dim, Scalar>& b )
{
    return a += b;
}
template <int Dim, class Scalar>
KOKKOS_INLINE_FUNCTION Vec<Dim, Scalar> operator-( Vec<Dim, Scalar> a, const Vec<Dim, Scalar>& b )
{
    return a -= b;
}
template <int Dim, class Scalar>
KOKKOS_INLINE_FUNCTION Vec<Dim, Scalar> operator-( Vec<Dim, Scalar> a )
{
    return a *= Scalar( -1 );
}
template <int Dim, class Scalar>
KOKKOS_INLINE_FUNCTION Vec<Dim, Scalar> operator*( Vec<Dim, Scalar> a, Scalar s )
{
    return a *= s;
}
template <int Dim, class Scalar>
KOKKOS_INLINE_FUNCTION Vec<Dim, Scalar> operator*( Scalar s, Vec<Dim, Scalar> a )
{
    return a *= s;
}
template <int Dim, class Scalar>
KOKKOS_INLINE_FUNCTION Scalar dot( const Vec<Dim, Scalar>& a, const Vec<Dim, Scalar>& b )
{
    Scalar s = a.v[0] * b.v[0];
    for ( int d = 1; d < Dim; ++d )
        s += a.v[d] * b.v[d];
    return s;
}
template <int Dim, class Scalar>
KOKKOS_INLINE_FUNCTION Scalar squared_norm( const Vec<Dim, Scalar>& a )
{
    return dot( a, a );
}
template <int Dim, class Scalar>
KOKKOS_INLINE_FUNCTION Scalar norm( const Vec<Dim, Scalar>& a )
{
    return kmath::sqrt( dot( a, a ) );
}

//! A dense Dim x Dim matrix, row-major. Used for covariances and filter tensors.
template <int Dim, class Scalar>
struct Mat
{
    using scalar_type = Scalar;
    static constexpr int dim = Dim;

    Scalar a[Dim][Dim];

    KOKKOS_INLINE_FUNCTION Scalar& operator()( int r, int c ) { return a[r][c]; }
    KOKKOS_INLINE_FUNCTION const Scalar& operator()( int r, int c ) const { return a[r][c]; }

    KOKKOS_INLINE_FUNCTION static Mat zero()
    {
        Mat m{};
        for ( int r = 0; r < Dim; ++r )
            for ( int c = 0; c < Dim; ++c )
                m.a[r][c] = Scalar( 0 );
        return m;
    }
    KOKKOS_INLINE_FUNCTION static Mat identity()
    {
        Mat m = zero();
        for ( int r = 0; r < Dim; ++r )
            m.a[r][r] = Scalar( 1 );
        return m;
    }
    //! this += s * u v^T
    KOKKOS_INLINE_FUNCTION void add_outer( const Vec<Dim, Scalar>& u, const Vec<Dim, Scalar>& v,
                                           Scalar s )
    {
        for ( int r = 0; r < Dim; ++r )
            for ( int c = 0; c < Dim; ++c )
                a[r][c] += s * u.v[r] * v.v[c];
    }
    KOKKOS_INLINE_FUNCTION Mat& operator*=( Scalar s )
    {
        for ( int r = 0; r < Dim; ++r )
            for ( int c = 0; c < Dim; ++c )
                a[r][c] *= s;
        return *this;
    }
};

template <int Dim, class Scalar>
KOKKOS_INLINE_FUNCTION Vec<Dim, Scalar> operator*( const Mat<Dim, Scalar>& m,
                                                   const Vec<Dim, Scalar>& x )
{
    Vec<Dim, Scalar> y = Vec<Dim, Scalar>::zero();
    for ( int r = 0; r < Dim; ++r )
        for ( int c = 0; c < Dim; ++c )
            y.v[r] += m.a[r][c] * x.v[c];
    return y;
}

static_assert( std::is_trivially_copyable<Vec<3, float>>::value, "Vec must be trivially copyable" );
static_assert( std::is_trivially_copyable<Mat<3, double>>::value,
               "Mat must be trivially copyable" );

} // namespace pfsph
