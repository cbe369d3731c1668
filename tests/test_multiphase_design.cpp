//! Coefficient design for several fluids (include/pfsph/models/multiphase_design.hpp): target
//! interfacial tensions to coefficients and back (Eqs. 13-16), Eq. 17 (Neumann triangle) and
//! spreading reports, negative coefficients, the paper's Fig. 4 sets, malformed input.

#include "test_support.hpp"

#include <pfsph/models/multiphase_design.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace
{

using pfsph_test::expect_invalid;

template <int D>
struct Dimension
{
    static constexpr int dim = D;
};

template <class T>
class MultiphaseDesign : public ::testing::Test
{};
using Dimensions = ::testing::Types<Dimension<2>, Dimension<3>>;
TYPED_TEST_SUITE( MultiphaseDesign, Dimensions );

template <int Dim>
pfsph::SurfaceTensionModel model()
{
    return pfsph::SurfaceTensionModel( Dim, pfsph::ForceShape::cosine, 1e-3 );
}

//! n x n row-major from the upper triangle (a, b) -> value.
std::vector<double> symmetric( int n, const std::vector<double>& upper )
{
    std::vector<double> m( n * n, 0.0 );
    int k = 0;
    for ( int a = 0; a < n; ++a )
        for ( int b = a + 1; b < n; ++b, ++k )
            m[a * n + b] = m[b * n + a] = upper[k];
    return m;
}

// Three fluids filling the domain, targets satisfying Eq. 17: c_ab = 0 for every pair
// (Eq. 16 solved for the cohesions), the tensions come back exactly, all can meet.
TYPED_TEST( MultiphaseDesign, ThreeFluidsEquationSixteenRoundTrip )
{
    const auto m = model<TypeParam::dim>();
    const std::vector<double> rho = { 1000, 800, 1200 };
    const std::vector<double> sigma = symmetric( 3, { 0.05, 0.04, 0.03 } );
    const pfsph::MultiphaseDesign d = pfsph::design_coefficients( m, rho, sigma );
    EXPECT_TRUE( d.exact() );
    EXPECT_TRUE( d.all_meet() ) << d.report();
    for ( int a = 0; a < 3; ++a )
        for ( int b = 0; b < 3; ++b )
        {
            if ( a != b )
            {
                EXPECT_EQ( d.coefficients( a, b ), 0.0 );
                EXPECT_NEAR( d.sigma( a, b ), sigma[a * 3 + b], 1e-12 );
            }
            EXPECT_TRUE( d.can_touch( a, b ) );
        }
    // sigma_a = (s_ab + s_ac - s_bc) / 2 and c_aa = sigma_a / (lambda rho_a^2)
    EXPECT_NEAR( d.void_tension[0], 0.5 * ( 0.05 + 0.04 - 0.03 ), 1e-12 );
    EXPECT_NEAR( d.coefficients( 0, 0 ), m.cohesion_for( 0.03, 1000 ),
                 1e-9 * d.coefficients( 0, 0 ) );
    // the reverse direction agrees
    const auto back = pfsph::analyse_coefficients( m, rho, d.coefficients );
    for ( int k = 0; k < 9; ++k )
        EXPECT_NEAR( back.tension[k], d.tension[k], 1e-12 );
}

// With tensions against void the design is Eq. 13 solved pair by pair: the same numbers as
// SurfaceTensionModel::fluid_coefficients (calibration.hpp), and exact round trips.
TYPED_TEST( MultiphaseDesign, WithVoidTensionsMatchesCalibration )
{
    const auto m = model<TypeParam::dim>();
    const std::vector<double> rho = { 1000, 500 };
    const std::vector<double> voids = { 0.07, 0.03 };
    const std::vector<double> sigma = symmetric( 2, { 0.05 } );
    const auto d = pfsph::design_coefficients( m, rho, sigma, voids );
    const pfsph::CoefficientMatrix ref = m.fluid_coefficients( rho, voids, sigma );
    for ( int a = 0; a < 2; ++a )
        for ( int b = 0; b < 2; ++b )
            EXPECT_NEAR( d.coefficients( a, b ), ref( a, b ), 1e-12 * ref( 0, 0 ) );
    EXPECT_NEAR( d.sigma( 0, 1 ), 0.05, 1e-12 );
    EXPECT_NEAR( d.void_tension[1], 0.03, 1e-12 );
    EXPECT_GT( d.coefficients( 0, 1 ), 0.0 );
    EXPECT_TRUE( d.exact() );
    // sigma_0 = 0.07 > sigma_1 + sigma_01 = 0.08? no: no spreading over the free surface
    EXPECT_TRUE( d.void_spreading.empty() ) << d.report();
    // a weaker fluid 1 with a small interfacial tension spreads over fluid 0's surface
    const auto film = pfsph::design_coefficients( m, rho, symmetric( 2, { 0.02 } ), voids );
    ASSERT_EQ( film.void_spreading.size(), 1u ) << film.report();
    EXPECT_EQ( film.void_spreading[0].a, 0 );
    EXPECT_EQ( film.void_spreading[0].spreading, 1 );
    EXPECT_NEAR( film.void_spreading[0].coefficient, 0.07 - 0.03 - 0.02, 1e-12 );
}

// A target above sigma_a + sigma_b needs c_ab < 0: reported with the value it needs, c_ab
// set to 0, the tension obtained reported; the rest of the design unaffected.
TYPED_TEST( MultiphaseDesign, NegativeCoefficientReported )
{
    const auto m = model<TypeParam::dim>();
    const std::vector<double> rho = { 1000, 1000, 1000 };
    const std::vector<double> voids = { 0.03, 0.03, 0.05 };
    const auto d = pfsph::design_coefficients( m, rho, symmetric( 3, { 0.08, 0.04, 0.04 } ), voids,
                                               { "water", "oil", "honey" } );
    ASSERT_EQ( d.negative.size(), 1u ) << d.report();
    EXPECT_FALSE( d.exact() );
    const auto& n = d.negative[0];
    EXPECT_EQ( n.a, 0 );
    EXPECT_EQ( n.b, 1 );
    EXPECT_LT( n.needed, 0.0 );
    EXPECT_NEAR( n.obtained, 0.06, 1e-12 );
    EXPECT_EQ( d.coefficients( 0, 1 ), 0.0 );
    EXPECT_NEAR( d.sigma( 0, 1 ), 0.06, 1e-12 );
    EXPECT_NEAR( d.sigma( 0, 2 ), 0.04, 1e-12 );
    // the needed value is the solution of Eq. 13: it gives the target
    EXPECT_NEAR( m.lambda() *
                     ( 1e6 * ( d.coefficients( 0, 0 ) + d.coefficients( 1, 1 ) ) - 2e6 * n.needed ),
                 0.08, 1e-12 );
    const std::string r = d.report();
    EXPECT_NE( r.find( "sigma(water,oil) = 0.08 needs c" ), std::string::npos ) << r;
}

// Targets violating Eq. 17 (s_12 > s_01 + s_02): fluid 0 spreads between 1 and 2. The design
// still reproduces every tension, with no cohesion for fluid 0 and c_01, c_02 > 0 (the
// pattern of the paper's Fig. 4 c, d); the report says who spreads.
TYPED_TEST( MultiphaseDesign, NeumannViolationReportedAndStillExact )
{
    const auto m = model<TypeParam::dim>();
    const std::vector<double> rho = { 1000, 1000, 1000 };
    const std::vector<double> sigma = symmetric( 3, { 0.02, 0.03, 0.08 } );
    const auto d = pfsph::design_coefficients( m, rho, sigma, {}, { "A", "B", "C" } );
    EXPECT_TRUE( d.exact() ) << d.report();
    EXPECT_FALSE( d.all_meet() );
    ASSERT_EQ( d.spreading.size(), 1u ) << d.report();
    EXPECT_EQ( d.spreading[0].a, 1 );
    EXPECT_EQ( d.spreading[0].b, 2 );
    EXPECT_EQ( d.spreading[0].spreading, 0 );
    EXPECT_NEAR( d.spreading[0].coefficient, 0.08 - 0.02 - 0.03, 1e-12 );
    EXPECT_FALSE( d.can_touch( 1, 2 ) );
    EXPECT_TRUE( d.can_touch( 0, 1 ) );
    EXPECT_EQ( d.coefficients( 0, 0 ), 0.0 );
    EXPECT_GT( d.coefficients( 0, 1 ), 0.0 );
    EXPECT_GT( d.coefficients( 0, 2 ), 0.0 );
    EXPECT_EQ( d.coefficients( 1, 2 ), 0.0 );
    for ( int a = 0; a < 3; ++a )
        for ( int b = 0; b < 3; ++b )
        {
            if ( a != b )
            {
                EXPECT_NEAR( d.sigma( a, b ), sigma[a * 3 + b], 1e-12 );
            }
        }
    EXPECT_NE( d.report().find( "A spreads between B and C" ), std::string::npos ) << d.report();
}

// The paper's Fig. 4 coefficient sets (equal densities): (b) all three meet; the set printed
// under (c) (c12 = c23 = 6e3, c13 = 0) makes fluid 2 spread between 1 and 3; the set under
// (d) (c12 = c13 = 6e3, c23 = 0) makes fluid 1 spread between 2 and 3. (The captions' words
// for (c) and (d) describe the other set each; the paper's text matches this analysis.)
TYPED_TEST( MultiphaseDesign, PaperFigureFourTopologies )
{
    const auto m = model<TypeParam::dim>();
    const std::vector<double> rho = { 1, 1, 1 };
    auto matrix = []( double c11, double c22, double c33, double c12, double c13, double c23 ) {
        return pfsph::CoefficientMatrix( 3, { c11, c12, c13, c12, c22, c23, c13, c23, c33 } );
    };
    const auto b = pfsph::analyse_coefficients( m, rho, matrix( 6e3, 1e4, 1.2e4, 0, 2e3, 0 ) );
    EXPECT_TRUE( b.all_meet() ) << b.report();
    // c12 = c23 = 0: unbound pairs (in void, fluid 2 drifts off; measured in three_fluids_b)
    ASSERT_EQ( b.unbound.size(), 2u );
    EXPECT_EQ( b.unbound[0], std::make_pair( 0, 1 ) );
    EXPECT_EQ( b.unbound[1], std::make_pair( 1, 2 ) );
    EXPECT_NE( b.report().find( "do not attract" ), std::string::npos );
    const auto c = pfsph::analyse_coefficients( m, rho, matrix( 1e4, 8e3, 1.4e4, 6e3, 0, 6e3 ) );
    ASSERT_EQ( c.spreading.size(), 1u ) << c.report();
    EXPECT_EQ( c.spreading[0].spreading, 1 );
    EXPECT_FALSE( c.can_touch( 0, 2 ) );
    const auto d = pfsph::analyse_coefficients( m, rho, matrix( 6e3, 1.4e4, 1.4e4, 6e3, 6e3, 0 ) );
    ASSERT_EQ( d.spreading.size(), 1u ) << d.report();
    EXPECT_EQ( d.spreading[0].spreading, 0 );
    EXPECT_FALSE( d.can_touch( 1, 2 ) );
    // analysis of the fluid rows of a larger matrix (a solid phase at index 1)
    pfsph::CoefficientMatrix all( 4 );
    pfsph::embed_fluid_coefficients( all, matrix( 6e3, 1.4e4, 1.4e4, 6e3, 6e3, 0 ), { 0, 2, 3 } );
    all.set( 1, 1, 5e3 );
    const auto sub = pfsph::analyse_coefficients( m, rho, all, { 0, 2, 3 } );
    ASSERT_EQ( sub.spreading.size(), 1u );
    EXPECT_EQ( sub.spreading[0].spreading, 0 );
}

// Four fluids: exact tensions with non-negative coefficients.
TYPED_TEST( MultiphaseDesign, FourFluidsExact )
{
    const auto m = model<TypeParam::dim>();
    const std::vector<double> rho = { 1000, 900, 1100, 700 };
    const std::vector<double> sigma = symmetric( 4, { 0.03, 0.04, 0.05, 0.035, 0.045, 0.06 } );
    const auto d = pfsph::design_coefficients( m, rho, sigma );
    EXPECT_TRUE( d.exact() ) << d.report();
    for ( int a = 0; a < 4; ++a )
        for ( int b = 0; b < 4; ++b )
        {
            EXPECT_GE( d.coefficients( a, b ), 0.0 );
            if ( a != b )
            {
                EXPECT_NEAR( d.sigma( a, b ), sigma[a * 4 + b], 1e-12 );
            }
        }
}

// Malformed input: each message names what was wrong.
TYPED_TEST( MultiphaseDesign, BadInputNamed )
{
    const auto m = model<TypeParam::dim>();
    const std::vector<double> s2 = symmetric( 2, { 0.05 } );
    expect_invalid( [&] { pfsph::design_coefficients( m, {}, {} ); }, "at least one fluid" );
    expect_invalid(
        [&] {
            pfsph::design_coefficients( m, { 1000, 0 }, s2 );
        },
        "rest density of fluid 1" );
    expect_invalid(
        [&] {
            pfsph::design_coefficients( m, { 1000, -5 }, s2 );
        },
        "rest density of fluid 1" );
    expect_invalid(
        [&] {
            pfsph::design_coefficients( m, { 1000, 1000, 1000 }, s2 );
        },
        "3x3 = 9 entries" );
    expect_invalid(
        [&] {
            pfsph::design_coefficients( m, { 1000, 1000 }, { 0, 0.05, 0.04, 0 } );
        },
        "differs from sigma(1,0)" );
    expect_invalid(
        [&] {
            pfsph::design_coefficients( m, { 1000, 1000 }, { 0, -1, -1, 0 } );
        },
        "sigma(0,1) = -1" );
    expect_invalid(
        [&] {
            pfsph::design_coefficients( m, { 1000, 1000 }, s2, { 0.07 } );
        },
        "one value per fluid" );
    expect_invalid(
        [&] {
            pfsph::design_coefficients( m, { 1000, 1000 }, s2, { 0.07, 0 } );
        },
        "void_tension[1]" );
    expect_invalid(
        [&] {
            pfsph::analyse_coefficients( m, { 1, 1 }, pfsph::CoefficientMatrix( 3 ) );
        },
        "coefficient matrix is 3x3 but 2 rest densities" );
    expect_invalid(
        [&] {
            pfsph::analyse_coefficients( m, { 1, 1 }, pfsph::CoefficientMatrix( 3 ), { 0, 5 } );
        },
        "fluid_phases[1] = 5" );
    pfsph::CoefficientMatrix all( 2 );
    expect_invalid(
        [&] {
            pfsph::embed_fluid_coefficients( all, pfsph::CoefficientMatrix( 2 ), { 0, 2 } );
        },
        "fluid_phases[1] = 2" );
}

// Eq. 24 mixed coefficient and the film fraction of bubbles in air: limits, symmetry, liquid
// volume conservation, bad fractions named.
TYPED_TEST( MultiphaseDesign, FilmFractionEquationTwentyFour )
{
    const double cll = 8.0, clg = 1.0, cgg = 3.0;
    EXPECT_DOUBLE_EQ( pfsph::mixed_coefficient( 1, 1, cll, clg, cgg ), cll );
    EXPECT_DOUBLE_EQ( pfsph::mixed_coefficient( 0, 0, cll, clg, cgg ), cgg );
    EXPECT_DOUBLE_EQ( pfsph::mixed_coefficient( 1, 0, cll, clg, cgg ), clg );
    EXPECT_DOUBLE_EQ( pfsph::mixed_coefficient( 0.3, 0.7, cll, clg, cgg ),
                      pfsph::mixed_coefficient( 0.7, 0.3, cll, clg, cgg ) );
    // bilinear in (a, b): the value at the centre is the mean of the four corners
    EXPECT_NEAR( pfsph::mixed_coefficient( 0.5, 0.5, cll, clg, cgg ),
                 0.25 * ( cll + 2 * clg + cgg ), 1e-12 );
    const double v0 = 1e-4 * ( TypeParam::dim == 2 ? 1.0 : 1e-2 );
    const double liquid = 30 * v0;
    const double a = pfsph::film_fraction( liquid, 120, v0 );
    EXPECT_NEAR( a * 120 * v0, liquid, 1e-15 );
    // a larger surface (more surface particles) gives a thinner film
    EXPECT_LT( pfsph::film_fraction( liquid, 150, v0 ), a );
    const auto f = pfsph::film_coefficients( a, cll, clg, cgg );
    EXPECT_DOUBLE_EQ( f.interior_interior, cgg );
    EXPECT_NEAR( f.surface_surface,
                 a * a * cll + 2 * a * ( 1 - a ) * clg + ( 1 - a ) * ( 1 - a ) * cgg, 1e-12 );
    expect_invalid( [&] { pfsph::mixed_coefficient( 1.2, 0, cll, clg, cgg ); }, "a = 1.2" );
    expect_invalid( [&] { pfsph::mixed_coefficient( 0, -0.1, cll, clg, cgg ); }, "b = -0.1" );
    expect_invalid( [&] { pfsph::film_fraction( 200 * v0, 120, v0 ); }, "a = " );
    expect_invalid( [&] { pfsph::film_fraction( liquid, 0, v0 ); }, "no surface particle" );
}

} // namespace
