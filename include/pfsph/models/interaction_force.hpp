#pragma once
//! \file interaction_force.hpp
//! Shapes f(r) of the pairwise interaction force (paper Eq. 3):
//!   F_i^int = sum_j c_ij m_i m_j f(|x_ij|) x_ij / |x_ij|,   x_ij = x_i - x_j,
//! so f > 0 pushes i away from j (repulsion) and f < 0 pulls it towards j (cohesion);
//! f_ji = -f_ij holds by construction because the library's pair loop applies the shape.
//! Every shape is dimensionless with f(0) = 1 and vanishes at the enlarged radius H = k h.
//! Each also gives its potential Phi(r) = int_r^H f(s) ds (a length), so that the pair energy
//! c_ij m_i m_j Phi(r_ij) has the force as its negative gradient (PcisphSolver::
//! interaction_energy sums it).
//! A force model holds physics only; the solver owns the loop.

#include <pfsph/core/compat.hpp>

namespace pfsph
{

//! No interaction force: the solver skips the large-radius loop entirely.
struct NoForce
{
    static constexpr bool enabled = false;
    static constexpr const char* name = "none";
    template <class Scalar>
    KOKKOS_INLINE_FUNCTION static Scalar shape( Scalar, Scalar )
    {
        return Scalar( 0 );
    }
    template <class Scalar>
    KOKKOS_INLINE_FUNCTION static Scalar potential( Scalar, Scalar )
    {
        return Scalar( 0 );
    }
};

//! The refined Tartakovsky-Meakin cosine force, paper Eq. (6): f(r) = cos(3 pi r / (2 H)).
//! Repulsive for r < H/3, attractive for H/3 < r < H; non-zero at r -> 0, which keeps close
//! neighbours apart (no clustering).
//! \see A. Tartakovsky, P. Meakin, Phys. Rev. E 72 (2005); Yang et al., IEEE TVCG 23 (2017).
struct CosineForce
{
    static constexpr bool enabled = true;
    static constexpr const char* name = "cosine";
    template <class Scalar>
    KOKKOS_INLINE_FUNCTION static Scalar shape( Scalar r, Scalar H )
    {
        if ( !( r < H ) )
            return Scalar( 0 );
        return kmath::cos( Scalar( 1.5 ) * pi<Scalar> * r / H );
    }
    //! Phi(r) = -(2 H / (3 pi)) (1 + sin(3 pi r / (2 H))) for r < H
    template <class Scalar>
    KOKKOS_INLINE_FUNCTION static Scalar potential( Scalar r, Scalar H )
    {
        if ( !( r < H ) )
            return Scalar( 0 );
        const Scalar scale = Scalar( 2 ) * H / ( Scalar( 3 ) * pi<Scalar> );
        return -scale * ( Scalar( 1 ) + kmath::sin( Scalar( 1.5 ) * pi<Scalar> * r / H ) );
    }
};

//! The cohesion spline of Akinci et al. 2013 with support H, scaled to be dimensionless:
//!   C(r) = (H-r)^3 r^3              for H/2 < r <= H
//!        = 2 (H-r)^3 r^3 - H^6/64   for 0 < r <= H/2
//!   f(r) = -64 C(r) / H^6  (so f(0) = 1: repulsive near r = 0, attractive from
//!   r = (1 - sqrt(1 - 4 * 2^(-7/3))) / 2 H = 0.2729 H on, most attractive (f = -1) at H/2).
//! \see N. Akinci, G. Akinci, M. Teschner, "Versatile surface tension and adhesion for SPH
//!      fluids", ACM TOG 32 (2013).
struct AkinciForce
{
    static constexpr bool enabled = true;
    static constexpr const char* name = "akinci";
    template <class Scalar>
    KOKKOS_INLINE_FUNCTION static Scalar shape( Scalar r, Scalar H )
    {
        if ( !( r < H ) )
            return Scalar( 0 );
        const Scalar q = r / H;
        const Scalar s = Scalar( 1 ) - q;
        const Scalar c = s * s * s * q * q * q;
        const Scalar spline = q > Scalar( 0.5 ) ? c : Scalar( 2 ) * c - Scalar( 1 ) / Scalar( 64 );
        return Scalar( -64 ) * spline;
    }
    //! Phi(r) = H int_q^1 f, with P(q) = int_0^q s^3 (1 - s)^3 ds = q^4/4 - 3q^5/5 + q^6/2 - q^7/7:
    //! -64 H (P(1) - P(q)) for q > 1/2, and H ((1/2 - q) - 128 (P(1/2) - P(q)) - 64 (P(1) -
    //! P(1/2))) below.
    template <class Scalar>
    KOKKOS_INLINE_FUNCTION static Scalar potential( Scalar r, Scalar H )
    {
        if ( !( r < H ) )
            return Scalar( 0 );
        const Scalar q = r / H;
        const Scalar half = Scalar( 0.5 );
        const Scalar p1 = Scalar( 1 ) / Scalar( 140 );
        const Scalar p_half = primitive( half );
        if ( q > half )
            return Scalar( -64 ) * H * ( p1 - primitive( q ) );
        return H * ( ( half - q ) - Scalar( 128 ) * ( p_half - primitive( q ) ) -
                     Scalar( 64 ) * ( p1 - p_half ) );
    }

  private:
    template <class Scalar>
    KOKKOS_INLINE_FUNCTION static Scalar primitive( Scalar q )
    {
        const Scalar q4 = q * q * q * q;
        return q4 * ( Scalar( 1 ) / Scalar( 4 ) +
                      q * ( Scalar( -3 ) / Scalar( 5 ) +
                            q * ( Scalar( 1 ) / Scalar( 2 ) - q / Scalar( 7 ) ) ) );
    }
};

//! Sites of a lattice of spacing dx within distance H of a site, the site itself excluded
//! (n_H of the pair-force time-step bound). Host only.
inline int lattice_sites_within( int dim, double H_over_dx )
{
    const int reach = static_cast<int>( H_over_dx );
    const int kz = dim == 3 ? reach : 0;
    int count = 0;
    for ( int a = -reach; a <= reach; ++a )
        for ( int b = -reach; b <= reach; ++b )
            for ( int e = -kz; e <= kz; ++e )
            {
                const double r2 = double( a * a + b * b + e * e );
                count += r2 > 0 && r2 < H_over_dx * H_over_dx ? 1 : 0;
            }
    return count;
}

} // namespace pfsph
