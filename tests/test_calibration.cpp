//! Tests of models/calibration.hpp (host only, milliseconds): the mean-field lambda by
//! quadrature against closed forms of the moment integrals (cosine and Akinci, 2D and 3D),
//! the H^(Dim+2) scaling, the measured table, the design functions both ways (sigma -> c ->
//! sigma, sigma_ab -> c_ab -> sigma_ab, theta -> c_wa -> theta, with and without a second
//! fluid), the consistent Eq. (18) reducing to Eq. (21), and clear errors for bad inputs.

#include "test_support.hpp"

#include <pfsph/models/calibration.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace
{

using pfsph_test::expect_invalid;

constexpr double kPi = 3.141592653589793238462643383279502884;

//! int_0^1 q^n cos(a q) dq by repeated integration by parts (closed form).
double cosine_moment( int n, double a )
{
    // I_n = sin(a)/a + (n/a^2) cos(a) - n (n-1) / a^2 I_{n-2}, I_0 = sin(a)/a, I_1 = sin/a + (cos -
    // 1)/a^2
    if ( n == 0 )
        return std::sin( a ) / a;
    if ( n == 1 )
        return std::sin( a ) / a + ( std::cos( a ) - 1.0 ) / ( a * a );
    return std::sin( a ) / a + n * std::cos( a ) / ( a * a ) -
           n * ( n - 1 ) / ( a * a ) * cosine_moment( n - 2, a );
}

//! int_lo^hi q^n (1 - q)^3 q^3 dq exactly (binomial expansion).
double akinci_piece( int n, double lo, double hi )
{
    const double coeff[4] = { 1, -3, 3, -1 }; // (1 - q)^3
    double s = 0;
    for ( int k = 0; k < 4; ++k )
    {
        const int p = n + 3 + k + 1;
        s += coeff[k] * ( std::pow( hi, p ) - std::pow( lo, p ) ) / p;
    }
    return s;
}

//! int_0^1 q^n f_akinci(q) dq: f = 1 - 128 q^3 (1-q)^3 on [0, 1/2], -64 q^3 (1-q)^3 on [1/2, 1].
double akinci_moment( int n )
{
    return std::pow( 0.5, n + 1 ) / ( n + 1 ) - 128.0 * akinci_piece( n, 0.0, 0.5 ) -
           64.0 * akinci_piece( n, 0.5, 1.0 );
}

double closed_form_lambda_unit( int dim, pfsph::ForceShape shape )
{
    const double m = shape == pfsph::ForceShape::cosine ? cosine_moment( dim + 1, 1.5 * kPi )
                                                        : akinci_moment( dim + 1 );
    return dim == 2 ? -m / 3.0 : -kPi * m / 8.0;
}

} // namespace

TEST( Calibration, MeanFieldQuadratureMatchesClosedForms )
{
    for ( int dim : { 2, 3 } )
        for ( auto shape : { pfsph::ForceShape::cosine, pfsph::ForceShape::akinci } )
        {
            const double exact = closed_form_lambda_unit( dim, shape );
            EXPECT_NEAR( pfsph::mean_field_lambda_unit( dim, shape ), exact, 1e-12 )
                << dim << "D " << pfsph::to_string( shape );
            EXPECT_GT( exact, 0.0 ); // both shapes are net cohesive
        }
    // VALIDATION.md item 3 (derived): 0.047568 H^4 (2D), 0.042357 H^5 (3D) for the cosine
    EXPECT_NEAR( pfsph::mean_field_lambda_unit( 2, pfsph::ForceShape::cosine ), 0.047568, 1e-6 );
    EXPECT_NEAR( pfsph::mean_field_lambda_unit( 3, pfsph::ForceShape::cosine ), 0.042357, 1e-6 );
    // the values the header documents
    EXPECT_NEAR( pfsph::mean_field_lambda_unit( 2, pfsph::ForceShape::akinci ), 0.0245536, 1e-7 );
    EXPECT_NEAR( pfsph::mean_field_lambda_unit( 3, pfsph::ForceShape::akinci ), 0.0187425, 1e-7 );
}

//! Any functor works: a linear shape f = 1 - 2q has closed-form moments.
struct LinearShape
{
    static double shape( double r, double H ) { return r < H ? 1.0 - 2.0 * r / H : 0.0; }
};

