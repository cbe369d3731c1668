//! Prescribed motion of solid phases (solvers/solid_motion.hpp): the kinematics of a motion,
//! the solids' positions and neighbour rows after moving, a gate that holds a column until it
//! is lifted, a no-slip plate that drags the fluid above it (and a free-slip one that does
//! not), and rejection of invalid motions. Floating bodies (solvers/floating_body.hpp): free
//! flight, collisions, momentum exchanged with the fluid, a box sliding with and without
//! friction on the floor and on another body, Archimedes' draft, a tall box that capsizes and a
//! wide one that rights itself, landing on the floor, invalid bodies. 2D and 3D, double and
//! float.

#include "test_support.hpp"

#include <pfsph/solvers/pcisph.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace
{

using pfsph_test::expect_invalid;

using exec = Kokkos::DefaultExecutionSpace;
using pfsph_test::make_vec;

template <class T>
class MotionTest : public ::testing::Test
{};
TYPED_TEST_SUITE( MotionTest, pfsph_test::AllCases, pfsph_test::CaseNames );

template <class Case>
using Solver = pfsph::PcisphSolver<Case::dim, typename Case::scalar_type, exec>;
template <class Case>
using Motion = pfsph::SolidMotion<Case::dim, typename Case::scalar_type>;

const std::vector<pfsph::Phase> phases = {
    { "water", true, 1000.0 }, { "wall", false, 0.0 }, { "gate", false, 0.0 } };

//! The unit vector along axis `d`, times `s`.
template <int Dim, class Scalar>
pfsph::Vec<Dim, Scalar> axis( int d, double s )
{
    auto v = pfsph::Vec<Dim, Scalar>::zero();
    v[d] = Scalar( s );
    return v;
}

//! A particle layout on the lattice of spacing dx: cell (i, j[, k]) -> x = (idx + 1/2) dx.
template <int Dim, class Scalar>
struct Layout
{
    using vec_type = pfsph::Vec<Dim, Scalar>;
    explicit Layout( double spacing ) : dx( spacing ) {}
    double dx;
    std::vector<vec_type> fluid_x, fluid_v, solid_x;
    std::vector<int> fluid_phase, solid_phase;

    //! The lattice points of the cells [lo, hi) (cell idx at (idx + 1/2) dx; the last axis
    //! is "up": in 2D (x, up), in 3D (x, y, up), k unused in 2D).
    std::vector<vec_type> cells( const int lo[3], const int hi[3] ) const
    {
        const int n[3] = { hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2] };
        return pfsph_test::lattice_block<Dim, Scalar>(
            make_vec<Dim, Scalar>( ( lo[0] + 0.5 ) * dx, ( lo[1] + 0.5 ) * dx,
                                   ( lo[2] + 0.5 ) * dx ),
            n, dx );
    }
    void fluid( const int lo[3], const int hi[3] )
    {
        for ( const vec_type& x : cells( lo, hi ) )
        {
            fluid_x.push_back( x );
            fluid_v.push_back( vec_type::zero() );
            fluid_phase.push_back( 0 );
        }
    }
    void solid( const int lo[3], const int hi[3], int phase )
    {
        for ( const vec_type& x : cells( lo, hi ) )
        {
            solid_x.push_back( x );
            solid_phase.push_back( phase );
        }
    }
};

//! Box bounds with the vertical range given last: {x0, (y0,) up0} .. {x1, (y1,) up1}.
template <int Dim>
void bounds( int out_lo[3], int out_hi[3], int x0, int x1, int y0, int y1, int up0, int up1 )
{
    out_lo[0] = x0;
    out_hi[0] = x1;
    if ( Dim == 2 )
    {
        out_lo[1] = up0;
        out_hi[1] = up1;
        out_lo[2] = out_hi[2] = 0;
    }
    else
    {
        out_lo[1] = y0;
        out_hi[1] = y1;
        out_lo[2] = up0;
        out_hi[2] = up1;
    }
}

template <int Dim, class Scalar>
pfsph::PcisphConfig<Dim, Scalar> config_for( double dx, double lo, double hi )
{
    pfsph::PcisphConfig<Dim, Scalar> c;
    c.spacing = Scalar( dx );
    c.gravity[Dim - 1] = Scalar( -9.81 );
    c.solid_volume = pfsph::SolidVolume::rest;
    c.domain_lo = pfsph_test::constant_vec<Dim, Scalar>( lo );
    c.domain_hi = pfsph_test::constant_vec<Dim, Scalar>( hi );
    return c;
}

TYPED_TEST( MotionTest, KinematicsAreConsistent )
{
    constexpr int Dim = TypeParam::dim;
    using S = typename TypeParam::scalar_type;
    using M = Motion<TypeParam>;
    // Lifted along the last axis at 2 m/s after a 0.1 s ramp, starting at 0.05 s, for 0.5 m.
    const M lift = M::lifted( 1, axis<Dim, S>( Dim - 1, 2.0 ), 0.5, 0.1, 0.05 );
    EXPECT_EQ( pfsph::norm( lift.displacement( 0.05 ) ), S( 0 ) );
    EXPECT_NEAR( lift.displacement( 0.15 )[Dim - 1], 0.1, 1e-6 );       // 1/2 (2/0.1) 0.1^2
    EXPECT_NEAR( lift.displacement( 0.25 )[Dim - 1], 0.1 + 0.2, 1e-6 ); // + 2 m/s 0.1 s
    EXPECT_NEAR( lift.displacement( 10.0 )[Dim - 1], 0.5, 1e-6 );       // stopped
    EXPECT_EQ( pfsph::norm( lift.velocity_at( 10.0 ) ), S( 0 ) );
    EXPECT_NEAR( lift.velocity_at( 0.1 )[Dim - 1], 1.0, 1e-6 ); // half way up the ramp
    // s' is the derivative of s: central differences at points of every phase of the motion.
    const M swing = M::oscillating( 1, axis<Dim, S>( 0, 0.03 ), 0.8, 0.02 );
    const M swell = M::oscillating( 1, axis<Dim, S>( 0, 0.03 ), 0.8, 0.02, 0.2 ); // ramped
    EXPECT_NEAR( swell.displacement( 0.12 )[0],
                 0.5 * 0.03 * std::sin( 2 * pfsph::pi<double> * 0.1 / 0.8 ), 1e-7 );
    EXPECT_NEAR( swell.displacement( 0.62 )[0], swing.displacement( 0.62 )[0], 1e-7 );
    for ( const M& m : { lift, swing, swell } )
        for ( double t : { 0.07, 0.12, 0.2, 0.26, 0.3, 0.6 } )
        {
            const double e = 1e-5;
            const auto fd = ( m.displacement( t + e ) - m.displacement( t - e ) ) * S( 0.5 / e );
            const auto v = m.velocity_at( t );
            for ( int d = 0; d < Dim; ++d )
                EXPECT_NEAR( double( fd[d] ), double( v[d] ),
                             pfsph_test::tolerance<S>( 1e-6, 2e-2 ) * m.max_speed() )
                    << "t " << t << " axis " << d;
        }
    EXPECT_NEAR( swing.max_speed(), 0.03 * 2 * pfsph::pi<double> / 0.8, 1e-7 );
    auto lo = pfsph::Vec<Dim, S>::zero(), hi = lo;
    const auto x0 = pfsph_test::constant_vec<Dim, S>( 0.25 );
    swing.sweep( x0, lo, hi );
    EXPECT_NEAR( lo[0], 0.25 - 0.03, 1e-7 );
    EXPECT_NEAR( hi[0], 0.25 + 0.03, 1e-7 );
    lift.sweep( x0, lo, hi );
    EXPECT_NEAR( hi[Dim - 1], 0.75, 1e-7 );
    EXPECT_EQ( lo[Dim - 1], S( 0.25 ) );
}

//! After steps of a moving gate (phase 2) beside a static wall (phase 1), every solid particle
//! sits where the motion puts it, and each fluid particle's solid row holds exactly the solids
//! within h (brute force over the moved positions).
TYPED_TEST( MotionTest, MovedSolidsAreWhereTheMotionPutsThemAndInTheRows )
{
    constexpr int Dim = TypeParam::dim;
    using S = typename TypeParam::scalar_type;
    const double dx = 0.01;
    Layout<Dim, S> layout( dx );
    int lo[3], hi[3];
    bounds<Dim>( lo, hi, 0, 6, 0, 4, 0, 6 );
    layout.fluid( lo, hi );
    bounds<Dim>( lo, hi, -3, 10, -3, 7, -3, 0 );
    layout.solid( lo, hi, 1 ); // floor
    bounds<Dim>( lo, hi, 6, 8, 0, 4, 0, 8 );
    layout.solid( lo, hi, 2 ); // gate
    auto config = config_for<Dim, S>( dx, -0.03, 0.12 );
    config.solid_motions.push_back(
        Motion<TypeParam>::lifted( 2, axis<Dim, S>( Dim - 1, 0.5 ), 0.04, 0.004 ) );
    Solver<TypeParam> solver( config, phases );
    solver.set_particles( layout.fluid_x, layout.fluid_v, layout.fluid_phase, layout.solid_x,
                          layout.solid_phase );
    while ( solver.time() < 0.07 )
        ASSERT_EQ( solver.step().status, pfsph::StepReport::Status::ok );
    const auto lift = config.solid_motions[0].displacement( solver.time() );
    EXPECT_GT( double( lift[Dim - 1] ), 3 * dx ); // it has moved a few spacings

    // Expected positions: the initial ones, the gate's lifted; compared as sorted lists.
    auto key = []( const pfsph::Vec<Dim, S>& x ) {
        std::vector<double> k( Dim );
        for ( int d = 0; d < Dim; ++d )
            k[d] = double( x[d] );
        return k;
    };
    std::vector<std::vector<double>> expected, got;
    for ( std::size_t i = 0; i < layout.solid_x.size(); ++i )
        expected.push_back(
            key( layout.solid_phase[i] == 2 ? layout.solid_x[i] + lift : layout.solid_x[i] ) );
    const auto xb = pfsph_test::host_copy( solver.solid().x );
    for ( int b = 0; b < solver.solid().count; ++b )
        got.push_back( key( xb( b ) ) );
    std::sort( expected.begin(), expected.end() );
    std::sort( got.begin(), got.end() );
    ASSERT_EQ( got.size(), expected.size() );
    for ( std::size_t i = 0; i < got.size(); ++i )
        for ( int d = 0; d < Dim; ++d )
            ASSERT_NEAR( got[i][d], expected[i][d], pfsph_test::tolerance<S>( 1e-12, 2e-6 ) );

    // The rows of a step are built at its start from the fluid there and the solids where
    // the step moves them (the current ones): step once more and compare, with a margin for
    // the fluid's own motion in that step (v dt).
    const auto report = solver.step();
    ASSERT_EQ( report.status, pfsph::StepReport::Status::ok );
    const auto xs = pfsph_test::host_copy( solver.solid().x );
    const auto& rows = solver.solid_rows();
    const auto table = pfsph_test::host_copy( rows.table );
    const auto near = pfsph_test::host_copy( rows.near );
    const auto xf = pfsph_test::host_copy( solver.fluid().x );
    const double h = double( solver.config().support() );
    const double margin = report.max_speed * report.dt + 1e-6;
    EXPECT_LT( margin, 0.2 * dx );
    int checked = 0;
    for ( int i = 0; i < solver.fluid().count; ++i )
    {
        std::vector<int> row;
        for ( int k = 0; k < near( i ); ++k )
            row.push_back( table( i, k ) );
        for ( int b = 0; b < solver.solid().count; ++b )
        {
            const double r = double( pfsph::norm( xf( i ) - xs( b ) ) );
            const bool listed = std::find( row.begin(), row.end(), b ) != row.end();
            if ( r < h - margin )
            {
                EXPECT_TRUE( listed ) << "fluid " << i << " misses solid " << b << " at " << r;
                ++checked;
            }
            if ( r > h + margin )
            {
                EXPECT_FALSE( listed ) << "fluid " << i << " lists solid " << b << " at " << r;
            }
        }
    }
    EXPECT_GT( checked, 0 );
}

