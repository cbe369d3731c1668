//! Multiphase flow in the solver (docs/MULTIPHASE.md): the two-layer hydrostatic tank at
//! density ratio 10 (Eq. 23 densities across the interface, piecewise-linear pressure, flat
//! interface). The run and its measures are those of examples/2d/two_layer.cpp
//! (examples/multiphase_common.hpp).

#include "../examples/multiphase_common.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace
{

template <int D>
struct Dimension
{
    static constexpr int dim = D;
};

template <class T>
class TwoLayerTank : public ::testing::Test
{};
using Dimensions = ::testing::Types<Dimension<2>, Dimension<3>>;
TYPED_TEST_SUITE( TwoLayerTank, Dimensions );

// Heavy fluid (1000) under light fluid (100), dx = 1 cm, walls of three layers, 0.1 %
// tolerance, dt 1 ms, settled for 1.5 s (2D) / 0.75 s (3D); the pressure is averaged over the
// last 0.25 s in layers of one spacing (probes), walls and the top two layers excluded, as in
// the single-phase tank of test_validation.cpp.
// Measured 2026-12-14 (2D, 20 wide, 20 + 20 layers): layer pressure L2 0.021, max 0.089 of the
// bottom pressure, gradient +0.061 (heavy) / +0.041 (light) of rho g (the single-phase tank
// has +0.03..+0.05: the wall term), interface height spread 0.63 dx, max |theta - 1| within h
// of the interface 0.002, while Eq. (22) on the same positions would give 0.93 (heavy) and
// 1.7 (light) there. Before the exact correction diagonal between phases (commit f08a621),
// half of the light fluid was thrown out of the tank.
// Measured 2026-12-15 (2D, the same code on 1-4 OpenMP threads; 5 of 1501 steps stop at the
// iteration cap, so the settled state depends on the order of the reductions): L2 0.017-0.034,
// max 0.076-0.121, gradient +0.048..+0.097 (heavy) / +0.028..+0.074 (light); 2 threads gave the
// largest, deterministically. 3D (1-4 threads): L2 0.031-0.032, max 0.082-0.085, gradient
// -0.064..-0.071 / +0.102..+0.108. The 2D gates hold that spread with a margin.
TYPED_TEST( TwoLayerTank, RatioTenPiecewiseLinearPressureSharpFlatInterface )
{
    constexpr int Dim = TypeParam::dim;
    mp::TwoLayerParameters par;
    par.ratio = 10;
    if ( Dim == 3 )
    {
        par.width = 6;
        par.heavy = 10;
        par.light = 12;
        par.settle = 0.75;
    }
    const mp::TwoLayerResult r = mp::run_two_layer<Dim>( par );
    mp::print_two_layer( Dim, par, r );
    ASSERT_FALSE( r.blown_up );
    ASSERT_TRUE( r.finished );
    EXPECT_EQ( r.removed, 0 );
    // Pressure: piecewise linear within the single-phase tank's gates (test_validation.cpp).
    EXPECT_LT( r.l2, Dim == 2 ? 0.05 : 0.09 );
    EXPECT_LT( r.worst, Dim == 2 ? 0.15 : 0.18 );
    EXPECT_LT( std::fabs( r.gradient_heavy ), Dim == 2 ? 0.13 : 0.15 );
    EXPECT_LT( std::fabs( r.gradient_light ), Dim == 2 ? 0.13 : 0.15 );
    // No smearing: theta near the interface as in the bulk (Eq. 23), while the mass sum of
    // Eq. 22 at the same positions is off by tens of percent (the measure can see smearing).
    EXPECT_LT( r.theta_max_dev, 0.02 );
    EXPECT_NEAR( r.theta_near_heavy, r.theta_bulk_heavy, 0.01 );
    EXPECT_NEAR( r.theta_near_light, r.theta_bulk_light, 0.01 );
    EXPECT_GT( r.eq22_near_light, 1.3 );
    EXPECT_LT( r.eq22_near_heavy, 0.97 );
    // Flat interface: height over the interior columns within 1.5 dx (max - min).
    EXPECT_LT( r.interface_spread, 1.5 );
    EXPECT_LT( r.max_speed, 0.1 );
}

} // namespace