TEST( Calibration, QuadratureForAnyShape )
{
    // int_0^1 q^3 (1 - 2q) = 1/4 - 2/5 = -3/20; int q^4 (1 - 2q) = 1/5 - 1/3 = -2/15
    EXPECT_NEAR( pfsph::mean_field_lambda_unit<LinearShape>( 2 ), 3.0 / 20.0 / 3.0, 1e-13 );
    EXPECT_NEAR( pfsph::mean_field_lambda_unit<LinearShape>( 3 ), kPi / 8.0 * 2.0 / 15.0, 1e-13 );
}

TEST( Calibration, LambdaScalesWithHToTheDimPlusTwo )
{
    for ( int dim : { 2, 3 } )
    {
        const double a = pfsph::mean_field_lambda( dim, pfsph::ForceShape::cosine, 1e-3 );
        const double b = pfsph::mean_field_lambda( dim, pfsph::ForceShape::cosine, 2e-3 );
        EXPECT_NEAR( b / a, std::pow( 2.0, dim + 2 ), 1e-9 );
        // the model's H = k h = k * 2 dx
        const pfsph::SurfaceTensionModel m( dim, pfsph::ForceShape::cosine, 1e-4, 0.0, 2.0, true );
        EXPECT_NEAR( m.interaction_radius(), std::pow( 80.0 / 30.0, 1.0 / dim ) * 2e-4, 1e-15 );
        EXPECT_NEAR(
            m.lambda(),
            pfsph::mean_field_lambda( dim, pfsph::ForceShape::cosine, m.interaction_radius() ),
            1e-12 * m.lambda() );
        EXPECT_EQ( m.source(), pfsph::LambdaSource::mean_field );
    }
}

TEST( Calibration, MeasuredTableIsConsistent )
{
    int defaults = 0;
    for ( const auto& e : pfsph::measured_lambda_table )
    {
        const double mf = pfsph::mean_field_lambda_unit( e.dim, e.shape );
        EXPECT_NEAR( e.lambda_unit, e.ratio * mf, 2e-6 )
            << e.dim << "D " << pfsph::to_string( e.shape ) << " " << pfsph::to_string( e.kernel );
        EXPECT_GT( e.ratio, 0.1 );
        EXPECT_LT( e.ratio, 3.0 );
        EXPECT_GE( e.spread, 0.0 );
        EXPECT_LE( e.r_over_H_min, e.r_over_H_max );
        EXPECT_GT( e.k, 1.0 );
        EXPECT_GT( e.h_over_dx, 1.0 );
        // a model with the entry's kernel, k and h/dx uses it
        const pfsph::SurfaceTensionModel m( e.dim, e.shape, 1e-3, e.k, e.h_over_dx, false,
                                            e.kernel );
        EXPECT_EQ( m.source(), pfsph::LambdaSource::measured );
        EXPECT_NEAR( m.ratio(), e.ratio, 1e-15 );
        EXPECT_EQ( pfsph::find_measured_lambda( e.dim, e.shape, e.k, e.h_over_dx, e.kernel ), &e );
        if ( !pfsph::is_default_entry( e ) )
            continue;
        ++defaults;
        // the default model (default k, h = 2 dx, cubic spline) uses the default entry
        const pfsph::SurfaceTensionModel d( e.dim, e.shape, 1e-3 );
        EXPECT_EQ( d.source(), pfsph::LambdaSource::measured );
        EXPECT_NEAR( d.ratio(), e.ratio, 1e-15 );
        EXPECT_NEAR( pfsph::measured_ratio( e.dim, e.shape ), e.ratio, 1e-15 );
        // another k falls back to the mean field times the same ratio
        const pfsph::SurfaceTensionModel other( e.dim, e.shape, 1e-3, 1.5 );
        EXPECT_EQ( other.source(), pfsph::LambdaSource::mean_field_ratio );
        EXPECT_NEAR( other.lambda(), e.ratio * other.mean_field(), 1e-12 * other.lambda() );
        // so does another kernel at the default k and h (no entry measured for it)
        const pfsph::SurfaceTensionModel w( e.dim, e.shape, 1e-3, 0.0, 2.0, false,
                                            pfsph::KernelShape::wendland_c2 );
        EXPECT_EQ( w.source(), pfsph::LambdaSource::mean_field_ratio );
        EXPECT_NEAR( w.ratio(), e.ratio, 1e-15 );
    }
    // one default entry per dimension and force shape
    EXPECT_EQ( defaults, 4 );
}