//! A column behind a gate: at rest while the gate stands (start 0.1 s), out past the gate's
//! place once it has been lifted.
TYPED_TEST( MotionTest, GateHoldsTheColumnUntilLifted )
{
    constexpr int Dim = TypeParam::dim;
    using S = typename TypeParam::scalar_type;
    const double dx = 0.01;
    const int n = Dim == 2 ? 12 : 8; // column n wide, 2n high (and n/2 deep in 3D)
    const int depth = n / 2;
    Layout<Dim, S> layout( dx );
    int lo[3], hi[3];
    bounds<Dim>( lo, hi, 0, n, 0, depth, 0, 2 * n );
    layout.fluid( lo, hi );
    // tank 4n long with walls of 3 layers, open on top; the side walls of 3D span the depth
    bounds<Dim>( lo, hi, -3, 4 * n + 3, -3, depth + 3, -3, 0 );
    layout.solid( lo, hi, 1 );
    bounds<Dim>( lo, hi, -3, 0, 0, depth, 0, 3 * n );
    layout.solid( lo, hi, 1 );
    bounds<Dim>( lo, hi, 4 * n, 4 * n + 3, 0, depth, 0, 3 * n );
    layout.solid( lo, hi, 1 );
    if ( Dim == 3 )
    {
        bounds<Dim>( lo, hi, -3, 4 * n + 3, -3, 0, 0, 3 * n );
        layout.solid( lo, hi, 1 );
        bounds<Dim>( lo, hi, -3, 4 * n + 3, depth, depth + 3, 0, 3 * n );
        layout.solid( lo, hi, 1 );
    }
    bounds<Dim>( lo, hi, n, n + 3, 0, depth, 0, 2 * n + 4 );
    layout.solid( lo, hi, 2 ); // the gate, 3 layers
    auto config = config_for<Dim, S>( dx, -0.03, 0.0 );
    for ( int d = 0; d < Dim; ++d )
        config.domain_hi[d] = S( ( d == 0 ? 4 * n + 3 : d == Dim - 1 ? 4 * n : depth + 3 ) * dx );
    const double start = 0.1;
    config.solid_motions.push_back(
        Motion<TypeParam>::lifted( 2, axis<Dim, S>( Dim - 1, 2.0 ), 3 * n * dx, 0.0, start ) );
    Solver<TypeParam> solver( config, phases );
    solver.set_particles( layout.fluid_x, layout.fluid_v, layout.fluid_phase, layout.solid_x,
                          layout.solid_phase );
    auto front = [&] {
        const auto x = pfsph_test::host_copy( solver.fluid().x );
        double f = 0;
        for ( int i = 0; i < solver.fluid().count; ++i )
            f = std::max( f, double( x( i )[0] ) );
        return f;
    };
    while ( solver.time() < start )
        ASSERT_EQ( solver.step().status, pfsph::StepReport::Status::ok );
    EXPECT_LT( front(), ( n + 0.1 ) * dx ); // held: the column's last particles at n - 1/2
    while ( solver.time() < start + 0.15 )
        ASSERT_EQ( solver.step().status, pfsph::StepReport::Status::ok );
    EXPECT_GT( front(), ( n + 8 ) * dx ); // out, past the gate's three layers
    EXPECT_EQ( solver.removed_total(), 0 );
}

//! A fluid layer in a box whose floor is a long plate sliding along x at U under the static
//! side walls: with a no-slip wall (boundary viscosity) the plate drags the bottom layer
//! along (the box is closed, so the layers above flow back), with a free-slip wall the layer
//! stays at rest; no particle is faster than the plate.
TYPED_TEST( MotionTest, NoSlipPlateDragsTheFluidFreeSlipDoesNot )
{
    constexpr int Dim = TypeParam::dim;
    using S = typename TypeParam::scalar_type;
    const double dx = 0.01, U = 0.2;
    const int n = Dim == 2 ? 20 : 8, depth = 4;
    double bottom_vx[2];
    for ( int slip = 0; slip < 2; ++slip )
    {
        Layout<Dim, S> layout( dx );
        int lo[3], hi[3];
        bounds<Dim>( lo, hi, 0, n, 0, n, 0, depth );
        layout.fluid( lo, hi );
        // the plate reaches 10 cells beyond the walls on both sides (it moves 2 in 0.1 s)
        bounds<Dim>( lo, hi, -13, n + 13, -13, n + 13, -3, 0 );
        layout.solid( lo, hi, 2 );
        bounds<Dim>( lo, hi, -3, 0, -3, n + 3, 0, depth + 3 );
        layout.solid( lo, hi, 1 );
        bounds<Dim>( lo, hi, n, n + 3, -3, n + 3, 0, depth + 3 );
        layout.solid( lo, hi, 1 );
        if ( Dim == 3 )
        {
            bounds<Dim>( lo, hi, 0, n, -3, 0, 0, depth + 3 );
            layout.solid( lo, hi, 1 );
            bounds<Dim>( lo, hi, 0, n, n, n + 3, 0, depth + 3 );
            layout.solid( lo, hi, 1 );
        }
        auto config = config_for<Dim, S>( dx, -0.15, 0.35 );
        config.viscosity = S( 1e-3 );
        config.boundary_viscosity = slip == 0 ? S( 1e-3 ) : S( 0 );
        config.solid_motions.push_back(
            Motion<TypeParam>::lifted( 2, axis<Dim, S>( 0, U ), 10.0, 0.0, 0.0 ) );
        Solver<TypeParam> solver( config, phases );
        solver.set_particles( layout.fluid_x, layout.fluid_v, layout.fluid_phase, layout.solid_x,
                              layout.solid_phase );
        while ( solver.time() < 0.1 )
            ASSERT_EQ( solver.step().status, pfsph::StepReport::Status::ok );
        const auto v = pfsph_test::host_copy( solver.fluid().v );
        const auto x = pfsph_test::host_copy( solver.fluid().x );
        double sum = 0, top = -1e9;
        int bottom = 0;
        for ( int i = 0; i < solver.fluid().count; ++i )
        {
            top = std::max( top, double( v( i )[0] ) );
            if ( double( x( i )[Dim - 1] ) < dx )
            {
                sum += double( v( i )[0] );
                ++bottom;
            }
        }
        ASSERT_GT( bottom, 0 );
        bottom_vx[slip] = sum / bottom;
        EXPECT_LT( top, 1.05 * U ) << ( slip == 0 ? "no-slip" : "free-slip" );
        EXPECT_EQ( solver.removed_total(), 0 );
    }
    std::printf( "[plate] bottom layer vx / U: no-slip %.3f, free-slip %.4f\n", bottom_vx[0] / U,
                 bottom_vx[1] / U );
    // measured: 0.36 U (2D), 0.21 U (3D, whose side walls at y hold the layer back too)
    EXPECT_GT( bottom_vx[0], 0.1 * U );
    EXPECT_LT( std::fabs( bottom_vx[1] ), 0.02 * U );
}

