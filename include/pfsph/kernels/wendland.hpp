#pragma once
//! \file wendland.hpp
//! The Wendland C2 kernel with support radius h, one class for 2D and 3D.
//! \see H. Wendland, Adv. Comput. Math. 4 (1995); W. Dehnen and H. Aly, MNRAS 425 (2012).

#include <pfsph/core/vec.hpp>

#include <type_traits>

namespace pfsph
{

//! \tparam Dim spatial dimension (2 or 3)
//! \tparam Scalar float or double
template <int Dim, class Scalar>
struct WendlandC2
{
    static_assert( Dim == 2 || Dim == 3, "pfsph supports Dim == 2 or 3" );
    using scalar_type = Scalar;
    static constexpr int dim = Dim;
    static constexpr const char* name = "wendland_c2";

    Scalar h;      //!< support radius
    Scalar sigma;  //!< normalisation: 7/(pi h^2) in 2D, 21/(2 pi h^3) in 3D
    Scalar inv_h;  //!< 1 / h (the walks multiply, never divide, by h); build with with_support()
    Scalar dsigma; //!< sigma / h, the scale of dW/dr

    static WendlandC2 with_support( Scalar support )
    {
        const Scalar norm =
            Dim == 2 ? Scalar( 7 ) / pi<Scalar> : Scalar( 21 ) / ( Scalar( 2 ) * pi<Scalar> );
        Scalar hd = support;
        for ( int d = 1; d < Dim; ++d )
            hd *= support;
        const Scalar sigma = norm / hd;
        return WendlandC2{ support, sigma, Scalar( 1 ) / support, sigma / support };
    }

    KOKKOS_FORCEINLINE_FUNCTION Scalar value( Scalar r ) const
    {
        const Scalar q = r * inv_h;
        if ( q >= Scalar( 1 ) )
            return Scalar( 0 );
        const Scalar s = Scalar( 1 ) - q;
        const Scalar s2 = s * s;
        return sigma * s2 * s2 * ( Scalar( 1 ) + Scalar( 4 ) * q );
    }

    KOKKOS_FORCEINLINE_FUNCTION Scalar derivative( Scalar r ) const
    {
        const Scalar q = r * inv_h;
        if ( q >= Scalar( 1 ) )
            return Scalar( 0 );
        const Scalar s = Scalar( 1 ) - q;
        return -dsigma * Scalar( 20 ) * q * s * s * s;
    }

    KOKKOS_FORCEINLINE_FUNCTION Vec<Dim, Scalar> gradient( const Vec<Dim, Scalar>& xij,
                                                           Scalar r ) const
    {
        const Scalar f = r > Scalar( 0 ) ? derivative( r ) / r : Scalar( 0 );
        return xij * f;
    }
};

static_assert( std::is_trivially_copyable<WendlandC2<3, float>>::value, "kernels are values" );

} // namespace pfsph