TEST( Calibration, SoftestSettingHasASlopeFittedEntry )
{
    // Akinci, Wendland C2, h = 3 dx, k = 2 (docs/PAIRWISE_FORCE.md 6g): found only with that
    // kernel, and marked as a slope fit; the cubic spline at the same k and h/dx falls back
    const auto* e = pfsph::find_measured_lambda( 2, pfsph::ForceShape::akinci, 2.0, 3.0,
                                                 pfsph::KernelShape::wendland_c2 );
    ASSERT_NE( e, nullptr );
    EXPECT_EQ( e->fit, pfsph::LambdaFit::slope );
    const pfsph::SurfaceTensionModel m( 2, pfsph::ForceShape::akinci, 1e-4, 2.0, 3.0, false,
                                        pfsph::KernelShape::wendland_c2 );
    EXPECT_EQ( m.source(), pfsph::LambdaSource::measured );
    EXPECT_DOUBLE_EQ( m.ratio(), e->ratio );
    EXPECT_EQ( pfsph::find_measured_lambda( 2, pfsph::ForceShape::akinci, 2.0, 3.0 ), nullptr );
    EXPECT_EQ( pfsph::find_measured_lambda( 3, pfsph::ForceShape::akinci, 2.0, 3.0,
                                            pfsph::KernelShape::wendland_c2 ),
               nullptr );
    // the entries of the default settings are per-drop means
    for ( const pfsph::MeasuredLambda& d : pfsph::measured_lambda_table )
    {
        if ( pfsph::is_default_entry( d ) )
        {
            EXPECT_EQ( d.fit, pfsph::LambdaFit::drop_mean );
        }
    }
}

TEST( Calibration, GivenRatioReplacesTheTable )
{
    const pfsph::SurfaceTensionModel m( 2, pfsph::ForceShape::akinci, 1e-4, 2.0, 3.0, false,
                                        pfsph::KernelShape::wendland_c2 );
    const pfsph::SurfaceTensionModel g = m.with_ratio( 1.087 );
    EXPECT_EQ( g.source(), pfsph::LambdaSource::given );
    EXPECT_DOUBLE_EQ( g.ratio(), 1.087 );
    EXPECT_DOUBLE_EQ( g.lambda(), 1.087 * m.mean_field() );
    EXPECT_DOUBLE_EQ( g.mean_field(), m.mean_field() );
    EXPECT_DOUBLE_EQ( g.interaction_radius(), m.interaction_radius() );
    // c scales as 1 / ratio, and the round trip holds
    EXPECT_NEAR( g.cohesion_for( 0.07, 1000.0 ) * 1.087, m.cohesion_for( 0.07, 1000.0 ) * m.ratio(),
                 1e-12 * m.cohesion_for( 0.07, 1e3 ) );
    EXPECT_NEAR( g.surface_tension( g.cohesion_for( 0.07, 1000.0 ), 1000.0 ), 0.07, 1e-15 );
    // the original is unchanged
    EXPECT_NE( m.source(), pfsph::LambdaSource::given );
    for ( double bad : { 0.0, -1.0, std::nan( "" ), HUGE_VAL } )
        expect_invalid( [&] { (void)m.with_ratio( bad ); }, "lambda ratio" );
}

TEST( Calibration, SurfaceTensionRoundTrip )
{
    for ( int dim : { 2, 3 } )
        for ( auto shape : { pfsph::ForceShape::cosine, pfsph::ForceShape::akinci } )
            for ( double k : { 0.0, 1.0001, 1.2, 2.0 } )
                for ( double sigma : { 1e-3, 0.0728, 5.0 } )
                {
                    const double dx = 2.5e-3, rho = 997.0;
                    const double c =
                        pfsph::coefficients_for_surface_tension( sigma, rho, dx, dim, shape, k );
                    EXPECT_GT( c, 0.0 );
                    EXPECT_NEAR( pfsph::surface_tension_for( c, rho, dx, dim, shape, k ), sigma,
                                 1e-12 * sigma );
                    // sigma = lambda rho^2 c: linear in c, independent of V0
                    EXPECT_NEAR( pfsph::surface_tension_for( 2 * c, rho, dx, dim, shape, k ),
                                 2 * sigma, 1e-12 * sigma );
                }
    // c scales as 1 / (rho^2 H^(Dim+2))
    const double c1 =
        pfsph::coefficients_for_surface_tension( 0.07, 1000, 1e-3, 3, pfsph::ForceShape::cosine );
    const double c2 =
        pfsph::coefficients_for_surface_tension( 0.07, 2000, 2e-3, 3, pfsph::ForceShape::cosine );
    EXPECT_NEAR( c1 / c2, 4.0 * 32.0, 1e-9 );
}