//! Rotations: theta' is the derivative of theta, R is a rotation (distances to the pivot and
//! between particles kept), a quarter turn about +z maps x to y, and a point's velocity is the
//! derivative of its position; in 3D about a tilted axis, which stays fixed.
TYPED_TEST( MotionTest, RotationKinematicsAreConsistent )
{
    constexpr int Dim = TypeParam::dim;
    using S = typename TypeParam::scalar_type;
    using M = Motion<TypeParam>;
    using V = pfsph::Vec<Dim, S>;
    const double pi = pfsph::pi<double>;
    const V pivot = make_vec<Dim, S>( 0.1, -0.2, 0.3 );
    const typename M::axis_type z{ { 0, 0, 1 } }, tilted{ { 1, 2, 2 } };
    // pi/2 rad/s after a 0.2 s ramp from t = 0.1, stopping after a full turn
    const M spin = M::rotating( 1, pivot, 0.5 * pi, 2 * pi, 0.2, 0.1 );
    EXPECT_EQ( spin.angle_at( 0.1 ), 0.0 );
    EXPECT_NEAR( spin.angle_at( 0.3 ), 0.5 * 0.5 * pi * 0.2, 1e-12 );       // 1/2 w ramp
    EXPECT_NEAR( spin.angle_at( 1.3 ), 0.05 * pi + 0.5 * pi * 1.0, 1e-12 ); // + w 1 s
    EXPECT_NEAR( spin.angle_at( 100.0 ), 2 * pi, 1e-12 );                   // stopped
    EXPECT_EQ( spin.angular_velocity_at( 100.0 ), 0.0 );
    const M back = M::rotating( 1, pivot, -0.5 * pi );
    EXPECT_NEAR( back.angle_at( 1.0 ), -0.5 * pi, 1e-12 ); // clockwise, never stops
    // a quarter turn about +z maps the x offset onto y (about -z: onto -y)
    const M quarter = M::rotating( 1, pivot, 0.5 * pi, 0.5 * pi, 0.0, 0.0, z );
    const V x0 = pivot + make_vec<Dim, S>( 0.1, 0.0, 0.0 );
    const V turned = quarter.position( x0, 1.0 ) - pivot;
    EXPECT_NEAR( double( turned[0] ), 0.0, pfsph_test::tolerance<S>( 1e-14, 1e-7 ) );
    EXPECT_NEAR( double( turned[1] ), 0.1, pfsph_test::tolerance<S>( 1e-14, 1e-7 ) );
    const typename M::axis_type minus_z{ { 0, 0, -1 } };
    const M clockwise = M::rotating( 1, pivot, 0.5 * pi, 0.5 * pi, 0.0, 0.0, minus_z );
    EXPECT_NEAR( double( ( clockwise.position( x0, 1.0 ) - pivot )[1] ), -0.1,
                 pfsph_test::tolerance<S>( 1e-14, 1e-7 ) );
    // flap: 0.1 rad amplitude, 0.8 s period, amplitude ramped over 0.4 s
    const M flap = M::rocking( 1, pivot, 0.1, 0.8, 0.05, 0.4 );
    EXPECT_NEAR( flap.angle_at( 0.25 ), 0.5 * 0.1 * std::sin( 2 * pi * 0.2 / 0.8 ), 1e-12 );
    std::vector<M> motions = { spin, back, flap };
    if ( Dim == 3 )
        motions.push_back( M::rocking( 1, pivot, 0.3, 0.5, 0.0, 0.0, tilted ) );
    const V y0 = pivot + make_vec<Dim, S>( -0.05, 0.12, 0.07 );
    for ( const M& m : motions )
        for ( double t : { 0.07, 0.15, 0.25, 0.31, 0.6, 1.2 } )
        {
            const double e = 1e-5;
            EXPECT_NEAR( ( m.angle_at( t + e ) - m.angle_at( t - e ) ) / ( 2 * e ),
                         m.angular_velocity_at( t ), 1e-6 * m.max_speed( 1.0 ) );
            const V x = m.position( x0, t ), y = m.position( y0, t );
            const double tol = pfsph_test::tolerance<S>( 1e-12, 1e-6 );
            EXPECT_NEAR( double( pfsph::norm( x - pivot ) ), double( pfsph::norm( x0 - pivot ) ),
                         tol );
            EXPECT_NEAR( double( pfsph::norm( x - y ) ), double( pfsph::norm( x0 - y0 ) ), tol );
            if ( Dim == 3 && m.axis[0] == tilted[0] )
            {
                // a point on the axis stays where it is
                const V on_axis = pivot + make_vec<Dim, S>( 0.1, 0.2, 0.2 );
                EXPECT_NEAR( double( pfsph::norm( m.position( on_axis, t ) - on_axis ) ), 0.0,
                             tol );
            }
            const V fd = ( m.position( x0, t + e ) - m.position( x0, t - e ) ) * S( 0.5 / e );
            const V v = m.point_velocity( x0, t );
            const double radius = double( pfsph::norm( x0 - pivot ) );
            for ( int d = 0; d < Dim; ++d )
                EXPECT_NEAR( double( fd[d] ), double( v[d] ),
                             pfsph_test::tolerance<S>( 1e-6, 2e-2 ) * m.max_speed( radius ) )
                    << "t " << t << " axis " << d;
            EXPECT_LE( double( pfsph::norm( v ) ), m.max_speed( radius ) * ( 1 + 1e-6 ) );
        }
    // sweep: a full turn gives the circle's box; a part turn and a rocking motion boxes that
    // hold every position along the way, little larger than the arc's
    auto lo = V::zero(), hi = lo;
    spin.sweep( x0, lo, hi ); // the circle of radius 0.1 about the pivot, as a box
    EXPECT_NEAR( double( lo[0] ), 0.0, 1e-7 );
    EXPECT_NEAR( double( hi[1] ), -0.1, 1e-7 );
    for ( const M& m : { quarter, clockwise, flap } )
    {
        m.sweep( y0, lo, hi );
        V seen_lo = y0, seen_hi = y0;
        for ( int k = 0; k <= 400; ++k )
        {
            const V x = m.position( y0, 0.01 * k );
            for ( int d = 0; d < Dim; ++d )
            {
                EXPECT_LE( double( lo[d] ), double( x[d] ) + 1e-7 ) << "t " << 0.01 * k;
                EXPECT_GE( double( hi[d] ), double( x[d] ) - 1e-7 ) << "t " << 0.01 * k;
                seen_lo[d] = std::min( seen_lo[d], x[d] );
                seen_hi[d] = std::max( seen_hi[d], x[d] );
            }
        }
        for ( int d = 0; d < Dim; ++d )
        {
            EXPECT_GT( double( lo[d] ), double( seen_lo[d] ) - 2e-3 );
            EXPECT_LT( double( hi[d] ), double( seen_hi[d] ) + 2e-3 );
        }
    }
}

//! A paddle turning in a fluid beside a static floor: after steps every solid particle is at
//! motion.position(x0, t) of its reference position and moves at point_velocity(x0, t)
//! (static ones stay and have zero velocity), through the re-sorts of every step.
TYPED_TEST( MotionTest, RotatedSolidsAreWhereTheMotionPutsThem )
{
    constexpr int Dim = TypeParam::dim;
    using S = typename TypeParam::scalar_type;
    using M = Motion<TypeParam>;
    const double dx = 0.01;
    Layout<Dim, S> layout( dx );
    int lo[3], hi[3];
    bounds<Dim>( lo, hi, 0, 10, 0, 4, 0, 6 );
    layout.fluid( lo, hi );
    bounds<Dim>( lo, hi, -3, 13, -3, 7, -3, 0 );
    layout.solid( lo, hi, 1 ); // floor
    bounds<Dim>( lo, hi, 4, 6, 0, 4, 8, 14 );
    layout.solid( lo, hi, 2 ); // paddle above the fluid, turning about its lower end
    auto config = config_for<Dim, S>( dx, -0.03, 0.16 );
    const auto pivot = make_vec<Dim, S>( 0.05, 0.02, 0.08 );
    const typename M::axis_type axis{ { 0, Dim == 3 ? 1.0 : 0.0, 1 } };
    config.solid_motions.push_back( M::rotating(
        2, pivot, 4.0, 1.2, 0.01, 0.0, Dim == 3 ? axis : typename M::axis_type{ { 0, 0, 1 } } ) );
    Solver<TypeParam> solver( config, phases );
    solver.set_particles( layout.fluid_x, layout.fluid_v, layout.fluid_phase, layout.solid_x,
                          layout.solid_phase );
    while ( solver.time() < 0.2 )
        ASSERT_EQ( solver.step().status, pfsph::StepReport::Status::ok );
    const M& m = solver.config().solid_motions[0];
    const double t = solver.time();
    EXPECT_GT( m.angle_at( t ), 0.7 ); // it has turned a good part of its way (1.2 rad)
    const auto xb = pfsph_test::host_copy( solver.solid().x );
    const auto x0 = pfsph_test::host_copy( solver.solid().x0 );
    const auto vb = pfsph_test::host_copy( solver.solid_velocity() );
    const auto phase = pfsph_test::host_copy( solver.solid().phase );
    ASSERT_EQ( int( x0.extent( 0 ) ), solver.solid().count );
    // the reference positions are the initial ones, as a set
    std::vector<std::vector<double>> initial, reference;
    for ( std::size_t i = 0; i < layout.solid_x.size(); ++i )
        initial.push_back( { double( layout.solid_x[i][0] ), double( layout.solid_x[i][Dim - 1] ),
                             double( layout.solid_x[i][1] ) } );
    int moving = 0;
    const double tol = pfsph_test::tolerance<S>( 1e-12, 2e-6 );
    for ( int b = 0; b < solver.solid().count; ++b )
    {
        reference.push_back(
            { double( x0( b )[0] ), double( x0( b )[Dim - 1] ), double( x0( b )[1] ) } );
        const bool turns = phase( b ) == 2;
        moving += turns;
        const auto want_x = turns ? m.position( x0( b ), t ) : x0( b );
        const auto want_v = turns ? m.point_velocity( x0( b ), t ) : pfsph::Vec<Dim, S>::zero();
        for ( int d = 0; d < Dim; ++d )
        {
            ASSERT_NEAR( double( xb( b )[d] ), double( want_x[d] ), tol ) << "solid " << b;
            ASSERT_NEAR( double( vb( b )[d] ), double( want_v[d] ),
                         pfsph_test::tolerance<S>( 1e-9, 1e-5 ) )
                << "solid " << b;
        }
    }
    std::sort( initial.begin(), initial.end() );
    std::sort( reference.begin(), reference.end() );
    EXPECT_EQ( initial, reference );
    EXPECT_GT( moving, 0 );
}