namespace
{

//! Final contact lengths (in dx) of a three-fluid scene run to `end`.
template <int Dim>
mp::ContactSample three_fluids_end( const std::string& scene, double end )
{
    bool blown = false;
    const auto samples = mp::run_three_fluids<Dim>(
        std::string( PFSPH_SOURCE_DIR ) + "/scenes/" + scene, end, end / 4, false, &blown );
    EXPECT_FALSE( blown ) << scene;
    const mp::ContactSample& first = samples.front();
    const mp::ContactSample& last = samples.back();
    std::printf( "[three fluids %s] t %.3f: contact lengths L12 %.1f L13 %.1f L23 %.1f dx (start "
                 "%.1f %.1f %.1f), max|v| %.4f m/s\n",
                 scene.c_str(), last.time, last.l01, last.l02, last.l12, first.l01, first.l02,
                 first.l12, last.max_speed );
    // every pair starts in contact (the block's three interfaces, about 12 dx each)
    EXPECT_GT( first.l01, 10 );
    EXPECT_GT( first.l02, 10 );
    EXPECT_GT( first.l12, 10 );
    return last;
}

// The three topologies of the paper's Fig. 4, 2D scenes (576 particles, 0.02 s = 3 capillary
// times of the block), detected by the contact length between each pair. Measured 2026-12-14
// (examples/2d/three_fluids, 0.06 s): (b) in a closed box L12 13.5, L13 15.0, L23 9.0 dx; the
// set printed under (c): L13 = 0 from t = 0.005 s on, fluid two between one and three; the set
// under (d): L23 = 0 from t = 0.005 s, fluid one between two and three. Only the 2D scenes
// exist (a 3D block of this size takes minutes).
template <int Dim>
void three_fluid_topologies()
{
    const double end = 0.02;
    const mp::ContactSample b = three_fluids_end<Dim>( "three_fluids_b_box.json", end );
    EXPECT_GT( b.l01, 4 );
    EXPECT_GT( b.l02, 4 );
    EXPECT_GT( b.l12, 4 );
    const mp::ContactSample c = three_fluids_end<Dim>( "three_fluids_c.json", end );
    EXPECT_GT( c.l01, 8 );
    EXPECT_GT( c.l12, 8 );
    EXPECT_LT( c.l02, 1 );
    const mp::ContactSample d = three_fluids_end<Dim>( "three_fluids_d.json", end );
    EXPECT_GT( d.l01, 8 );
    EXPECT_GT( d.l02, 8 );
    EXPECT_LT( d.l12, 1 );
}

TEST( ThreeFluids2D, FigureFourTopologiesByContactLength )
{
    three_fluid_topologies<2>();
}

// The contact-length measure itself: two lattice half-blocks of m x m (x m) meet along a face
// of m dx (m^2 dx^2): the measure gives exactly m (m^2); a gap of 2 dx gives 0.
template <int Dim>
void contact_length_of_lattice_interface()
{
    const int m = 8;
    std::vector<double> x;
    std::vector<int> ph;
    const int nz = Dim == 3 ? m : 1;
    for ( double gap : { 0.0, 2.0 } )
    {
        x.clear();
        ph.clear();
        for ( int c = 0; c < nz; ++c )
            for ( int b = 0; b < m; ++b )
                for ( int a = 0; a < 2 * m; ++a )
                {
                    const double xa = a + ( a >= m ? gap : 0.0 );
                    const double p[3] = { xa * 0.01, b * 0.01, c * 0.01 };
                    for ( int d = 0; d < Dim; ++d )
                        x.push_back( p[d] );
                    ph.push_back( a < m ? 0 : 1 );
                }
        const auto L = pfsph::io::contact_lengths( Dim, ph.size(), x.data(), ph.data(), 2, 0.01 );
        const double expected = gap > 0 ? 0.0 : std::pow( m * 0.01, Dim - 1 );
        EXPECT_NEAR( L[1], expected, 1e-12 );
        EXPECT_EQ( L[1], L[2] );
        EXPECT_EQ( L[0], 0.0 );
    }
}

TEST( ContactLength, LatticeInterface )
{
    contact_length_of_lattice_interface<2>();
    contact_length_of_lattice_interface<3>();
}

} // namespace