TEST( Calibration, InterfacialRoundTripAndMatrix )
{
    const pfsph::SurfaceTensionModel m( 2, pfsph::ForceShape::cosine, 1e-3 );
    const double rho_a = 1000, rho_b = 800;
    const double c_aa = m.cohesion_for( 0.07, rho_a ), c_bb = m.cohesion_for( 0.03, rho_b );
    EXPECT_NEAR( m.surface_tension( c_aa, rho_a ), 0.07, 1e-14 );
    for ( double s_ab : { 0.001, 0.05, 0.0999999 } )
    {
        const double c_ab = m.interfacial_coefficient( s_ab, c_aa, rho_a, c_bb, rho_b );
        EXPECT_GE( c_ab, 0.0 );
        EXPECT_NEAR( m.interfacial_tension( c_aa, rho_a, c_bb, rho_b, c_ab ), s_ab, 1e-12 );
    }
    // c_ab = 0 gives Eq. (16): sigma_ab = sigma_a + sigma_b
    EXPECT_NEAR( m.interfacial_tension( c_aa, rho_a, c_bb, rho_b, 0.0 ), 0.1, 1e-12 );
    expect_invalid( [&] { m.interfacial_coefficient( 0.11, c_aa, rho_a, c_bb, rho_b ); },
                    "c_ab < 0" );
    const pfsph::CoefficientMatrix c =
        m.fluid_coefficients( { rho_a, rho_b }, { 0.07, 0.03 }, { 0, 0.04, 0.04, 0 } );
    EXPECT_NEAR( c( 0, 0 ), c_aa, 1e-9 * c_aa );
    EXPECT_EQ( c( 0, 1 ), c( 1, 0 ) );
    EXPECT_NEAR( m.interfacial_tension( c( 0, 0 ), rho_a, c( 1, 1 ), rho_b, c( 0, 1 ) ), 0.04,
                 1e-12 );
}

TEST( Calibration, ContactAngleRoundTrip )
{
    const double c_aa = 3.7e7;
    for ( double theta = 5; theta < 180; theta += 5 )
    {
        const double c_wa = pfsph::adhesion_for_contact_angle( theta, c_aa );
        EXPECT_NEAR( c_wa, c_aa * 0.5 * ( 1 + std::cos( theta * kPi / 180 ) ), 1e-9 * c_aa );
        EXPECT_NEAR( pfsph::contact_angle_degrees( c_aa, c_wa ), theta, 1e-9 ) << theta;
    }
    EXPECT_NEAR( pfsph::adhesion_for_contact_angle( 90, c_aa ), 0.5 * c_aa, 1e-6 );
    // Eq. (21) limits: c_wa = c_aa wets completely, c_wa = 0 dries completely
    EXPECT_NEAR( pfsph::contact_angle_degrees( c_aa, c_aa ), 0.0, 1e-9 );
    EXPECT_NEAR( pfsph::contact_angle_degrees( c_aa, 0.0 ), 180.0, 1e-9 );
    EXPECT_GT( pfsph::contact_angle_cosine( { c_aa, 1.0, 2 * c_aa } ), 1.0 ); // not clamped

    // with a second fluid b: the consistent Eq. (18) round-trips, and reduces to Eq. (21)
    pfsph::ContactAngleSetup s;
    s.c_aa = 2e7;
    s.rho_a = 1000;
    s.c_bb = 1e7;
    s.rho_b = 900;
    s.c_ab = 2e6;
    s.c_wb = 3e6;
    for ( double theta : { 20.0, 75.0, 130.0 } )
    {
        s.c_wa = pfsph::adhesion_for_contact_angle( theta, s );
        EXPECT_NEAR( pfsph::contact_angle_degrees( s ), theta, 1e-9 );
    }
    // b void (all its coefficients 0) is Eq. (21)
    pfsph::ContactAngleSetup v;
    v.c_aa = 2e7;
    v.c_wa = 1.3e7;
    v.rho_a = 1234;
    EXPECT_NEAR( pfsph::contact_angle_cosine( v ), 2 * 1.3 / 2 - 1, 1e-12 );
    // swapping a and b turns theta into 180 - theta (the printed Eq. 18 would not)
    pfsph::ContactAngleSetup ab = s, ba;
    ab.c_wa = 7e6;
    ba.c_aa = ab.c_bb;
    ba.rho_a = ab.rho_b;
    ba.c_bb = ab.c_aa;
    ba.rho_b = ab.rho_a;
    ba.c_ab = ab.c_ab;
    ba.c_wa = ab.c_wb;
    ba.c_wb = ab.c_wa;
    EXPECT_NEAR( pfsph::contact_angle_degrees( ab ) + pfsph::contact_angle_degrees( ba ), 180.0,
                 1e-9 );
}