//! Circular Couette flow (2D): fluid fills the annulus R1 < r < R2 between an inner cylinder
//! turning at Omega (no-slip) and a static outer one. The steady azimuthal velocity is
//! u(r) = A r + B / r, A = -Omega R1^2 / (R2^2 - R1^2), B = Omega R1^2 R2^2 / (R2^2 - R1^2).
//! The walls are rings of particles (3 layers), so the effective walls lie half a spacing
//! outside the last fluid ring.
TYPED_TEST( MotionTest, TurningCylinderDrivesCouetteFlow )
{
    constexpr int Dim = TypeParam::dim;
    if ( Dim != 2 )
        GTEST_SKIP() << "2D case (an axial cylinder in 3D needs ends)";
    using S = typename TypeParam::scalar_type;
    using V = pfsph::Vec<Dim, S>;
    const double pi = pfsph::pi<double>;
    const int n1 = 16, n2 = 32; // R1 = n1 dx, R2 = n2 dx
    const double dx = 0.01;
    const double r1 = n1 * dx, r2 = n2 * dx, omega = 0.0625, nu = 1e-3; // U = 0.01 m/s, Re 1.6
    Layout<Dim, S> layout( dx );
    auto ring = [&]( double r, bool fluid, int phase ) {
        const int count = static_cast<int>( std::lround( 2 * pi * r / dx ) );
        for ( int k = 0; k < count; ++k )
        {
            const double a = 2 * pi * ( k + 0.5 * ( static_cast<int>( r / dx ) % 2 ) ) / count;
            const V x = make_vec<Dim, S>( r * std::cos( a ), r * std::sin( a ) );
            if ( fluid )
            {
                layout.fluid_x.push_back( x );
                layout.fluid_v.push_back( V::zero() );
                layout.fluid_phase.push_back( 0 );
            }
            else
            {
                layout.solid_x.push_back( x );
                layout.solid_phase.push_back( phase );
            }
        }
    };
    for ( int k = 0; k < n2 - n1; ++k )
        ring( r1 + ( k + 0.5 ) * dx, true, 0 );
    for ( int k = 0; k < 3; ++k )
    {
        ring( r1 - ( k + 0.5 ) * dx, false, 2 ); // turning
        ring( r2 + ( k + 0.5 ) * dx, false, 1 ); // static
    }
    double rms[2] = { 0, 0 };
    for ( const auto mode : { pfsph::WallVelocity::rigid, pfsph::WallVelocity::extrapolated } )
    {
        const bool extrapolated = mode == pfsph::WallVelocity::extrapolated;
        auto config = config_for<Dim, S>( dx, -r2 - 4 * dx, r2 + 4 * dx );
        config.gravity = V::zero();
        config.viscosity = S( nu );
        config.boundary_viscosity = S( nu );
        config.wall_velocity = mode;
        config.dt_max = S( 1 ); // the viscous limit, 0.03 h^2 / nu = 12 ms, sets the step
        config.solid_motions.push_back( Motion<TypeParam>::rotating( 2, V::zero(), omega ) );
        Solver<TypeParam> solver( config, phases );
        solver.set_particles( layout.fluid_x, layout.fluid_v, layout.fluid_phase, layout.solid_x,
                              layout.solid_phase );
        const double viscous_time = ( r2 - r1 ) * ( r2 - r1 ) / nu;
        while ( solver.time() < 0.6 * viscous_time ) // the slowest mode then decays to 0.3 %
            ASSERT_EQ( solver.step().status, pfsph::StepReport::Status::ok );
        const auto x = pfsph_test::host_copy( solver.fluid().x );
        const auto v = pfsph_test::host_copy( solver.fluid().v );
        const int rings = n2 - n1;
        std::vector<double> sum( rings, 0.0 ), radial( rings, 0.0 );
        std::vector<int> count( rings, 0 );
        for ( int i = 0; i < solver.fluid().count; ++i )
        {
            const double px = double( x( i )[0] ), py = double( x( i )[1] ),
                         r = std::hypot( px, py );
            const int k = static_cast<int>( std::floor( ( r - r1 ) / dx ) );
            if ( k < 0 || k >= rings )
                continue;
            sum[k] += ( -py * double( v( i )[0] ) + px * double( v( i )[1] ) ) / r;
            radial[k] += ( px * double( v( i )[0] ) + py * double( v( i )[1] ) ) / r;
            ++count[k];
        }
        const double u_wall = omega * r1, a = -omega * r1 * r1 / ( r2 * r2 - r1 * r1 ),
                     b = omega * r1 * r1 * r2 * r2 / ( r2 * r2 - r1 * r1 );
        double worst = 0, worst_inner = 0, worst_radial = 0, l2 = 0;
        for ( int k = 0; k < rings; ++k )
        {
            ASSERT_GT( count[k], 0 ) << "ring " << k;
            const double r = r1 + ( k + 0.5 ) * dx, exact = a * r + b / r;
            const double err = std::fabs( sum[k] / count[k] - exact ) / u_wall;
            l2 += err * err;
            ( k >= 2 && k < rings - 2 ? worst_inner : worst ) =
                std::max( k >= 2 && k < rings - 2 ? worst_inner : worst, err );
            worst_radial = std::max( worst_radial, std::fabs( radial[k] / count[k] ) / u_wall );
        }
        worst = std::max( worst, worst_inner );
        l2 = std::sqrt( l2 / rings );
        std::printf(
            "[couette] %s: %d fluid, %d solid, t = %.2f viscous times: |u - u_exact| / U_wall "
            "rms %.4f, max %.4f (%.4f without the two rings at each wall), mean radial "
            "|u_r| / U max %.4f, removed %d\n",
            extrapolated ? "extrapolated wall velocity" : "rigid wall velocity",
            solver.fluid().count, solver.solid().count, solver.time() / viscous_time, l2, worst,
            worst_inner, worst_radial, solver.removed_total() );
        // Measured (double and float): rigid: rms 0.048, max 0.088 at the turning wall, where
        // the fluid lags (the wall particles inside the cylinder move slower than its
        // surface); extrapolated: rms 0.025, max 0.039; at dx / 2 0.032 / 0.054 and 0.019 /
        // 0.030 (docs/SOLVER.md).
        EXPECT_LT( l2, extrapolated ? 0.035 : 0.07 );
        EXPECT_LT( worst, extrapolated ? 0.06 : 0.12 );
        rms[extrapolated] = l2;
        EXPECT_LT( worst_radial, 0.02 );
        EXPECT_EQ( solver.removed_total(), 0 );
    }
    EXPECT_LT( rms[1], 0.7 * rms[0] ); // the mirrored wall velocity enforces no-slip better
}

TYPED_TEST( MotionTest, InvalidMotionsAreRejectedByName )
{
    constexpr int Dim = TypeParam::dim;
    using S = typename TypeParam::scalar_type;
    using M = Motion<TypeParam>;
    auto config = config_for<Dim, S>( 0.01, 0.0, 1.0 );
    auto with = [&]( const M& m ) {
        auto c = config;
        c.solid_motions.push_back( m );
        return c;
    };
    expect_invalid( [&] { with( M::lifted( 2, axis<Dim, S>( 0, 1.0 ), 1.0, -0.1 ) ).validate(); },
                    "ramp" );
    expect_invalid( [&] { with( M::lifted( 2, axis<Dim, S>( 0, 1.0 ), 0.0 ) ).validate(); },
                    "distance" );
    expect_invalid( [&] { with( M::oscillating( 2, axis<Dim, S>( 0, 0.1 ), 0.0 ) ).validate(); },
                    "period" );
    const auto pivot = pfsph::Vec<Dim, S>::zero();
    const typename M::axis_type none{ { 0, 0, 0 } }, along_x{ { 1, 0, 0 } };
    expect_invalid( [&] { with( M::rotating( 2, pivot, 1.0, 0.0 ) ).validate(); }, "angle" );
    expect_invalid( [&] { with( M::rocking( 2, pivot, -0.1, 1.0 ) ).validate(); }, "angle" );
    expect_invalid( [&] { with( M::rocking( 2, pivot, 0.1, 0.0 ) ).validate(); }, "period" );
    expect_invalid( [&] { with( M::rotating( 2, pivot, 1.0, 1.0, 0.0, 0.0, none ) ).validate(); },
                    "axis" );
    if ( Dim == 2 )
        expect_invalid(
            [&] { with( M::rotating( 2, pivot, 1.0, 1.0, 0.0, 0.0, along_x ) ).validate(); },
            "axis must be along z in 2D" );
    else
        with( M::rotating( 2, pivot, 1.0, 1.0, 0.0, 0.0, along_x ) ).validate(); // fine in 3D
    expect_invalid(
        [&] {
            auto c = with( M::lifted( 2, axis<Dim, S>( 0, 1.0 ), 1.0 ) );
            c.solid_motions.push_back( M::oscillating( 2, axis<Dim, S>( 0, 0.1 ), 1.0 ) );
            c.validate();
        },
        "two solid_motions for phase 2" );
    expect_invalid(
        [&] { Solver<TypeParam> s( with( M::lifted( 0, axis<Dim, S>( 0, 1.0 ), 1.0 ) ), phases ); },
        "\"water\", a fluid" );
    expect_invalid(
        [&] { Solver<TypeParam> s( with( M::lifted( 7, axis<Dim, S>( 0, 1.0 ), 1.0 ) ), phases ); },
        "no such phase" );
}

//! A rigid body in empty space: its centre falls as semi-implicit Euler puts it (v_n = n g dt),
//! its angular momentum stays what it was (3D: an asymmetric body spinning about a tilted
//! axis, so its angular velocity wobbles) and its particles keep their distances.
TYPED_TEST( MotionTest, FreeBodyFallsAndSpinsRigidly )
{
    constexpr int Dim = TypeParam::dim;
    using S = typename TypeParam::scalar_type;
    const double dx = 0.01;
    Layout<Dim, S> layout( dx );
    int lo[3], hi[3];
    bounds<Dim>( lo, hi, 20, 26, 20, 23, 40, 42 ); // 6 x (3 x) 2 particles
    layout.solid( lo, hi, 2 );
    auto config = config_for<Dim, S>( dx, 0.0, 1.0 );
    config.dt_max = config.dt_min = S( 1e-3 );
    pfsph::FloatingBody body;
    body.phase = 2;
    body.density = 700;
    body.angular_velocity = Dim == 2 ? pfsph::Vec<3, double>{ { 0, 0, 3.0 } }
                                     : pfsph::Vec<3, double>{ { 1.0, 2.0, 3.0 } };
    config.floating_bodies.push_back( body );
    Solver<TypeParam> solver( config, phases );
    solver.set_particles( {}, {}, {}, layout.solid_x, layout.solid_phase );
    const auto& state = solver.floating_bodies()[0];
    const double mass = 700 * std::pow( dx, Dim ) * double( layout.solid_x.size() );
    EXPECT_NEAR( state.mass, mass, ( std::is_same<S, float>::value ? 1e-6 : 1e-12 ) * mass );
    const auto l0 = state.angular_momentum;
    const double y0 = state.centre[Dim - 1];
    const int steps = 200;
    for ( int n = 0; n < steps; ++n )
        ASSERT_EQ( solver.step().status, pfsph::StepReport::Status::ok );
    const double dt = 1e-3, g = double( S( -9.81 ) );
    const double dt_tol = std::is_same<S, float>::value ? 1e-7 : 1e-15; // dt in Scalar
    EXPECT_NEAR( state.velocity[Dim - 1], steps * g * dt, 2 * steps * dt_tol * std::fabs( g ) );
    EXPECT_NEAR( state.centre[Dim - 1], y0 + g * dt * dt * steps * ( steps + 1 ) / 2,
                 0.2 * steps * steps * dt * dt_tol * std::fabs( g ) );
    for ( int d = 0; d < 3; ++d )
        EXPECT_NEAR( state.angular_momentum[d], l0[d], 1e-12 * norm( l0 ) );
    // every particle at centre + R (x0 - centre0), so distances are kept
    const auto xb = pfsph_test::host_copy( solver.solid().x );
    const auto x0 = pfsph_test::host_copy( solver.solid().x0 );
    const double tol = std::is_same<S, float>::value ? 2e-6 : 1e-12;
    for ( int b = 0; b < solver.solid().count; ++b )
    {
        using Body = pfsph::FloatingBodyState;
        const auto at =
            state.centre + state.rotation * ( Body::lift( x0( b ), Dim ) - state.centre0 );
        EXPECT_LT( norm( Body::lift( xb( b ), Dim ) - at ), 5 * tol ) << b;
        EXPECT_NEAR( double( norm( xb( b ) - xb( 0 ) ) ), double( norm( x0( b ) - x0( 0 ) ) ),
                     tol );
    }
    const double turned = Dim == 2 ? state.angle() : 0.0;
    if ( Dim == 2 ) // 2D: theta = omega t
    {
        EXPECT_NEAR( turned, std::remainder( 3.0 * steps * dt, 2 * M_PI ), 1e-9 + steps * dt_tol );
    }
}

