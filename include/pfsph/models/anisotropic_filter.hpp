#pragma once
//! \file anisotropic_filter.hpp
//! Anisotropic filtering of the summed interaction force, paper Eqs. (7)-(12):
//!   C_i = sum_j x_ji x_ji^T W(r_ij, k h) / sum_j W(r_ij, k h)                     (7)
//!   C_i = R Sigma R^T,  s_k~ = max(s_k, s_min * s_1)                              (8, 9)
//!   G_i = R Sigma~^-1 R^T,  T_i = (1 - eta) I + eta G_i / ||G_i||_2               (10, 11)
//!   F_i^int := T_i F_i^int                                                        (12)
//! The clamp is relative to the largest eigenvalue s_1: G / ||G|| is invariant under scaling
//! of C, so only a relative clamp has a meaning independent of units and resolution; with
//! s_min = 0.5 the eigenvalues of G/||G|| lie in [0.5, 1]. The norm is the spectral norm,
//! the only one for which an isotropic neighbourhood gives T_i = I exactly (MODEL.md).
//! A particle without neighbours (singular C) gets T_i = I.

#include <pfsph/core/eigen.hpp>

namespace pfsph
{

//! No filter: no covariance is computed.
struct NoFilter
{
    static constexpr bool enabled = false;
};

//! The anisotropic filter of Section 3.3.
struct AnisotropicFilter
{
    static constexpr bool enabled = true;
};

//! T_i from a covariance matrix. \param s_min clamp relative to the largest eigenvalue, in (0,1]
//! \param eta blend towards the anisotropic part, in [0,1]
template <int Dim, class Scalar>
KOKKOS_INLINE_FUNCTION Mat<Dim, Scalar> filter_tensor( const Mat<Dim, Scalar>& covariance,
                                                       Scalar s_min, Scalar eta )
{
    const SymmetricEigen<Dim, Scalar> e = symmetric_eigen( covariance );
    Mat<Dim, Scalar> t = Mat<Dim, Scalar>::identity();
    const Scalar s1 = e.values[0];
    if ( !( s1 > Scalar( 0 ) ) || !is_finite( s1 ) )
        return t;
    const Scalar floor_value = s_min * s1;
    Scalar clamped[Dim];
    Scalar smallest = s1;
    for ( int d = 0; d < Dim; ++d )
    {
        clamped[d] = e.values[d] > floor_value ? e.values[d] : floor_value;
        smallest = clamped[d] < smallest ? clamped[d] : smallest;
    }
    // G / ||G||_2 = R diag(smallest / clamped) R^T
    t *= ( Scalar( 1 ) - eta );
    for ( int d = 0; d < Dim; ++d )
    {
        const Scalar g = eta * smallest / clamped[d];
        for ( int r = 0; r < Dim; ++r )
            for ( int c = 0; c < Dim; ++c )
                t.a[r][c] += g * e.vectors.a[r][d] * e.vectors.a[c][d];
    }
    return t;
}

} // namespace pfsph