TEST( Calibration, BadInputsThrow )
{
    using pfsph::ForceShape;
    const auto cos_ = ForceShape::cosine;
    expect_invalid( [&] { pfsph::coefficients_for_surface_tension( -0.07, 1000, 1e-3, 2, cos_ ); },
                    "surface tension" );
    expect_invalid( [&] { pfsph::coefficients_for_surface_tension( 0.0, 1000, 1e-3, 2, cos_ ); },
                    "surface tension" );
    expect_invalid( [&] { pfsph::coefficients_for_surface_tension( 0.07, -1, 1e-3, 2, cos_ ); },
                    "rest density" );
    expect_invalid( [&] { pfsph::coefficients_for_surface_tension( 0.07, 1000, 0.0, 2, cos_ ); },
                    "spacing" );
    expect_invalid( [&] { pfsph::coefficients_for_surface_tension( 0.07, 1000, 1e-3, 4, cos_ ); },
                    "dimension" );
    for ( double k : { 1.0, 0.5, -1.0, std::nan( "" ) } )
        expect_invalid(
            [&] { pfsph::coefficients_for_surface_tension( 0.07, 1000, 1e-3, 2, cos_, k ); },
            "k must be > 1" );
    expect_invalid(
        [&] { pfsph::coefficients_for_surface_tension( 0.07, 1000, 1e-3, 2, cos_, 1.5, 1.0 ); },
        "support_factor" );
    expect_invalid( [&] { pfsph::surface_tension_for( -1.0, 1000, 1e-3, 3, cos_ ); }, "c_aa" );
    expect_invalid( [&] { pfsph::surface_tension_for( 1.0, 1000, 1e-3, 3, cos_, 0.9 ); },
                    "k must be > 1" );
    for ( double theta : { 0.0, 180.0, -10.0, 190.0, std::nan( "" ) } )
        expect_invalid( [&] { pfsph::adhesion_for_contact_angle( theta, 1e7 ); }, "(0, 180)" );
    expect_invalid( [&] { pfsph::adhesion_for_contact_angle( 90, -1e7 ); }, "c_aa" );
    // a wall that attracts b strongly cannot give a small angle for a
    // a strongly cohesive b that the wall does not attract pushes a onto the wall: even
    // c_wa = 0 gives less than 170 degrees
    pfsph::ContactAngleSetup s;
    s.c_aa = 1e7;
    s.c_bb = 2e7;
    s.rho_b = 1;
    expect_invalid( [&] { pfsph::adhesion_for_contact_angle( 170, s ); }, "negative adhesion" );
    // fluids that mix have no contact angle
    s.c_bb = 1e7;
    s.c_ab = 1e7;
    s.c_wa = 1e6;
    expect_invalid( [&] { pfsph::contact_angle_cosine( s ); }, "mix" );
    expect_invalid( [&] { pfsph::interaction_time_step( 0.0, 1000, 1e-3, 2 ); },
                    "largest coefficient" );
    expect_invalid( [&] { pfsph::force_shape_from_id( "Cosine" ); }, "\"Cosine\"" );
    expect_invalid( [&] { pfsph::kernel_shape_from_id( "wendland" ); }, "\"wendland\"" );
}