//! Two bodies meeting head-on in empty space (no gravity): the contact pushes them apart with
//! equal and opposite impulses (the reduced mass), so the total momentum, pending impulses
//! included, stays to round-off, and the collision is inelastic (0 < restitution < 1).
TYPED_TEST( MotionTest, BodiesCollideAndKeepTheirMomentum )
{
    constexpr int Dim = TypeParam::dim;
    using S = typename TypeParam::scalar_type;
    using vec3 = pfsph::Vec<3, double>;
    const double dx = 0.01;
    Layout<Dim, S> layout( dx );
    int lo[3], hi[3];
    bounds<Dim>( lo, hi, 10, 14, 10, 13, 10, 14 ); // 4 x (3 x) 4, density 600
    layout.solid( lo, hi, 1 );
    bounds<Dim>( lo, hi, 16, 18, 10, 13, 11, 13 ); // 2 x (3 x) 2, density 900: lighter
    layout.solid( lo, hi, 2 );
    auto config = config_for<Dim, S>( dx, 0.0, 0.4 );
    config.gravity = pfsph::Vec<Dim, S>::zero();
    config.dt_max = S( 2e-4 );
    pfsph::FloatingBody a, b;
    a.phase = 1;
    a.density = 600;
    a.velocity = vec3{ { 0.5, 0, 0 } };
    b.phase = 2;
    b.density = 900;
    b.velocity = vec3{ { -0.5, 0, 0 } };
    config.floating_bodies = { a, b };
    Solver<TypeParam> solver( config, phases );
    solver.set_particles( {}, {}, {}, layout.solid_x, layout.solid_phase );
    const auto& bodies = solver.floating_bodies();
    auto momentum = [&] {
        vec3 p = vec3::zero();
        for ( const auto& s : bodies )
            p += s.velocity * s.mass + ( s.force + s.contact_force ) * s.load_dt;
        return p;
    };
    const vec3 p0 = momentum();
    const double closing = bodies[0].velocity[0] - bodies[1].velocity[0];
    double most_contact = 0;
    while ( solver.time() < 0.06 )
    {
        ASSERT_EQ( solver.step().status, pfsph::StepReport::Status::ok );
        most_contact = std::max( most_contact, norm( bodies[0].contact_force ) );
    }
    const vec3 p = momentum();
    const double tol = std::is_same<S, float>::value ? 1e-5 : 1e-10;
    for ( int d = 0; d < 3; ++d )
        EXPECT_NEAR( p[d], p0[d], tol * norm( bodies[0].velocity * bodies[0].mass ) + 1e-14 ) << d;
    EXPECT_GT( most_contact, 0.0 ); // they met
    const double restitution = ( bodies[1].velocity[0] - bodies[0].velocity[0] ) / closing;
    std::printf( "[ floating ] head-on collision: restitution %.3f\n", restitution );
    EXPECT_GT( restitution, 0.0 );
    EXPECT_LT( restitution, 1.0 );
}

//! The contact tests' configuration (no fluid, steps of 1 ms): phase 2 a floating box of
//! 2000 kg/m^Dim with friction coefficient mu, started at vx along x.
template <int Dim, class S>
pfsph::PcisphConfig<Dim, S> box_on_the_floor( const double dx, const double mu, const double vx )
{
    auto config = config_for<Dim, S>( dx, -0.04, 0.34 );
    config.dt_max = config.dt_min = S( 1e-3 );
    pfsph::FloatingBody body;
    body.phase = 2;
    body.density = 2000;
    body.friction = mu;
    body.velocity[0] = vx;
    config.floating_bodies.push_back( body );
    return config;
}

//! The contact tests' particles: a floor of 3 layers from x = -3 to `end` dx (top face at 0)
//! and on it, phase 2, a box of 10 x (4 x) 6 dx from x = 5 dx.
template <int Dim, class S>
Layout<Dim, S> floor_and_box( const double dx, const int end )
{
    Layout<Dim, S> layout( dx );
    int lo[3], hi[3];
    bounds<Dim>( lo, hi, -3, end, -3, 9, -3, 0 );
    layout.solid( lo, hi, 1 );
    bounds<Dim>( lo, hi, 5, 15, 1, 5, 0, 6 );
    layout.solid( lo, hi, 2 );
    return layout;
}

//! A box pushed along a flat floor (no fluid): without friction it slides on (the floor's
//! lattice does not catch it: the contact sees the wall as a smooth surface), with Coulomb
//! friction mu it stops after v0^2 / (2 mu g) in v0 / (mu g), upright, resting on the floor.
TYPED_TEST( MotionTest, SlidingBoxStopsByCoulombFriction )
{
    constexpr int Dim = TypeParam::dim;
    using S = typename TypeParam::scalar_type;
    const double dx = 0.01, v0 = 0.5, g = 9.81;
    for ( const double mu : { 0.0, 0.3 } )
    {
        const auto layout = floor_and_box<Dim, S>( dx, 33 );
        Solver<TypeParam> solver( box_on_the_floor<Dim, S>( dx, mu, v0 ), phases );
        solver.set_particles( {}, {}, {}, layout.solid_x, layout.solid_phase );
        const auto& state = solver.floating_bodies()[0];
        const double x0 = state.centre[0];
        double stopped = -1;
        while ( solver.time() < 0.25 )
        {
            ASSERT_EQ( solver.step().status, pfsph::StepReport::Status::ok );
            if ( stopped < 0 && state.velocity[0] < 0.01 * v0 )
                stopped = solver.time();
        }
        const double distance = state.centre[0] - x0;
        const double height = state.centre[Dim - 1] / dx - 3; // 0: touching at dx
        const double tilt = std::acos( std::fmin( 1.0, state.rotation( 0, 0 ) ) );
        std::printf( "[ floating ] mu %.1f: slid %.3f dx in %.3f s (Coulomb %.3f dx, %.3f s), "
                     "speed %.4f m/s, height %+.4f dx, tilt %.2e rad\n",
                     mu, distance / dx, stopped, mu > 0 ? v0 * v0 / ( 2 * mu * g ) / dx : 0.0,
                     mu > 0 ? v0 / ( mu * g ) : 0.0, state.velocity[0], height, tilt );
        EXPECT_LT( std::fabs( height ), 0.05 ); // measured -0.005..-0.008 dx
        EXPECT_LT( tilt, 1e-3 );
        if ( mu == 0 )
        {
            EXPECT_GT( state.velocity[0], 0.98 * v0 ); // measured 0.998 v0 (2D)
            EXPECT_NEAR( distance, v0 * solver.time(), 0.02 * v0 * solver.time() );
            continue;
        }
        // measured -0.3 % and 0.0 % (2D), -0.6 % and -0.6 % (3D)
        EXPECT_NEAR( distance, v0 * v0 / ( 2 * mu * g ), 0.03 * v0 * v0 / ( 2 * mu * g ) );
        EXPECT_NEAR( stopped, v0 / ( mu * g ), 0.03 * v0 / ( mu * g ) );
        EXPECT_LT( norm( state.velocity ), 1e-3 );
    }
}

//! A box at rest in the corner of the floor and a side wall (no fluid), touching both: the two
//! walls are told apart by their normals, so their coverages do not add up to a push out of
//! the corner (with one summed coverage the frictionless box left at 0.22 m/s).
TYPED_TEST( MotionTest, BoxAtRestInACornerStaysThere )
{
    constexpr int Dim = TypeParam::dim;
    using S = typename TypeParam::scalar_type;
    const double dx = 0.01;
    for ( const double mu : { 0.0, 0.3 } )
    {
        Layout<Dim, S> layout( dx );
        int lo[3], hi[3];
        bounds<Dim>( lo, hi, -3, 33, -3, 9, -3, 0 ); // the floor, 3 layers, top face at 0
        layout.solid( lo, hi, 1 );
        bounds<Dim>( lo, hi, -3, 0, -3, 9, 0, 9 ); // the side wall, face at x = 0
        layout.solid( lo, hi, 1 );
        bounds<Dim>( lo, hi, 0, 10, 1, 5, 0, 6 ); // 10 x (4 x) 6, touching both
        layout.solid( lo, hi, 2 );
        Solver<TypeParam> solver( box_on_the_floor<Dim, S>( dx, mu, 0.0 ), phases );
        solver.set_particles( {}, {}, {}, layout.solid_x, layout.solid_phase );
        const auto& state = solver.floating_bodies()[0];
        const double x0 = state.centre[0];
        while ( solver.time() < 0.3 )
            ASSERT_EQ( solver.step().status, pfsph::StepReport::Status::ok );
        const double moved = ( state.centre[0] - x0 ) / dx;
        const double height = state.centre[Dim - 1] / dx - 3; // 0: touching at dx
        const double tilt = std::acos( std::fmin( 1.0, state.rotation( 0, 0 ) ) );
        std::printf( "[ floating ] in the corner, mu %.1f: moved %.3f dx in 0.3 s, speed %.4f m/s, "
                     "height %+.4f dx, tilt %.2e rad\n",
                     mu, moved, state.velocity[0], height, tilt );
        EXPECT_LT( std::fabs( height ), 0.05 );
        EXPECT_LT( tilt, 1e-3 );
        // measured (2D): 0.204 dx without friction (creeping at 0.013 m/s: the tank's corner
        // particle tilts the floor's push), 0.001 dx with; 6.4 and 1.3 dx with one coverage
        EXPECT_LT( std::fabs( moved ), mu > 0 ? 0.05 : 0.5 );
    }
}

