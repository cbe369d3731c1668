//! Tests of the anisotropic filter (paper Eqs. 7-12): filter_tensor on prescribed covariances
//! (isotropic gives I, the s_min clamp, the bounds of T's spectrum) and the solver's filter
//! tensors on lattice neighbourhoods: T = I deep inside a block (the paper's claim for a
//! symmetric neighbourhood, which holds with the spectral norm), the predicted spectrum at a
//! flat free surface, and lone particles. 2D and 3D, double and float.

#include "test_support.hpp"

#include <pfsph/core/eigen.hpp>
#include <pfsph/kernels/cubic_spline.hpp>
#include <pfsph/models/anisotropic_filter.hpp>
#include <pfsph/models/interaction_force.hpp>
#include <pfsph/solvers/pcisph.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace
{

using exec = Kokkos::DefaultExecutionSpace;
using pfsph_test::tolerance;

template <class T>
class FilterTest : public ::testing::Test
{};

using FilterCases = ::testing::Types<pfsph_test::Case2d, pfsph_test::Case3d, pfsph_test::Case2f,
                                     pfsph_test::Case3f>;
TYPED_TEST_SUITE( FilterTest, FilterCases, pfsph_test::CaseNames );

template <int Dim, class Scalar>
pfsph::Mat<Dim, double> to_double( const pfsph::Mat<Dim, Scalar>& m )
{
    pfsph::Mat<Dim, double> out{};
    for ( int r = 0; r < Dim; ++r )
        for ( int c = 0; c < Dim; ++c )
            out( r, c ) = double( m( r, c ) );
    return out;
}

//! max_rc |T_rc - I_rc|
template <int Dim, class Scalar>
double distance_from_identity( const pfsph::Mat<Dim, Scalar>& t )
{
    double worst = 0;
    for ( int r = 0; r < Dim; ++r )
        for ( int c = 0; c < Dim; ++c )
            worst = std::max( worst, std::fabs( double( t( r, c ) ) - ( r == c ? 1.0 : 0.0 ) ) );
    return worst;
}

template <int Dim, class Scalar>
bool all_finite( const pfsph::Mat<Dim, Scalar>& t )
{
    for ( int r = 0; r < Dim; ++r )
        for ( int c = 0; c < Dim; ++c )
            if ( !std::isfinite( double( t( r, c ) ) ) )
                return false;
    return true;
}

//! R diag(values) R^T for a random rotation R (returned in `rotation`, columns = axes).
template <int Dim>
pfsph::Mat<Dim, double> rotated_diagonal( std::mt19937& rng, const double ( &values )[3],
                                          pfsph::Mat<Dim, double>& rotation )
{
    std::normal_distribution<double> g( 0.0, 1.0 );
    for ( int c = 0; c < Dim; ++c ) // Gram-Schmidt
    {
        double v[Dim];
        for ( int r = 0; r < Dim; ++r )
            v[r] = g( rng );
        for ( int p = 0; p < c; ++p )
        {
            double proj = 0;
            for ( int r = 0; r < Dim; ++r )
                proj += v[r] * rotation( r, p );
            for ( int r = 0; r < Dim; ++r )
                v[r] -= proj * rotation( r, p );
        }
        double n = 0;
        for ( int r = 0; r < Dim; ++r )
            n += v[r] * v[r];
        for ( int r = 0; r < Dim; ++r )
            rotation( r, c ) = v[r] / std::sqrt( n );
    }
    pfsph::Mat<Dim, double> m = pfsph::Mat<Dim, double>::zero();
    for ( int r = 0; r < Dim; ++r )
        for ( int c = 0; c < Dim; ++c )
            for ( int k = 0; k < Dim; ++k )
                m( r, c ) += rotation( r, k ) * values[k] * rotation( c, k );
    return m;
}

template <int Dim, class Scalar>
pfsph::Mat<Dim, Scalar> to_scalar( const pfsph::Mat<Dim, double>& m )
{
    pfsph::Mat<Dim, Scalar> out{};
    for ( int r = 0; r < Dim; ++r )
        for ( int c = 0; c < Dim; ++c )
            out( r, c ) = Scalar( m( r, c ) );
    return out;
}

// ---------------------------------------------------------------------------------------------
// filter_tensor on prescribed covariances
// ---------------------------------------------------------------------------------------------

// An isotropic covariance c I gives T = I exactly (to round-off), for any scale c, s_min, eta.
TYPED_TEST( FilterTest, IsotropicCovarianceGivesIdentity )
{
    using Scalar = typename TypeParam::scalar_type;
    constexpr int Dim = TypeParam::dim;
    using mat_type = pfsph::Mat<Dim, Scalar>;
    for ( const double c : { 1e-10, 4e-4, 1.0, 1e4 } )
        for ( const double s_min : { 0.1, 0.5, 1.0 } )
            for ( const double eta : { 0.0, 0.2, 1.0 } )
            {
                mat_type cov = mat_type::identity();
                cov *= Scalar( c );
                const mat_type t = pfsph::filter_tensor( cov, Scalar( s_min ), Scalar( eta ) );
                EXPECT_LE( distance_from_identity( t ), tolerance<Scalar>( 1e-12, 1e-5 ) )
                    << "c = " << c << ", s_min = " << s_min << ", eta = " << eta;
            }
}

// A very flat covariance (one dominant direction u): the small eigenvalues are clamped to
// s_min s_1, so T = (1 - eta + eta s_min) along u and 1 across it, for any orientation.
// With s_min = 1 or eta = 0 the filter is off (T = I).
TYPED_TEST( FilterTest, SminClampForAFlatCovariance )
{
    using Scalar = typename TypeParam::scalar_type;
    constexpr int Dim = TypeParam::dim;
    std::mt19937 rng( 31 );
    const double eta = 0.2;
    for ( const double s_min : { 0.5, 0.1, 1.0 } )
        for ( int t = 0; t < 20; ++t )
        {
            pfsph::Mat<Dim, double> rotation{};
            const double values[3] = { 2.5e-4, 1e-12, 3e-13 };
            const auto cov =
                to_scalar<Dim, Scalar>( rotated_diagonal<Dim>( rng, values, rotation ) );
            const auto tensor =
                to_double( pfsph::filter_tensor( cov, Scalar( s_min ), Scalar( eta ) ) );
            // T u_k = lambda_k u_k with u_k the rotation's columns.
            for ( int k = 0; k < Dim; ++k )
            {
                const double want = k == 0 ? 1.0 - eta + eta * s_min : 1.0;
                for ( int r = 0; r < Dim; ++r )
                {
                    double tu = 0;
                    for ( int c = 0; c < Dim; ++c )
                        tu += tensor( r, c ) * rotation( c, k );
                    EXPECT_NEAR( tu, want * rotation( r, k ), tolerance<Scalar>( 1e-12, 2e-6 ) )
                        << "s_min = " << s_min << ", axis " << k;
                }
            }
        }
    pfsph::Mat<Dim, Scalar> flat = pfsph::Mat<Dim, Scalar>::zero();
    flat( 0, 0 ) = Scalar( 1 );
    EXPECT_LE( distance_from_identity( pfsph::filter_tensor( flat, Scalar( 0.5 ), Scalar( 0 ) ) ),
               tolerance<Scalar>( 1e-15, 1e-7 ) );
}

// For random covariances (symmetric positive semi-definite) T is symmetric, finite, and its
// eigenvalues lie in [1 - eta + eta s_min, 1]; the eigenvector of the largest covariance
// eigenvalue gets the smallest filter eigenvalue (the filter weakens the force along the
// direction where the neighbourhood extends furthest).
TYPED_TEST( FilterTest, SpectrumIsBoundedForRandomCovariances )
{
    using Scalar = typename TypeParam::scalar_type;
    constexpr int Dim = TypeParam::dim;
    std::mt19937 rng( 32 );
    std::uniform_real_distribution<double> u( 0.0, 1.0 );
    const double tol = tolerance<Scalar>( 1e-12, 2e-6 );
    for ( int t = 0; t < 300; ++t )
    {
        const double s_min = 0.05 + 0.95 * u( rng ), eta = u( rng );
        const double values[3] = { u( rng ), u( rng ), u( rng ) };
        pfsph::Mat<Dim, double> rotation{};
        const auto cov = to_scalar<Dim, Scalar>( rotated_diagonal<Dim>( rng, values, rotation ) );
        const auto tensor =
            to_double( pfsph::filter_tensor( cov, Scalar( s_min ), Scalar( eta ) ) );
        ASSERT_TRUE( all_finite( tensor ) );
        for ( int r = 0; r < Dim; ++r )
            for ( int c = 0; c < Dim; ++c )
                EXPECT_NEAR( tensor( r, c ), tensor( c, r ), tol );
        const auto e = pfsph::symmetric_eigen( tensor );
        EXPECT_LE( e.values[0], 1.0 + tol );
        EXPECT_GE( e.values[Dim - 1], 1.0 - eta + eta * s_min - tol );
        // Largest covariance direction: T u = (1 - eta + eta * s~_min / s~_1) u, the smallest.
        int largest = 0;
        for ( int k = 1; k < Dim; ++k )
            largest = values[k] > values[largest] ? k : largest;
        double smallest_clamped = values[largest];
        for ( int k = 0; k < Dim; ++k )
            smallest_clamped =
                std::min( smallest_clamped, std::max( values[k], s_min * values[largest] ) );
        const double want = 1.0 - eta + eta * smallest_clamped / values[largest];
        for ( int r = 0; r < Dim; ++r )
        {
            double tu = 0;
            for ( int c = 0; c < Dim; ++c )
                tu += tensor( r, c ) * rotation( c, largest );
            EXPECT_NEAR( tu, want * rotation( r, largest ), 20 * tol );
        }
    }
}

// A zero (no neighbours) or non-finite covariance gives T = I, never NaN.
TYPED_TEST( FilterTest, SingularCovarianceGivesIdentity )
{
    using Scalar = typename TypeParam::scalar_type;
    constexpr int Dim = TypeParam::dim;
    using mat_type = pfsph::Mat<Dim, Scalar>;
    EXPECT_EQ( distance_from_identity(
                   pfsph::filter_tensor( mat_type::zero(), Scalar( 0.5 ), Scalar( 0.2 ) ) ),
               0.0 );
    mat_type bad = mat_type::identity();
    bad( 0, 0 ) = std::numeric_limits<Scalar>::quiet_NaN();
    const mat_type t = pfsph::filter_tensor( bad, Scalar( 0.5 ), Scalar( 0.2 ) );
    EXPECT_TRUE( all_finite( t ) ) << "a NaN covariance must not leak into T";
}

// ---------------------------------------------------------------------------------------------
// The solver's filter tensors
// ---------------------------------------------------------------------------------------------

template <class Case>
using FilteredSolver =
    pfsph::PcisphSolver<Case::dim, typename Case::scalar_type, exec, pfsph::CubicSpline,
                        pfsph::CosineForce, pfsph::AnisotropicFilter>;

template <int Dim, class Scalar>
pfsph::PcisphConfig<Dim, Scalar> filter_config( double dx, double s_min )
{
    pfsph::PcisphConfig<Dim, Scalar> config;
    config.spacing = Scalar( dx );
    config.filter_s_min = Scalar( s_min );
    config.filter_eta = Scalar( 0.2 );
    config.domain_lo = pfsph_test::constant_vec<Dim, Scalar>( -0.2 );
    config.domain_hi = pfsph_test::constant_vec<Dim, Scalar>( 1.0 );
    return config;
}

std::vector<pfsph::Phase> one_fluid()
{
    return { pfsph::Phase{ "water", true, 1000.0 } };
}

template <int Dim>
pfsph::CoefficientMatrix one_coefficient( double dx )
{
    return pfsph::CoefficientMatrix( 1, { 1.0 / ( 1000.0 * std::pow( dx, Dim ) ) } );
}

//! A lattice block, neighbours and filter tensors computed; positions and tensors on the host.
template <class Case>
struct BlockResult
{
    using vec_type = typename Case::vec_type;
    using mat_type = pfsph::Mat<Case::dim, typename Case::scalar_type>;
    std::vector<vec_type> x;
    std::vector<mat_type> t;
    double H = 0;
};

template <class Case>
BlockResult<Case> filtered_block( const int ( &n )[3], double dx, double s_min )
{
    using Scalar = typename Case::scalar_type;
    using vec_type = typename Case::vec_type;
    constexpr int Dim = Case::dim;
    const auto x = pfsph_test::lattice_block<Dim, Scalar>(
        pfsph_test::constant_vec<Dim, Scalar>( 0.1 ), n, dx );
    FilteredSolver<Case> solver( filter_config<Dim, Scalar>( dx, s_min ), one_fluid(),
                                 one_coefficient<Dim>( dx ) );
    solver.set_particles( x, std::vector<vec_type>( x.size(), vec_type::zero() ),
                          std::vector<int>( x.size(), 0 ) );
    solver.update_neighbours();
    solver.compute_non_pressure();
    BlockResult<Case> out;
    const auto xh = pfsph_test::host_copy( solver.fluid().x );
    const auto th = pfsph_test::host_copy( solver.filter_tensors() );
    for ( int i = 0; i < solver.fluid().count; ++i )
    {
        out.x.push_back( xh( i ) );
        out.t.push_back( th( i ) );
    }
    out.H = double( solver.interaction_radius() );
    return out;
}

//! Lattice index of a block particle along axis d (the block starts at 0.1).
template <class Vec>
int lattice_index( const Vec& x, int d, double dx )
{
    return static_cast<int>( std::lround( ( double( x[d] ) - 0.1 ) / dx ) );
}

// Deep inside a block (every neighbour within k h present) the neighbourhood is the full,
// symmetric lattice: C_i is isotropic and T_i = I. Float: within 1e-5 (covariance round-off).
TYPED_TEST( FilterTest, FullLatticeNeighbourhoodGivesIdentity )
{
    using Scalar = typename TypeParam::scalar_type;
    constexpr int Dim = TypeParam::dim;
    const double dx = 0.02;
    const int n[3] = { Dim == 2 ? 14 : 10, Dim == 2 ? 14 : 10, 10 };
    const auto block = filtered_block<TypeParam>( n, dx, 0.5 );
    const int margin = static_cast<int>( std::ceil( block.H / dx ) );
    int deep = 0;
    for ( std::size_t i = 0; i < block.x.size(); ++i )
    {
        bool inside = true;
        for ( int d = 0; d < Dim; ++d )
        {
            const int k = lattice_index( block.x[i], d, dx );
            inside = inside && k >= margin && k < n[d] - margin;
        }
        if ( !inside )
            continue;
        ++deep;
        EXPECT_LE( distance_from_identity( block.t[i] ), tolerance<Scalar>( 1e-6, 1e-5 ) )
            << "particle at lattice position " << lattice_index( block.x[i], 0, dx ) << ", "
            << lattice_index( block.x[i], 1, dx );
    }
    EXPECT_GE( deep, 4 ) << "block too small for its interaction radius";
}

// At a flat free surface (the top layer of a block, away from its sides) the neighbourhood is
// a half-space: tangential variance s_t > normal variance s_n. The filter predicts (Eqs. 9-11)
// T n = n (eigenvalue 1, the largest) and T t = (1 - eta + eta * s_ratio) t for tangents, with
// s_ratio = max(s_n / s_t, s_min). s_n / s_t is measured from a brute-force covariance (Eq. 7)
// over the same neighbourhood (measured: 0.695 in 2D, 0.651 in 3D, cubic spline, k h = 3.27 dx
// and 2.77 dx); checked with s_min below it (0.5: no clamp) and above it (0.97: clamped).
TYPED_TEST( FilterTest, FlatFreeSurfaceSpectrum )
{
    using Scalar = typename TypeParam::scalar_type;
    constexpr int Dim = TypeParam::dim;
    const double dx = 0.02, eta = 0.2;
    const int n[3] = { Dim == 2 ? 16 : 10, Dim == 2 ? 8 : 10, 6 };
    const int up = Dim - 1;
    for ( const double s_min : { 0.5, 0.97 } )
    {
        SCOPED_TRACE( "s_min = " + std::to_string( s_min ) );
        const auto block = filtered_block<TypeParam>( n, dx, s_min );
        const auto w = pfsph::CubicSpline<Dim, double>::with_support( block.H );
        const int margin = static_cast<int>( std::ceil( block.H / dx ) );
        int surface = 0;
        for ( std::size_t i = 0; i < block.x.size(); ++i )
        {
            if ( lattice_index( block.x[i], up, dx ) != n[up] - 1 )
                continue;
            bool central = true;
            for ( int d = 0; d < Dim - 1; ++d )
            {
                const int k = lattice_index( block.x[i], d, dx );
                central = central && k >= margin && k < n[d] - margin;
            }
            if ( !central )
                continue;
            ++surface;
            // Brute-force covariance of the large neighbourhood, Eq. (7), in double.
            double s_normal = 0, s_tangent = 0, weight = 0;
            for ( std::size_t j = 0; j < block.x.size(); ++j )
            {
                double d2 = 0, dn = 0, dt = 0;
                for ( int d = 0; d < Dim; ++d )
                {
                    const double dd = double( block.x[j][d] ) - double( block.x[i][d] );
                    d2 += dd * dd;
                    if ( d == up )
                        dn = dd;
                    else if ( d == 0 ) // tangential: x (y is the same by symmetry in 3D)
                        dt = dd;
                }
                const double r = std::sqrt( d2 );
                if ( j == i || !( r < block.H ) )
                    continue;
                const double wij = w.value( r );
                s_normal += dn * dn * wij;
                s_tangent += dt * dt * wij;
                weight += wij;
            }
            const double ratio = s_normal / s_tangent;
            ASSERT_LT( ratio, 0.97 ) << "the surface neighbourhood should be anisotropic";
            ASSERT_GT( ratio, 0.5 );
            if ( surface == 1 )
                std::printf( "    surface s_n / s_t = %.4f\n", ratio );
            const double s_ratio = std::max( ratio, s_min );
            const double tangential = 1.0 - eta + eta * s_ratio;

            const auto e = pfsph::symmetric_eigen( to_double( block.t[i] ) );
            const double tol = tolerance<Scalar>( 1e-9, 2e-5 );
            EXPECT_NEAR( e.values[0], 1.0, tol ) << "normal eigenvalue";
            EXPECT_NEAR( std::fabs( e.vectors( up, 0 ) ), 1.0, tol )
                << "the largest eigenvalue's eigenvector is not the surface normal";
            for ( int k = 1; k < Dim; ++k )
                EXPECT_NEAR( e.values[k], tangential, tol ) << "tangential eigenvalue " << k;
            EXPECT_GE( e.values[Dim - 1], 1.0 - eta + eta * s_min - tol );
        }
        EXPECT_GE( surface, 2 );
    }
}

// A lone particle has no neighbours: T = I and no NaN anywhere; a pair has a rank-one
// covariance, clamped by s_min: T = 1 - eta + eta s_min along the pair, 1 across it.
TYPED_TEST( FilterTest, LoneParticleAndPair )
{
    using Scalar = typename TypeParam::scalar_type;
    using vec_type = typename TypeParam::vec_type;
    constexpr int Dim = TypeParam::dim;
    const double dx = 0.02, s_min = 0.5, eta = 0.2;
    {
        FilteredSolver<TypeParam> solver( filter_config<Dim, Scalar>( dx, s_min ), one_fluid(),
                                          one_coefficient<Dim>( dx ) );
        solver.set_particles( { pfsph_test::constant_vec<Dim, Scalar>( 0.5 ) },
                              { vec_type::zero() }, { 0 } );
        solver.update_neighbours();
        solver.compute_non_pressure();
        const auto t = pfsph_test::host_copy( solver.filter_tensors() );
        const auto a = pfsph_test::host_copy( solver.interaction_acceleration() );
        EXPECT_TRUE( all_finite( t( 0 ) ) );
        EXPECT_EQ( distance_from_identity( t( 0 ) ), 0.0 );
        for ( int d = 0; d < Dim; ++d )
            EXPECT_EQ( a( 0 )[d], Scalar( 0 ) );
        const pfsph::StepReport report = solver.step();
        EXPECT_EQ( report.status, pfsph::StepReport::Status::ok );
        const auto x = pfsph_test::host_copy( solver.fluid().x );
        EXPECT_TRUE( pfsph_test::finite( x( 0 ) ) );
    }
    {
        FilteredSolver<TypeParam> solver( filter_config<Dim, Scalar>( dx, s_min ), one_fluid(),
                                          one_coefficient<Dim>( dx ) );
        const vec_type a = pfsph_test::make_vec<Dim, Scalar>( 0.5, 0.5, 0.5 );
        const vec_type b =
            pfsph_test::make_vec<Dim, Scalar>( 0.5 + 1.2 * dx, 0.5 + 0.9 * dx, 0.5 + 0.3 * dx );
        solver.set_particles( { a, b }, { vec_type::zero(), vec_type::zero() }, { 0, 0 } );
        solver.update_neighbours();
        solver.compute_non_pressure();
        const auto t = pfsph_test::host_copy( solver.filter_tensors() );
        const auto x = pfsph_test::host_copy( solver.fluid().x );
        const vec_type axis =
            ( x( 1 ) - x( 0 ) ) * ( Scalar( 1 ) / pfsph::norm( x( 1 ) - x( 0 ) ) );
        for ( int i = 0; i < 2; ++i )
        {
            ASSERT_TRUE( all_finite( t( i ) ) );
            const vec_type ta = t( i ) * axis;
            for ( int d = 0; d < Dim; ++d )
                EXPECT_NEAR( double( ta[d] ), ( 1 - eta + eta * s_min ) * double( axis[d] ),
                             tolerance<Scalar>( 1e-12, 1e-6 ) );
            // Across the pair: trace(T) = (Dim - 1) + (1 - eta + eta s_min).
            double trace = 0;
            for ( int d = 0; d < Dim; ++d )
                trace += double( t( i )( d, d ) );
            EXPECT_NEAR( trace, ( Dim - 1 ) + ( 1 - eta + eta * s_min ),
                         tolerance<Scalar>( 1e-12, 1e-6 ) );
        }
    }
}

} // namespace