// The measured contact-angle maps: monotone, through their own points, inverse of each other,
// closed by the mean-field ends; settings without one keep Eq. (21).
TEST( Calibration, MeasuredContactAngleMaps )
{
    for ( const pfsph::MeasuredContactAngles& e : pfsph::measured_contact_angle_table )
    {
        ASSERT_GE( e.points, 2 );
        ASSERT_LE( e.points, 12 );
        for ( int i = 0; i < e.points; ++i )
        {
            EXPECT_GT( e.ratio[i], i == 0 ? 0.0 : e.ratio[i - 1] );
            EXPECT_LT( e.theta[i], i == 0 ? 180.0 : e.theta[i - 1] );
        }
        EXPECT_LT( e.ratio[e.points - 1], 1.0 );
        EXPECT_GT( e.theta[e.points - 1], 0.0 );
        const pfsph::SurfaceTensionModel m( e.dim, e.shape, 1e-4, e.k, e.h_over_dx, false,
                                            e.kernel );
        EXPECT_EQ( m.contact_angle_source(), pfsph::ContactAngleSource::measured );
        for ( int i = 0; i < e.points; ++i )
        {
            EXPECT_NEAR( m.contact_angle_for( e.ratio[i] ), e.theta[i], 1e-9 );
            EXPECT_NEAR( m.adhesion_ratio_for( e.theta[i] ), e.ratio[i], 1e-12 );
        }
        EXPECT_NEAR( m.contact_angle_for( 0.0 ), 180.0, 1e-9 );
        EXPECT_NEAR( m.contact_angle_for( 1.0 ), 0.0, 1e-6 );
        double previous = 1.0;
        for ( double theta = 5.0; theta < 180.0; theta += 5.0 )
        {
            const double r = m.adhesion_ratio_for( theta );
            EXPECT_LT( r, previous ) << theta;
            EXPECT_NEAR( m.contact_angle_for( r ), theta, 1e-9 ) << theta;
            previous = r;
        }
    }
    // the default setting has no map: Eq. (21) both ways
    const pfsph::SurfaceTensionModel d( 2, pfsph::ForceShape::cosine, 1e-4 );
    EXPECT_EQ( d.contact_angle_source(), pfsph::ContactAngleSource::mean_field );
    for ( double theta : { 30.0, 90.0, 150.0 } )
    {
        const double r = d.adhesion_ratio_for( theta );
        EXPECT_NEAR( r, pfsph::adhesion_for_contact_angle( theta, 1.0 ), 1e-12 );
        EXPECT_NEAR( d.contact_angle_for( r ), theta, 1e-9 );
    }
    for ( double theta : { 0.0, 180.0, -1.0, std::nan( "" ) } )
        expect_invalid( [&] { (void)d.adhesion_ratio_for( theta ); }, "(0, 180)" );
    for ( double r : { -0.1, 1.1, std::nan( "" ) } )
        expect_invalid( [&] { (void)d.contact_angle_for( r ); }, "[0, 1]" );
}

TEST( Calibration, ShapeIdsRoundTrip )
{
    for ( auto s : { pfsph::ForceShape::cosine, pfsph::ForceShape::akinci } )
        EXPECT_EQ( pfsph::force_shape_from_id( pfsph::to_string( s ) ), s );
    for ( auto s : { pfsph::KernelShape::cubic_spline, pfsph::KernelShape::wendland_c2 } )
        EXPECT_EQ( pfsph::kernel_shape_from_id( pfsph::to_string( s ) ), s );
}

TEST( Calibration, InteractionTimeStep )
{
    EXPECT_EQ( pfsph::lattice_neighbours( 2, 1.5 ), 8 );  // 4 at dx, 4 at sqrt(2) dx
    EXPECT_EQ( pfsph::lattice_neighbours( 3, 1.5 ), 18 ); // 6 + 12
    const double c =
        pfsph::coefficients_for_surface_tension( 0.07, 1000, 1e-4, 2, pfsph::ForceShape::cosine );
    const double dt = pfsph::interaction_time_step( c, 1000, 1e-4, 2 );
    EXPECT_GT( dt, 0.0 );
    EXPECT_NEAR( pfsph::interaction_time_step( 4 * c, 1000, 1e-4, 2 ), dt / 2, 1e-12 * dt );
    // 0.4 safety corresponds to about 0.15 sqrt(rho dx^3 / sigma) for the cosine in 2D
    const double capillary = std::sqrt( 1000 * 1e-12 / 0.07 );
    EXPECT_GT( dt / capillary, 0.08 );
    EXPECT_LT( dt / capillary, 0.3 );
}