//! A box at rest on the floor with gravity tilted by 20 degrees (an incline): with mu 0.5 >
//! tan 20 static friction holds it (the damping-only law let it creep at 0.016 m/s); with mu 0.2
//! it slides with Coulomb's acceleration g (sin - mu cos).
TYPED_TEST( MotionTest, BoxOnAnInclineHoldsOrSlides )
{
    constexpr int Dim = TypeParam::dim;
    using S = typename TypeParam::scalar_type;
    const double dx = 0.01, g = 9.81, tilt = 20 * M_PI / 180, duration = 0.2;
    for ( const double mu : { 0.5, 0.2 } )
    {
        const auto layout = floor_and_box<Dim, S>( dx, 63 );
        auto config = box_on_the_floor<Dim, S>( dx, mu, 0.0 );
        config.domain_hi[0] = S( 0.64 );
        config.gravity = pfsph::Vec<Dim, S>::zero();
        config.gravity[0] = S( g * std::sin( tilt ) );
        config.gravity[Dim - 1] = S( -g * std::cos( tilt ) );
        Solver<TypeParam> solver( config, phases );
        solver.set_particles( {}, {}, {}, layout.solid_x, layout.solid_phase );
        const auto& state = solver.floating_bodies()[0];
        const double x0 = state.centre[0];
        while ( solver.time() < duration )
            ASSERT_EQ( solver.step().status, pfsph::StepReport::Status::ok );
        const double moved = ( state.centre[0] - x0 ) / dx;
        const double coulomb = g * ( std::sin( tilt ) - mu * std::cos( tilt ) ) * solver.time();
        std::printf( "[ floating ] on a 20-degree incline, mu %.1f: moved %.3f dx in %.1f s, speed "
                     "%.4f m/s (Coulomb %.4f m/s)\n",
                     mu, moved, duration, state.velocity[0], coulomb > 0 ? coulomb : 0.0 );
        if ( coulomb > 0 ) // measured 0.3046 / 0.3016 m/s (2D / 3D) against 0.3023
        {
            EXPECT_NEAR( state.velocity[0], coulomb, 0.03 * coulomb );
            continue;
        }
        EXPECT_LT( std::fabs( moved ), 0.05 ); // measured (2D) 0.006 dx, stopped at 0.017 s
        EXPECT_LT( norm( state.velocity ), 1e-4 );
    }
}

//! A box pushed along a longer body that rests on the floor (no fluid): bodies meet through
//! the same smooth coverage as walls, so without friction the upper box slides on (point
//! contacts between the two lattices would lock them) and the lower body stays; with mu 0.3
//! on both the box stops against the lower body after about v0^2 / (2 mu g), while the lower
//! body, held by its own friction with the floor, barely moves.
TYPED_TEST( MotionTest, BoxSlidesOnAnotherBody )
{
    constexpr int Dim = TypeParam::dim;
    using S = typename TypeParam::scalar_type;
    const double dx = 0.01, v0 = 0.5, g = 9.81;
    const std::vector<pfsph::Phase> four = { { "water", true, 1000.0 },
                                             { "wall", false, 0.0 },
                                             { "lower", false, 0.0 },
                                             { "upper", false, 0.0 } };
    for ( const double mu : { 0.0, 0.3 } )
    {
        Layout<Dim, S> layout( dx );
        int lo[3], hi[3];
        bounds<Dim>( lo, hi, -3, 43, -3, 9, -3, 0 ); // the floor, 3 layers, top face at 0
        layout.solid( lo, hi, 1 );
        bounds<Dim>( lo, hi, 0, 40, 1, 5, 0, 6 ); // the lower body, 40 x (4 x) 6
        layout.solid( lo, hi, 2 );
        bounds<Dim>( lo, hi, 5, 15, 1, 5, 6, 12 ); // the upper box, 10 x (4 x) 6, on it
        layout.solid( lo, hi, 3 );
        auto config = config_for<Dim, S>( dx, -0.04, 0.44 );
        config.dt_max = config.dt_min = S( 1e-3 );
        for ( const int phase : { 2, 3 } )
        {
            pfsph::FloatingBody body;
            body.phase = phase;
            body.density = 2000;
            body.friction = mu;
            if ( phase == 3 )
                body.velocity[0] = v0;
            config.floating_bodies.push_back( body );
        }
        Solver<TypeParam> solver( config, four );
        solver.set_particles( {}, {}, {}, layout.solid_x, layout.solid_phase );
        const auto& lower = solver.floating_bodies()[0];
        const auto& upper = solver.floating_bodies()[1];
        const double x0 = upper.centre[0] - lower.centre[0], l0 = lower.centre[0];
        while ( solver.time() < 0.25 )
            ASSERT_EQ( solver.step().status, pfsph::StepReport::Status::ok );
        const double slid = upper.centre[0] - lower.centre[0] - x0;
        const double height = ( upper.centre[Dim - 1] - lower.centre[Dim - 1] ) / dx - 6;
        std::printf( "[ floating ] on a body, mu %.1f: slid %.3f dx (Coulomb %.3f dx), "
                     "relative speed %.4f m/s, height %+.4f dx, lower body moved %.3f dx\n",
                     mu, slid / dx, mu > 0 ? v0 * v0 / ( 2 * mu * g ) / dx : 0.0,
                     upper.velocity[0] - lower.velocity[0], height, ( lower.centre[0] - l0 ) / dx );
        EXPECT_LT( std::fabs( height ), 0.05 );
        EXPECT_LT( std::fabs( lower.centre[0] - l0 ), 0.2 * dx );
        if ( mu == 0 )
        {
            EXPECT_GT( upper.velocity[0] - lower.velocity[0], 0.97 * v0 ); // measured 0.99
            continue;
        }
        EXPECT_NEAR( slid, v0 * v0 / ( 2 * mu * g ), 0.05 * v0 * v0 / ( 2 * mu * g ) );
        EXPECT_LT( std::fabs( upper.velocity[0] - lower.velocity[0] ), 1e-3 );
    }
}

//! A body moving through a fluid blob without gravity or walls: every impulse the fluid gets
//! from the body, the body gets back (in its next step), so the total linear and angular
//! momentum, the pending impulse included, stay what they were to round-off.
TYPED_TEST( MotionTest, FluidAndBodyExchangeMomentumExactly )
{
    constexpr int Dim = TypeParam::dim;
    using S = typename TypeParam::scalar_type;
    using vec3 = pfsph::Vec<3, double>;
    const double dx = 0.01;
    const int n = Dim == 2 ? 24 : 10;
    Layout<Dim, S> layout( dx );
    int lo[3], hi[3];
    bounds<Dim>( lo, hi, 0, n, 0, n, 0, n );
    layout.fluid( lo, hi );
    bounds<Dim>( lo, hi, -8, -3, 2, n - 2, n / 2 + 2, n + 6 ); // off-centre: it turns too
    layout.solid( lo, hi, 2 );
    auto config = config_for<Dim, S>( dx, -0.3, 0.6 );
    config.gravity = pfsph::Vec<Dim, S>::zero();
    config.viscosity = S( 1e-4 );
    config.boundary_viscosity = S( 1e-4 );
    pfsph::FloatingBody body;
    body.phase = 2;
    body.density = 800;
    body.velocity = vec3{ { 1.0, 0, 0 } };
    config.floating_bodies.push_back( body );
    Solver<TypeParam> solver( config, phases );
    solver.set_particles( layout.fluid_x, layout.fluid_v, layout.fluid_phase, layout.solid_x,
                          layout.solid_phase );
    const auto& state = solver.floating_bodies()[0];
    const double m = 1000 * double( solver.rest_volume() ); // a fluid particle's mass
    auto cross = []( const vec3& a, const vec3& b ) {
        return vec3{
            { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] } };
    };
    // linear and angular momentum (about the origin) of fluid, body and pending impulse
    auto totals = [&]( vec3& p, vec3& l ) {
        p = l = vec3::zero();
        const auto x = pfsph_test::host_copy( solver.fluid().x );
        const auto v = pfsph_test::host_copy( solver.fluid().v );
        for ( int i = 0; i < solver.fluid().count; ++i )
        {
            const vec3 xi = pfsph::FloatingBodyState::lift( x( i ), Dim );
            const vec3 vi = pfsph::FloatingBodyState::lift( v( i ), Dim ) * m;
            p += vi;
            l += cross( xi, vi );
        }
        const vec3 j = ( state.force + state.contact_force ) * state.load_dt;
        p += state.velocity * state.mass + j;
        l += state.angular_momentum + cross( state.centre, state.velocity * state.mass ) +
             ( state.torque + state.contact_torque ) * state.load_dt + cross( state.centre, j );
    };
    vec3 p0, l0, p, l;
    totals( p0, l0 );
    double most_force = 0;
    while ( solver.time() < 0.08 )
    {
        ASSERT_EQ( solver.step().status, pfsph::StepReport::Status::ok );
        most_force = std::max( most_force, norm( state.force ) );
    }
    ASSERT_EQ( solver.removed_total(), 0 );
    totals( p, l );
    const double p_scale = norm( p0 );                // the body's initial momentum
    EXPECT_GT( most_force * 0.08, 0.2 * p_scale );    // the body did push the fluid
    EXPECT_GT( norm( state.angular_velocity ), 0.5 ); // and turned
    const double tol = std::is_same<S, float>::value ? 1e-4 : 1e-9;
    for ( int d = 0; d < 3; ++d )
    {
        EXPECT_NEAR( p[d], p0[d], tol * p_scale ) << "momentum " << d;
        EXPECT_NEAR( l[d], l0[d], tol * p_scale * 0.3 ) << "angular momentum " << d;
    }
}