namespace
{

// Rising bubble at density ratio 10 (scenes/bubble_single_2d.json: the geometry of Hysing et
// al. 2009 test case 1, R = 10 dx, 3331 particles), first 0.5 s. Measured 2026-12-14 with
// examples/2d/bubble_rise over 3 s: centre 0.500 -> 0.742, rise velocity up to 0.153 (t 0.2)
// and 0.05-0.10 later, circularity 0.987-0.998, contour area within 4 % of the gas volume,
// one cluster throughout. The gates hold that behaviour: the bubble rises (by more than 1 dx
// in 0.5 s), stays one round cluster and keeps its volume.
template <int Dim>
void bubble_rises()
{
    bool blown = false;
    const auto m =
        mp::run_bubbles<Dim>( std::string( PFSPH_SOURCE_DIR ) + "/scenes/bubble_single_2d.json",
                              0.5, 0.1, false, &blown );
    ASSERT_FALSE( blown );
    const auto& first = m.front();
    const auto& last = m.back();
    double vmax = 0;
    for ( const auto& s : m )
    {
        vmax = std::max( vmax, s.rise_velocity );
        EXPECT_EQ( s.clusters, 1 ) << "t " << s.time;
        EXPECT_NEAR( s.area, s.gas_area, 0.06 * s.gas_area ) << "t " << s.time;
        EXPECT_GT( s.circularity, 0.95 ) << "t " << s.time;
    }
    std::printf( "[bubble %dD] t %.2f: centre y %.4f -> %.4f, max rise velocity %.4f, "
                 "circularity %.4f, contour area / gas %.4f\n",
                 Dim, last.time, first.centre[Dim - 1], last.centre[Dim - 1], vmax,
                 last.circularity, last.area / last.gas_area );
    EXPECT_GT( last.centre[Dim - 1] - first.centre[Dim - 1], 0.025 );
    EXPECT_GT( vmax, 0.05 );
    EXPECT_NEAR( last.centre[0], 0.5, 0.01 );
}

TEST( Bubble2D, RisesRoundAtDensityRatioTen )
{
    bubble_rises<2>();
}

} // namespace

namespace
{

// Bubble in air with a uniform film (Eq. 24, examples/2d/bubble_film.cpp) against the same
// ellipse as a droplet, 0.02 s (R = 10 dx). Measured 2026-12-14 with the example (R = 12 dx,
// 0.04 s): the droplet is arrested at aspect 1.20, the film bubble relaxes to 1.09; the film's
// liquid volume a N_s V0 is conserved to round-off while N_s changes.
template <int Dim>
void film_bubble_softer_than_droplet()
{
    static_assert( Dim == 2, "the film bubble program is 2D" );
    const auto drop = mp::film::run_film_bubble( false, 1.0, 1.0, 1.0, 0.02, 10 );
    const auto bub = mp::film::run_film_bubble( true, 0.5, 0.2, 0.2, 0.02, 10 );
    ASSERT_FALSE( drop.blown_up );
    ASSERT_FALSE( bub.blown_up );
    const double fmin = *std::min_element( bub.film.begin(), bub.film.end() );
    const double fmax = *std::max_element( bub.film.begin(), bub.film.end() );
    std::printf(
        "[film bubble] t 0.02: aspect droplet %.4f, bubble %.4f; film fraction %.3f..%.3f, "
        "surface particles %d..%d, liquid volume error %.1e\n",
        drop.aspect.back(), bub.aspect.back(), fmin, fmax, bub.surface_min, bub.surface_max,
        bub.volume_error );
    EXPECT_LT( bub.volume_error, 1e-12 );
    EXPECT_LT( bub.surface_min, bub.surface_max ); // the surface changed, and a with it
    EXPECT_LT( fmin, fmax );
    EXPECT_LT( bub.aspect.back(), drop.aspect.back() - 0.02 );
    EXPECT_LT( bub.aspect.back(), 1.3 );
}

TEST( FilmBubble2D, SofterThanDropletLiquidConserved )
{
    film_bubble_softer_than_droplet<2>();
}

} // namespace
