//! Akinci et al. 2013's curvature ("surface area minimisation") force
//! (include/pfsph/models/surface_area_minimisation.hpp, PcisphConfig::surface_area_minimisation):
//! off by default without memory; normals vanish inside a lattice block and point into the fluid
//! at its flat top; the pair term conserves momentum and acts only within a phase; a drop with
//! Akinci's cohesion and curvature keeps its momentum over many steps; gamma is validated.

#include <pfsph/solvers/pcisph.hpp>

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{

using exec = Kokkos::DefaultExecutionSpace;

template <class T>
class Curvature : public ::testing::Test
{};
TYPED_TEST_SUITE( Curvature, pfsph_test::AllCases, pfsph_test::CaseNames );

constexpr double kDx = 0.01;

template <int Dim, class Scalar>
pfsph::PcisphConfig<Dim, Scalar> curvature_config( double gamma )
{
    pfsph::PcisphConfig<Dim, Scalar> c;
    c.spacing = Scalar( kDx );
    c.surface_area_minimisation = Scalar( gamma );
    for ( int d = 0; d < Dim; ++d )
    {
        c.domain_lo[d] = Scalar( -0.5 );
        c.domain_hi[d] = Scalar( 0.5 );
    }
    return c;
}

//! A lattice block of m sites per axis (m odd: one site column on each symmetry plane).
template <int Dim, class Scalar>
std::vector<pfsph::Vec<Dim, Scalar>> block( int m )
{
    const int n[3] = { m, m, m };
    return pfsph_test::lattice_block<Dim, Scalar>( pfsph::Vec<Dim, Scalar>::zero(), n, kDx );
}

TYPED_TEST( Curvature, OffByDefaultWithoutMemory )
{
    constexpr int Dim = TypeParam::dim;
    using Scalar = typename TypeParam::scalar_type;
    using V = pfsph::Vec<Dim, Scalar>;
    pfsph::PcisphConfig<Dim, Scalar> cfg = curvature_config<Dim, Scalar>( 0.0 );
    const pfsph::PcisphConfig<Dim, Scalar> defaults;
    EXPECT_EQ( defaults.surface_area_minimisation, Scalar( 0 ) );
    pfsph::PcisphSolver<Dim, Scalar, exec> solver( cfg, { { "water", true, 1000.0 } } );
    const auto x = block<Dim, Scalar>( 5 );
    solver.set_particles( x, std::vector<V>( x.size(), V::zero() ),
                          std::vector<int>( x.size(), 0 ) );
    ASSERT_EQ( solver.step( Scalar( 1e-4 ) ).status, pfsph::StepReport::Status::ok );
    EXPECT_EQ( solver.normals().extent( 0 ), 0u );
}

TYPED_TEST( Curvature, NormalsVanishInsideAndPointInwardAtTheTop )
{
    constexpr int Dim = TypeParam::dim;
    using Scalar = typename TypeParam::scalar_type;
    using V = pfsph::Vec<Dim, Scalar>;
    const int m = Dim == 2 ? 13 : 9;
    pfsph::PcisphSolver<Dim, Scalar, exec> solver( curvature_config<Dim, Scalar>( 1.0 ),
                                                   { { "water", true, 1000.0 } } );
    const auto x0 = block<Dim, Scalar>( m );
    solver.set_particles( x0, std::vector<V>( x0.size(), V::zero() ),
                          std::vector<int>( x0.size(), 0 ) );
    solver.update_neighbours();
    solver.compute_normals();
    const auto x = pfsph_test::host_copy( solver.fluid().x );
    const auto n = pfsph_test::host_copy( solver.normals() );
    const double h = double( solver.support() );
    const double tol = pfsph_test::tolerance<Scalar>( 1e-12, 2e-5 );
    const double top = ( m - 1 ) * kDx, centre = 0.5 * top;
    int inside = 0, top_centre = 0;
    for ( int i = 0; i < solver.fluid().count; ++i )
    {
        bool deep = true, on_axis = true;
        for ( int d = 0; d < Dim; ++d )
        {
            const double xd = double( x( i )[d] );
            deep = deep && xd > h - 1e-9 && xd < top - h + 1e-9;
            if ( d != 1 )
                on_axis = on_axis && std::abs( xd - centre ) < 1e-6;
        }
        if ( deep )
        {
            ++inside;
            EXPECT_LT( double( norm( n( i ) ) ), tol ) << "interior site " << i;
        }
        if ( on_axis && std::abs( double( x( i )[1] ) - top ) < 1e-6 )
        {
            ++top_centre;
            EXPECT_LT( double( n( i )[1] ), -0.2 ) << "the normal points into the fluid";
            for ( int d = 0; d < Dim; d += 2 ) // the axes other than y
                EXPECT_LT( std::abs( double( n( i )[d] ) ), tol );
        }
    }
    EXPECT_GT( inside, 0 );
    EXPECT_EQ( top_centre, 1 );
}

TYPED_TEST( Curvature, PairTermConservesMomentumWithinAPhase )
{
    constexpr int Dim = TypeParam::dim;
    using Scalar = typename TypeParam::scalar_type;
    using V = pfsph::Vec<Dim, Scalar>;
    std::mt19937 rng( 7 );
    const int m = Dim == 2 ? 12 : 9;
    const int n[3] = { m, m, m };
    auto x = pfsph_test::jittered_block<Dim, Scalar>( rng, V::zero(), n, kDx, 0.2 * kDx );
    // a second fluid of the same density in one corner (sites 0-2), and one of its particles
    // alone in the middle of the first fluid (more than h from the corner): it takes no
    // curvature force from the first
    std::vector<int> phase( x.size(), 0 );
    int lone = -1;
    for ( std::size_t i = 0; i < x.size(); ++i )
    {
        bool corner = true, middle = true;
        for ( int d = 0; d < Dim; ++d )
        {
            corner = corner && double( x[i][d] ) < 2.5 * kDx;
            middle = middle && std::abs( double( x[i][d] ) - 0.5 * ( m - 1 ) * kDx ) < 0.5 * kDx;
        }
        if ( corner )
            phase[i] = 1;
        if ( middle && lone < 0 )
        {
            phase[i] = 1;
            lone = static_cast<int>( i );
        }
    }
    ASSERT_GE( lone, 0 );
    const V lone_x = x[lone];
    pfsph::PcisphSolver<Dim, Scalar, exec> solver(
        curvature_config<Dim, Scalar>( 3.0 ),
        { { "water", true, 1000.0 }, { "oil", true, 1000.0 } } );
    solver.set_particles( x, std::vector<V>( x.size(), V::zero() ), phase );
    solver.update_neighbours();
    solver.compute_normals();
    solver.compute_non_pressure();
    const auto xs = pfsph_test::host_copy( solver.fluid().x );
    const auto a = pfsph_test::host_copy( solver.other_acceleration() );
    const auto nrm = pfsph_test::host_copy( solver.normals() );
    V sum = V::zero();
    double magnitude = 0;
    int found = 0;
    for ( int i = 0; i < solver.fluid().count; ++i )
    {
        sum += a( i );
        magnitude += double( norm( a( i ) ) );
        if ( norm( xs( i ) - lone_x ) == Scalar( 0 ) )
        {
            ++found;
            EXPECT_EQ( double( norm( a( i ) ) ), 0.0 ) << "no force from another phase";
            EXPECT_EQ( double( norm( nrm( i ) ) ), 0.0 ) << "no normal from another phase";
        }
    }
    EXPECT_EQ( found, 1 );
    EXPECT_GT( magnitude, 1.0 );
    EXPECT_LT( double( norm( sum ) ), pfsph_test::tolerance<Scalar>( 1e-12, 1e-5 ) * magnitude );
}

TYPED_TEST( Curvature, DropWithAkinciCohesionKeepsItsMomentum )
{
    constexpr int Dim = TypeParam::dim;
    using Scalar = typename TypeParam::scalar_type;
    using V = pfsph::Vec<Dim, Scalar>;
    using Solver = pfsph::PcisphSolver<Dim, Scalar, exec, pfsph::CubicSpline, pfsph::AkinciForce>;
    std::mt19937 rng( 11 );
    const int m = Dim == 2 ? 14 : 7;
    const int n[3] = { m, m, m };
    const auto x = pfsph_test::jittered_block<Dim, Scalar>( rng, V::zero(), n, kDx, 0.05 * kDx );
    pfsph::PcisphConfig<Dim, Scalar> cfg = curvature_config<Dim, Scalar>( 0.0 );
    cfg.interaction_radius_factor = Scalar( 1.0001 );
    // c_aa of the order of the paper's water, and Akinci's gamma with it
    const double mass = 1000.0 * std::pow( kDx, Dim );
    const double c_aa = 0.05 / ( mass * kDx );
    const double H = double( cfg.interaction_radius_factor ) * double( cfg.support() );
    cfg.surface_area_minimisation = Scalar( pfsph::akinci_gamma( c_aa, H ) );
    EXPECT_NEAR( pfsph::akinci_gamma( c_aa, H ), 2 * M_PI * H * H * H * c_aa, 1e-12 * c_aa );
    pfsph::CoefficientMatrix c( 1 );
    c.set( 0, 0, c_aa );
    Solver solver( cfg, { { "water", true, 1000.0 } }, c );
    solver.set_particles( x, std::vector<V>( x.size(), V::zero() ),
                          std::vector<int>( x.size(), 0 ) );
    double largest_speed = 0;
    for ( int s = 0; s < 200; ++s )
    {
        const pfsph::StepReport r = solver.step();
        ASSERT_EQ( r.status, pfsph::StepReport::Status::ok ) << r.reason;
        largest_speed = std::max( largest_speed, r.max_speed );
    }
    const auto v = pfsph_test::host_copy( solver.fluid().v );
    V p = V::zero();
    for ( int i = 0; i < solver.fluid().count; ++i )
        p += v( i );
    EXPECT_GT( largest_speed, 0.0 );
    EXPECT_EQ( solver.fluid().count, static_cast<int>( x.size() ) );
    EXPECT_LT( double( norm( p ) ) / solver.fluid().count,
               pfsph_test::tolerance<Scalar>( 1e-10, 1e-4 ) * largest_speed );
}

TYPED_TEST( Curvature, GammaIsValidated )
{
    constexpr int Dim = TypeParam::dim;
    using Scalar = typename TypeParam::scalar_type;
    for ( const double bad : { -1.0, double( NAN ) } )
    {
        pfsph::PcisphConfig<Dim, Scalar> cfg = curvature_config<Dim, Scalar>( bad );
        try
        {
            cfg.validate();
            ADD_FAILURE() << "accepted gamma " << bad;
        }
        catch ( const std::invalid_argument& e )
        {
            EXPECT_NE( std::string( e.what() ).find( "surface_area_minimisation" ),
                       std::string::npos );
        }
    }
}

} // namespace
