#pragma once
//! \file cubic_spline.hpp
//! The cubic B-spline kernel (Monaghan and Lattanzio 1985), written with the support
//! radius h (W = 0 for r >= h), one class for 2D and 3D.
//! \see J. J. Monaghan, "Smoothed particle hydrodynamics", Rep. Prog. Phys. 68 (2005).

#include <pfsph/core/vec.hpp>

#include <type_traits>

namespace pfsph
{

//! \tparam Dim spatial dimension (2 or 3)
//! \tparam Scalar float or double
template <int Dim, class Scalar>
struct CubicSpline
{
    static_assert( Dim == 2 || Dim == 3, "pfsph supports Dim == 2 or 3" );
    using scalar_type = Scalar;
    static constexpr int dim = Dim;
    static constexpr const char* name = "cubic_spline";

    Scalar h;      //!< support radius
    Scalar sigma;  //!< normalisation: 40/(7 pi h^2) in 2D, 8/(pi h^3) in 3D
    Scalar inv_h;  //!< 1 / h (the walks multiply, never divide, by h); build with with_support()
    Scalar dsigma; //!< sigma / h, the scale of dW/dr

    static CubicSpline with_support( Scalar support )
    {
        const Scalar norm =
            Dim == 2 ? Scalar( 40 ) / (Scalar( 7 ) * pi<Scalar>) : Scalar( 8 ) / pi<Scalar>;
        Scalar hd = support;
        for ( int d = 1; d < Dim; ++d )
            hd *= support;
        const Scalar sigma = norm / hd;
        return CubicSpline{ support, sigma, Scalar( 1 ) / support, sigma / support };
    }

    //! W(r)
    KOKKOS_FORCEINLINE_FUNCTION Scalar value( Scalar r ) const
    {
        const Scalar q = r * inv_h;
        if ( q >= Scalar( 1 ) )
            return Scalar( 0 );
        if ( q <= Scalar( 0.5 ) )
            return sigma * ( Scalar( 6 ) * q * q * ( q - Scalar( 1 ) ) + Scalar( 1 ) );
        const Scalar s = Scalar( 1 ) - q;
        return sigma * Scalar( 2 ) * s * s * s;
    }

    //! dW/dr
    KOKKOS_FORCEINLINE_FUNCTION Scalar derivative( Scalar r ) const
    {
        const Scalar q = r * inv_h;
        if ( q >= Scalar( 1 ) )
            return Scalar( 0 );
        if ( q <= Scalar( 0.5 ) )
            return dsigma * Scalar( 6 ) * q * ( Scalar( 3 ) * q - Scalar( 2 ) );
        const Scalar s = Scalar( 1 ) - q;
        return -dsigma * Scalar( 6 ) * s * s;
    }

    //! grad_i W(x_i - x_j) for xij = x_i - x_j, r = |xij| (zero for r == 0).
    KOKKOS_FORCEINLINE_FUNCTION Vec<Dim, Scalar> gradient( const Vec<Dim, Scalar>& xij,
                                                           Scalar r ) const
    {
        const Scalar f = r > Scalar( 0 ) ? derivative( r ) / r : Scalar( 0 );
        return xij * f;
    }
};

static_assert( std::is_trivially_copyable<CubicSpline<3, float>>::value, "kernels are values" );

} // namespace pfsph
