#pragma once
//! \file eigen.hpp
//! Symmetric eigen-decomposition of 2x2 and 3x3 matrices inside kernels (cyclic Jacobi).
//! Used by the anisotropic filter (paper Eq. 8). Jacobi is accurate in float too
//! (relative error near machine epsilon), unlike closed-form cubic solvers.

#include <pfsph/core/vec.hpp>

namespace pfsph
{

//! Result of `symmetric_eigen`: eigenvalues sorted descending, eigenvectors in the columns
//! of `vectors` (so `A = vectors * diag(values) * vectors^T`).
template <int Dim, class Scalar>
struct SymmetricEigen
{
    Scalar values[Dim];
    Mat<Dim, Scalar> vectors;
};

//! Cyclic Jacobi rotations on a symmetric matrix. Only the symmetric part of `m` is used.
//! \tparam Dim 2 (one rotation is exact) or 3 (converges quadratically: 3-5 sweeps to round-off,
//!         12 at most)
template <int Dim, class Scalar>
KOKKOS_INLINE_FUNCTION SymmetricEigen<Dim, Scalar> symmetric_eigen( const Mat<Dim, Scalar>& m )
{
    Mat<Dim, Scalar> a = m;
    for ( int r = 0; r < Dim; ++r )
        for ( int c = r + 1; c < Dim; ++c )
            a.a[r][c] = a.a[c][r] = Scalar( 0.5 ) * ( m.a[r][c] + m.a[c][r] );
    Mat<Dim, Scalar> v = Mat<Dim, Scalar>::identity();

    Scalar scale = Scalar( 0 );
    for ( int r = 0; r < Dim; ++r )
        for ( int c = 0; c < Dim; ++c )
            scale += a.a[r][c] * a.a[r][c];
    // Converged once the off-diagonal part is at the round-off of the matrix (squared norms:
    // off <= eps^2 scale): in float a tighter bound is never reached and every sweep would run.
    const Scalar eps = sizeof( Scalar ) < sizeof( double ) ? Scalar( 1.1920929e-7 )
                                                           : Scalar( 2.220446049250313e-16 );
    const Scalar tiny = scale * eps * eps;

    for ( int sweep = 0; sweep < 12; ++sweep )
    {
        Scalar off = Scalar( 0 );
        for ( int p = 0; p < Dim; ++p )
            for ( int q = p + 1; q < Dim; ++q )
                off += a.a[p][q] * a.a[p][q];
        if ( !( off > tiny ) )
            break;
        for ( int p = 0; p < Dim; ++p )
            for ( int q = p + 1; q < Dim; ++q )
            {
                const Scalar apq = a.a[p][q];
                if ( apq == Scalar( 0 ) )
                    continue;
                const Scalar theta = ( a.a[q][q] - a.a[p][p] ) / ( Scalar( 2 ) * apq );
                const Scalar sign = theta < Scalar( 0 ) ? Scalar( -1 ) : Scalar( 1 );
                const Scalar t =
                    sign / ( kmath::fabs( theta ) + kmath::sqrt( theta * theta + Scalar( 1 ) ) );
                const Scalar c = Scalar( 1 ) / kmath::sqrt( t * t + Scalar( 1 ) );
                const Scalar s = t * c;
                for ( int k = 0; k < Dim; ++k )
                {
                    const Scalar akp = a.a[k][p];
                    const Scalar akq = a.a[k][q];
                    a.a[k][p] = c * akp - s * akq;
                    a.a[k][q] = s * akp + c * akq;
                }
                for ( int k = 0; k < Dim; ++k )
                {
                    const Scalar apk = a.a[p][k];
                    const Scalar aqk = a.a[q][k];
                    a.a[p][k] = c * apk - s * aqk;
                    a.a[q][k] = s * apk + c * aqk;
                }
                for ( int k = 0; k < Dim; ++k )
                {
                    const Scalar vkp = v.a[k][p];
                    const Scalar vkq = v.a[k][q];
                    v.a[k][p] = c * vkp - s * vkq;
                    v.a[k][q] = s * vkp + c * vkq;
                }
            }
    }

    SymmetricEigen<Dim, Scalar> out{};
    int order[Dim];
    for ( int d = 0; d < Dim; ++d )
        order[d] = d;
    for ( int i = 1; i < Dim; ++i ) // insertion sort, descending
        for ( int j = i; j > 0 && a.a[order[j]][order[j]] > a.a[order[j - 1]][order[j - 1]]; --j )
        {
            const int tmp = order[j];
            order[j] = order[j - 1];
            order[j - 1] = tmp;
        }
    for ( int d = 0; d < Dim; ++d )
    {
        out.values[d] = a.a[order[d]][order[d]];
        for ( int k = 0; k < Dim; ++k )
            out.vectors.a[k][d] = v.a[k][order[d]];
    }
    return out;
}

} // namespace pfsph