//! A 2D tank 60 dx wide, water 30 dx deep, walls 3 layers (to 60 dx high), and a box of
//! w x h particles of `density` centred at (cx, cy) (in dx), tilted by `tilt` rad; the water
//! the box overlaps is left out.
template <class Scalar>
struct FloatingTank
{
    using vec_type = pfsph::Vec<2, Scalar>;
    std::vector<vec_type> fluid_x, fluid_v, solid_x;
    std::vector<int> fluid_phase, solid_phase;
    pfsph::PcisphConfig<2, Scalar> config;

    FloatingTank( double density, int w, int h, double cx, double cy, double tilt )
    {
        const double dx = 0.01;
        const double c = std::cos( tilt ), s = std::sin( tilt );
        auto inside = [&]( double x, double y ) {
            const double u = x - cx * dx, v = y - cy * dx;
            return std::fabs( c * u + s * v ) < 0.5 * w * dx &&
                   std::fabs( -s * u + c * v ) < 0.5 * h * dx;
        };
        for ( int i = 0; i < 60; ++i )
            for ( int j = 0; j < 30; ++j )
            {
                const double x = ( i + 0.5 ) * dx, y = ( j + 0.5 ) * dx;
                if ( inside( x, y ) )
                    continue;
                fluid_x.push_back( make_vec<2, Scalar>( x, y ) );
                fluid_v.push_back( vec_type::zero() );
                fluid_phase.push_back( 0 );
            }
        for ( int i = -3; i < 63; ++i )
            for ( int j = -3; j < 60; ++j )
                if ( i < 0 || i >= 60 || j < 0 )
                {
                    solid_x.push_back( make_vec<2, Scalar>( ( i + 0.5 ) * dx, ( j + 0.5 ) * dx ) );
                    solid_phase.push_back( 1 );
                }
        for ( int i = 0; i < w; ++i )
            for ( int j = 0; j < h; ++j )
            {
                const double u = ( i + 0.5 - 0.5 * w ) * dx, v = ( j + 0.5 - 0.5 * h ) * dx;
                solid_x.push_back(
                    make_vec<2, Scalar>( cx * dx + c * u - s * v, cy * dx + s * u + c * v ) );
                solid_phase.push_back( 2 );
            }
        config = config_for<2, Scalar>( dx, -0.03, 0.6 );
        config.domain_hi[0] = Scalar( 0.63 ); // the right wall's outer face
        config.viscosity = Scalar( 1e-5 );
        pfsph::FloatingBody body;
        body.phase = 2;
        body.density = density;
        config.floating_bodies.push_back( body );
    }
};

//! The settings of the Archimedes tests: the extrapolated wall pressure with the local
//! gradient normalisation and a 0.1 % density tolerance.
template <int Dim, class Scalar>
void use_extrapolated_walls( pfsph::PcisphConfig<Dim, Scalar>& config )
{
    config.boundary_pressure = pfsph::BoundaryPressure::extrapolated;
    config.local_gradient_normalisation = true;
    config.density_tolerance = Scalar( 1e-3 );
}

//! Runs `solver` to `until` s; returns the first body's mean centre height (the last axis) after
//! `from` s and its largest tilt (the angle between its up axis and the vertical), rad.
template <int Dim, class Scalar>
std::pair<double, double> float_and_record( pfsph::PcisphSolver<Dim, Scalar, exec>& solver,
                                            const double from, const double until )
{
    const auto& state = solver.floating_bodies()[0];
    double sum = 0, most_tilt = 0;
    int samples = 0;
    while ( solver.time() < until )
    {
        if ( solver.step().status != pfsph::StepReport::Status::ok )
        {
            ADD_FAILURE() << "step failed at t = " << solver.time();
            break;
        }
        if ( solver.time() > from )
        {
            sum += state.centre[Dim - 1];
            ++samples;
        }
        const double up = state.rotation( Dim - 1, Dim - 1 );
        most_tilt = std::max( most_tilt, std::acos( std::fmin( 1.0, up ) ) );
    }
    return { samples > 0 ? sum / samples : 0.0, most_tilt };
}

//! Boxes of 0.5 and 0.7 times the water's density, started where Archimedes puts them
//! (the water they displace left out, so the level stays at 30 dx), keep that height on
//! average and stay upright, with the extrapolated wall pressure; with Akinci's (the default)
//! they float about 0.4 dx deeper (docs/SOLVER.md, floating bodies). 2D.
TYPED_TEST( MotionTest, FloatingBoxKeepsArchimedesDraft )
{
    using S = typename TypeParam::scalar_type;
    // 2D double only (seconds each; the float and 3D builds of the same code are covered by
    // the cheaper tests above); constexpr: no unreachable 2D code in 3D
    if constexpr ( TypeParam::dim != 2 || !std::is_same<S, double>::value )
        GTEST_SKIP() << "2D double";
    else
    {
        for ( const double ratio : { 0.5, 0.7 } )
        {
            const double draft = 10 * ratio; // of a box 20 x 10 particles
            FloatingTank<S> tank( 1000 * ratio, 20, 10, 30, 30 - draft + 5, 0.0 );
            use_extrapolated_walls( tank.config );
            pfsph::PcisphSolver<2, S, exec> solver( tank.config, phases );
            solver.set_particles( tank.fluid_x, tank.fluid_v, tank.fluid_phase, tank.solid_x,
                                  tank.solid_phase );
            const auto& state = solver.floating_bodies()[0];
            const double expected = ( 30 - draft + 5 ) * 0.01;
            const auto [mean, most_tilt] = float_and_record( solver, 0.5, 1.5 );
            std::printf( "[ floating ] density ratio %.2f: mean centre - Archimedes %+.3f dx, "
                         "largest tilt %.2f deg\n",
                         ratio, ( mean - expected ) / 0.01, most_tilt * 180 / M_PI );
            EXPECT_NEAR( mean, expected, 0.3 * 0.01 ) << "ratio " << ratio;
            EXPECT_LT( most_tilt, 0.05 );
            EXPECT_NEAR( state.centre[0], 0.30, 0.02 );
            EXPECT_EQ( solver.removed_total(), 0 );
        }
    }
}

//! The 3D case: a box 10 x 10 x 6 particles of half the water's density in a tank 24 x 24 dx
//! with water 16 dx deep (the water it displaces left out), started at its Archimedes height,
//! keeps it on average and stays level, with the extrapolated wall pressure. 3D float (the
//! cheapest 3D build; 10^4 particles, 600 steps).
TYPED_TEST( MotionTest, FloatingBoxKeepsArchimedesDraft3D )
{
    using S = typename TypeParam::scalar_type;
    if constexpr ( TypeParam::dim != 3 || !std::is_same<S, float>::value )
        GTEST_SKIP() << "3D float";
    else
    {
        using V = pfsph::Vec<3, S>;
        const double dx = 0.01, ratio = 0.5;
        const int side = 24, depth = 16, w = 10, hb = 6;
        const double expected = depth - hb * ratio + 0.5 * hb; // centre height in dx
        auto at = [&]( double i, double j, double k ) {
            return make_vec<3, S>( ( i + 0.5 ) * dx, ( j + 0.5 ) * dx, ( k + 0.5 ) * dx );
        };
        auto in_box = [&]( int i, int j, int k ) {
            return std::fabs( i + 0.5 - 12 ) < 0.5 * w && std::fabs( j + 0.5 - 12 ) < 0.5 * w &&
                   std::fabs( k + 0.5 - expected ) < 0.5 * hb;
        };
        std::vector<V> fluid_x, fluid_v, solid_x;
        std::vector<int> fluid_phase, solid_phase;
        for ( int i = 0; i < side; ++i )
            for ( int j = 0; j < side; ++j )
                for ( int k = 0; k < depth; ++k )
                    if ( !in_box( i, j, k ) )
                    {
                        fluid_x.push_back( at( i, j, k ) );
                        fluid_v.push_back( V::zero() );
                        fluid_phase.push_back( 0 );
                    }
        for ( int i = -3; i < side + 3; ++i )
            for ( int j = -3; j < side + 3; ++j )
                for ( int k = -3; k < 30; ++k )
                    if ( i < 0 || i >= side || j < 0 || j >= side || k < 0 )
                    {
                        solid_x.push_back( at( i, j, k ) );
                        solid_phase.push_back( 1 );
                    }
        for ( int i = 0; i < w; ++i )
            for ( int j = 0; j < w; ++j )
                for ( int k = 0; k < hb; ++k )
                {
                    solid_x.push_back(
                        at( 12 - 0.5 * w + i, 12 - 0.5 * w + j, expected - 0.5 * hb + k ) );
                    solid_phase.push_back( 2 );
                }
        auto config = config_for<3, S>( dx, -0.03, 0.3 );
        config.domain_hi[0] = config.domain_hi[1] = S( 0.27 );
        config.viscosity = S( 1e-5 );
        use_extrapolated_walls( config );
        pfsph::FloatingBody body;
        body.phase = 2;
        body.density = 1000 * ratio;
        config.floating_bodies.push_back( body );
        pfsph::PcisphSolver<3, S, exec> solver( config, phases );
        solver.set_particles( fluid_x, fluid_v, fluid_phase, solid_x, solid_phase );
        const auto [mean, most_tilt] = float_and_record( solver, 0.3, 0.6 );
        const double offset = mean / dx - expected;
        std::printf( "[ floating ] 3D box, density ratio 0.50: mean centre - Archimedes %+.3f dx, "
                     "largest tilt %.2f deg\n",
                     offset, most_tilt * 180 / M_PI );
        EXPECT_LT( std::fabs( offset ), 0.3 );
        EXPECT_LT( most_tilt, 0.05 );
        EXPECT_EQ( solver.removed_total(), 0 );
    }
}

//! Metacentric stability: a box of half the water's density floats upright only if it is wider
//! than sqrt(3/2) of its height. Started 10 degrees off upright, a tall box (10 x 20) capsizes
//! to lie on its side and a wide one (20 x 10) rights itself. 2D.
TYPED_TEST( MotionTest, TallBoxCapsizesWideBoxRightsItself )
{
    using S = typename TypeParam::scalar_type;
    // 2D double only (seconds each; the float and 3D builds of the same code are covered by
    // the cheaper tests above); constexpr: no unreachable 2D code in 3D
    if constexpr ( TypeParam::dim != 2 || !std::is_same<S, double>::value )
        GTEST_SKIP() << "2D double";
    else
    {
        const double tilt = 10 * M_PI / 180;
        for ( const bool tall : { true, false } )
        {
            FloatingTank<S> tank( 500, tall ? 10 : 20, tall ? 20 : 10, 30, 30, tilt );
            pfsph::PcisphSolver<2, S, exec> solver( tank.config, phases );
            solver.set_particles( tank.fluid_x, tank.fluid_v, tank.fluid_phase, tank.solid_x,
                                  tank.solid_phase );
            const auto& state = solver.floating_bodies()[0];
            while ( solver.time() < 2.0 )
                ASSERT_EQ( solver.step().status, pfsph::StepReport::Status::ok );
            const double angle = ( tilt + state.angle() ) * 180 / M_PI; // from upright
            std::printf( "[ floating ] %s box after 2 s: %.1f degrees from upright\n",
                         tall ? "tall" : "wide", angle );
            if ( tall )
            {
                EXPECT_GT( std::fabs( angle ), 70 );
                EXPECT_LT( std::fabs( angle ), 110 );
            }
            else
                EXPECT_LT( std::fabs( angle ), 4 );
        }
    }
}

//! Two runs of the same floating-body scenes are bit-identical: each body particle gathers the
//! fluid's load in the fluid's cell order and a reduction sums them over the body (until
//! session 18 atomic adds, in thread order, made the runs differ: tall box 86.8 / 87.9 degrees
//! after 2 s). A tilted tall box capsizing in water (fluid loads) and a heavy one standing on
//! the floor in water (contact loads and friction as well). Needs more than one thread to be
//! able to fail (the tests run with OMP_NUM_THREADS=2). 2D double.
TYPED_TEST( MotionTest, FluidCoupledRunIsBitIdentical )
{
    using S = typename TypeParam::scalar_type;
    if constexpr ( TypeParam::dim != 2 || !std::is_same<S, double>::value )
        GTEST_SKIP() << "2D double";
    else
    {
        struct Record
        {
            std::vector<double> body;
            std::vector<pfsph::Vec<2, S>> x;
            double contact = 0; //!< the largest vertical contact force, N
        };
        const auto run = []( const double density, const double cy, const double tilt,
                             const double mu ) {
            FloatingTank<S> tank( density, 10, 20, 30, cy, tilt );
            tank.config.floating_bodies[0].friction = mu;
            pfsph::PcisphSolver<2, S, exec> solver( tank.config, phases );
            solver.set_particles( tank.fluid_x, tank.fluid_v, tank.fluid_phase, tank.solid_x,
                                  tank.solid_phase );
            const auto& state = solver.floating_bodies()[0];
            Record out;
            while ( solver.time() < 0.25 )
            {
                EXPECT_EQ( solver.step().status, pfsph::StepReport::Status::ok );
                out.contact = std::max( out.contact, std::fabs( state.contact_force[1] ) );
                for ( int d = 0; d < 3; ++d )
                    for ( const double value :
                          { state.centre[d], state.velocity[d], state.angular_velocity[d],
                            state.force[d], state.contact_force[d] } )
                        out.body.push_back( value );
            }
            const auto x = pfsph_test::host_copy( solver.fluid().x );
            for ( int i = 0; i < solver.fluid().count; ++i )
                out.x.push_back( x( i ) );
            return out;
        };
        std::printf( "[ floating ] %d threads\n", exec().concurrency() );
        for ( const bool on_floor : { false, true } )
        {
            const double density = on_floor ? 2000 : 500, cy = on_floor ? 10.0 : 30;
            const double tilt = on_floor ? 0.0 : 10 * M_PI / 180, mu = on_floor ? 0.5 : 0.0;
            const Record a = run( density, cy, tilt, mu ), b = run( density, cy, tilt, mu );
            ASSERT_EQ( a.body.size(), b.body.size() );
            ASSERT_EQ( a.x.size(), b.x.size() );
            std::size_t body_differs = 0, fluid_differs = 0;
            for ( std::size_t q = 0; q < a.body.size(); ++q )
                body_differs += a.body[q] != b.body[q] ? 1 : 0;
            for ( std::size_t i = 0; i < a.x.size(); ++i )
                fluid_differs += a.x[i][0] != b.x[i][0] || a.x[i][1] != b.x[i][1] ? 1 : 0;
            std::printf( "[ floating ] %s: %zu steps, body values differing %zu of %zu, fluid "
                         "positions %zu of %zu, largest contact force %.3g N\n",
                         on_floor ? "heavy box on the floor" : "tall box capsizing",
                         a.body.size() / 15, body_differs, a.body.size(), fluid_differs, a.x.size(),
                         a.contact );
            EXPECT_EQ( body_differs, 0u );
            EXPECT_EQ( fluid_differs, 0u );
            if ( on_floor )
            {
                EXPECT_GT( a.contact, 0.0 ); // it presses on the floor
            }
        }
    }
}

//! Contact: a square box dropped into the empty tank rests on the floor, one lattice spacing
//! above its top layer (to 0.05 dx; the spring-damper lets a resting body sink by about
//! g dt^2 N / N_contact), upright. One of twice the water's density sinks in water and lands
//! upright on the water film it squeezes (measured: 5.65-5.69 dx, below 0.2 degrees; before the
//! pressure diagonal's floor the film's pressure kicked it off the floor, turned it and in
//! about 1 run in 10 threw water out of the tank). 2D.
TYPED_TEST( MotionTest, SinkingBoxRestsOnTheFloor )
{
    using S = typename TypeParam::scalar_type;
    // 2D double only (seconds each; the float and 3D builds of the same code are covered by
    // the cheaper tests above); constexpr: no unreachable 2D code in 3D
    if constexpr ( TypeParam::dim != 2 || !std::is_same<S, double>::value )
        GTEST_SKIP() << "2D double";
    else
    {
        for ( const bool water : { true, false } )
        {
            FloatingTank<S> tank( 2000, 10, 10, 30, 20, 0.0 );
            if ( !water )
                tank.fluid_x.clear(), tank.fluid_v.clear(), tank.fluid_phase.clear();
            pfsph::PcisphSolver<2, S, exec> solver( tank.config, phases );
            solver.set_particles( tank.fluid_x, tank.fluid_v, tank.fluid_phase, tank.solid_x,
                                  tank.solid_phase );
            const auto& state = solver.floating_bodies()[0];
            while ( solver.time() < 2.5 )
                ASSERT_EQ( solver.step().status, pfsph::StepReport::Status::ok );
            // bottom row at 0.5 dx above the floor's top layer (-0.5 dx): centre at 5 dx
            std::printf(
                "[ floating ] heavy box %s: centre %.3f dx above the floor (5 at contact), "
                "speed %.2e m/s, tilt %.2f deg\n",
                water ? "in water" : "in air", state.centre[1] / 0.01, norm( state.velocity ),
                state.angle() * 180 / M_PI );
            EXPECT_EQ( solver.removed_total(), 0 );
            if ( water )
            {
                EXPECT_GT( state.centre[1], 0.048 ); // not through the floor
                EXPECT_LT( state.centre[1], 0.06 );  // down, at most a film of water beneath
                EXPECT_LT( norm( state.velocity ), 0.05 );
                EXPECT_LT( std::fabs( state.angle() ), 2 * M_PI / 180 );
                continue;
            }
            EXPECT_NEAR( state.centre[1], 0.05, 0.05 * 0.01 ); // measured 4.992 dx
            EXPECT_LT( norm( state.velocity ), 1e-3 );
            EXPECT_LT( std::fabs( state.angle() ), 1e-3 );
        }
    }
}

TYPED_TEST( MotionTest, InvalidFloatingBodiesAreRejectedByName )
{
    constexpr int Dim = TypeParam::dim;
    using S = typename TypeParam::scalar_type;
    auto with = [&]( int phase, double density ) {
        auto c = config_for<Dim, S>( 0.01, 0.0, 1.0 );
        pfsph::FloatingBody b;
        b.phase = phase;
        b.density = density;
        c.floating_bodies.push_back( b );
        return c;
    };
    expect_invalid( [&] { with( 2, -1.0 ).validate(); }, "density" );
    expect_invalid( [&] { with( 2, std::nan( "" ) ).validate(); }, "density" );
    expect_invalid( [&] { with( -1, 500.0 ).validate(); }, "phase must be >= 0" );
    expect_invalid(
        [&] {
            auto c = with( 2, 500.0 );
            c.floating_bodies[0].friction = -0.5;
            c.validate();
        },
        "friction must be a number >= 0" );
    expect_invalid(
        [&] {
            auto c = with( 2, 500.0 );
            c.floating_bodies.push_back( c.floating_bodies[0] );
            c.validate();
        },
        "two floating_bodies for phase 2" );
    expect_invalid(
        [&] {
            auto c = with( 2, 500.0 );
            c.solid_motions.push_back(
                Motion<TypeParam>::lifted( 2, axis<Dim, S>( 0, 1.0 ), 1.0 ) );
            c.validate();
        },
        "has a solid_motion and is a floating body" );
    if ( Dim == 2 )
        expect_invalid(
            [&] {
                auto c = with( 2, 500.0 );
                c.floating_bodies[0].angular_velocity[0] = 1;
                c.validate();
            },
            "angular_velocity only z" );
    expect_invalid( [&] { Solver<TypeParam> s( with( 0, 500.0 ), phases ); },
                    "\"water\", a fluid" );
    expect_invalid( [&] { Solver<TypeParam> s( with( 7, 500.0 ), phases ); }, "no such phase" );
    expect_invalid(
        [&] {
            Solver<TypeParam> s( with( 2, 500.0 ), phases );
            s.set_particles( {}, {}, {}, { pfsph::Vec<Dim, S>::zero() }, { 1 } );
        },
        "floating body phase 2 (\"gate\") has no particles" );
}

} // namespace
