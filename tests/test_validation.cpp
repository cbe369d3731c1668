// Validation of the base solver against public references (shared/VALIDATION.md, cases 1-2):
// hydrostatic tank (2D and 3D) and the Martin & Moyce dam break (2D, without and with water's
// surface tension); and of moving solids: a piston wave maker against linear wave-maker theory
// (Biesel).
#include "../examples/martin_moyce.hpp"
#include "../examples/wave_flume.hpp"

#include <pfsph/models/calibration.hpp>
#include <pfsph/pfsph.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace
{

using namespace pfsph;

//! A tank of `cells` interior cells per axis (spacing dx), open at the top, walls of three
//! particle layers on the fluid lattice; fluid fills the lowest `fill` cells of the last axis
//! (and the first `column` cells of x when column > 0: a dam-break column).
template <int Dim, class Scalar>
struct Tank
{
    using vec_type = Vec<Dim, Scalar>;
    std::vector<vec_type> fluid_x, fluid_v, solid_x;
    std::vector<int> fluid_phase, solid_phase;

    Tank( double dx, const int cells[Dim], int fill, int column )
    {
        const int layers = 3;
        int lo[Dim], hi[Dim];
        for ( int d = 0; d < Dim; ++d )
        {
            lo[d] = -layers;
            hi[d] = cells[d] + layers;
        }
        hi[Dim - 1] = cells[Dim - 1]; // open top
        int idx[3] = { 0, 0, 0 };
        const int nz = Dim == 3 ? hi[2] - lo[2] : 1;
        for ( int a = lo[0]; a < hi[0]; ++a )
            for ( int b = lo[1]; b < hi[1]; ++b )
                for ( int c = 0; c < nz; ++c )
                {
                    idx[0] = a;
                    idx[1] = b;
                    if ( Dim == 3 )
                        idx[2] = lo[2] + c;
                    vec_type x = vec_type::zero();
                    bool inside = true;
                    for ( int d = 0; d < Dim; ++d )
                    {
                        x[d] = Scalar( ( idx[d] + 0.5 ) * dx );
                        inside = inside && idx[d] >= 0 && idx[d] < cells[d];
                    }
                    if ( !inside )
                    {
                        solid_x.push_back( x );
                        solid_phase.push_back( 1 );
                    }
                    else if ( idx[Dim - 1] < fill && ( column <= 0 || idx[0] < column ) )
                    {
                        fluid_x.push_back( x );
                        fluid_v.push_back( vec_type::zero() );
                        fluid_phase.push_back( 0 );
                    }
                }
    }
};

template <int Dim, class Scalar>
PcisphConfig<Dim, Scalar> tank_config( double dx, const int cells[Dim] )
{
    PcisphConfig<Dim, Scalar> c;
    c.spacing = Scalar( dx );
    c.gravity[Dim - 1] = Scalar( -9.81 );
    c.solid_volume = SolidVolume::rest;
    // The domain spans the walls (three layers): a particle that gets past them has leaked
    // and is removed.
    for ( int d = 0; d < Dim; ++d )
    {
        c.domain_lo[d] = Scalar( -3 * dx );
        c.domain_hi[d] = Scalar( ( cells[d] + ( d < Dim - 1 ? 3 : 0 ) ) * dx );
    }
    return c;
}

const std::vector<Phase> water_and_wall = { { "water", true, 1000.0 }, { "wall", false, 0.0 } };

template <class View>
auto to_host( const View& v )
{
    return Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), v );
}

//! Free surface: mean height of the particles within half a spacing of the highest one.
template <int Dim, class Solver>
double free_surface( const Solver& solver, double dx )
{
    auto x = to_host( solver.fluid().x );
    double top = 0;
    for ( int i = 0; i < solver.fluid().count; ++i )
        top = std::max( top, double( x( i )[Dim - 1] ) );
    double sum = 0;
    int n = 0;
    for ( int i = 0; i < solver.fluid().count; ++i )
        if ( x( i )[Dim - 1] > top - 0.5 * dx )
        {
            sum += x( i )[Dim - 1];
            ++n;
        }
    return sum / n;
}

template <int D>
struct Dimension
{
    static constexpr int dim = D;
};

template <class T>
class HydrostaticTank : public ::testing::Test
{};
using Dimensions = ::testing::Types<Dimension<2>, Dimension<3>>;
TYPED_TEST_SUITE( HydrostaticTank, Dimensions );

//! Hydrostatic probes: particles binned in layers of one spacing; each layer's time-averaged
//! pressure is compared with rho0 g (surface + dx/2 - y) at the layer's time-averaged height y
//! (the height where its particles are, not the bin centre), the surface being the
//! time-averaged free_surface(). Every step of the averaging window is sampled: PCISPH
//! pressures alternate from step to step, and sampling every 10th step saw one parity only
//! (measured in 3D: layer L2 0.036 sampled every 10th step, 0.031 every step).
//! With `margin` > 0, only particles farther than margin from the side walls [0, width] count.
struct LayerProbes
{
    std::vector<double> p, y, n;
    double surface = 0;
    double margin = 0, width = 0;
    int samples = 0;
    LayerProbes( int layers, double margin_ = 0, double width_ = 0 )
        : p( layers, 0.0 ), y( layers, 0.0 ), n( layers, 0.0 ), margin( margin_ ), width( width_ )
    {}

    template <int Dim, class Solver>
    void sample( const Solver& solver, double dx )
    {
        surface += free_surface<Dim>( solver, dx );
        ++samples;
        auto x = to_host( solver.fluid().x );
        auto pr = to_host( solver.fluid().p );
        for ( int i = 0; i < solver.fluid().count; ++i )
        {
            const int layer = static_cast<int>( x( i )[Dim - 1] / dx );
            bool inside = true;
            for ( int d = 0; d < Dim - 1 && margin > 0; ++d )
                inside = inside && x( i )[d] > margin && x( i )[d] < width - margin;
            if ( inside && layer >= 0 && layer < int( p.size() ) )
            {
                p[layer] += pr( i );
                y[layer] += x( i )[Dim - 1];
                n[layer] += 1;
            }
        }
    }

    //! L2 and max of the layer error relative to rho0 g H over the layers below the top two,
    //! and the least-squares gradient of the layer pressures relative to rho0 g.
    struct Result
    {
        double l2 = 0, worst = 0, gradient = 0;
        int layers = 0;
    };
    Result compare( double rho0_g, double height, double dx, bool print ) const
    {
        Result r;
        const double top = surface / samples;
        double sy = 0, sp = 0, syy = 0, syp = 0;
        for ( int layer = 0; layer < int( p.size() ); ++layer )
        {
            if ( n[layer] < 0.5 * samples ) // less than half a particle per sample: spray
                continue;
            const double yl = y[layer] / n[layer], pl = p[layer] / n[layer];
            if ( yl > top - 2 * dx )
                continue;
            const double e = ( pl - rho0_g * ( top + dx / 2 - yl ) ) / ( rho0_g * height );
            if ( print )
                std::printf( "  layer %2d y %.4f p %9.2f error %+.4f\n", layer, yl, pl, e );
            r.l2 += e * e;
            r.worst = std::max( r.worst, std::fabs( e ) );
            ++r.layers;
            sy += yl;
            sp += pl;
            syy += yl * yl;
            syp += yl * pl;
        }
        r.l2 = std::sqrt( r.l2 / r.layers );
        const double slope = -( r.layers * syp - sy * sp ) / ( r.layers * syy - sy * sy );
        r.gradient = slope / rho0_g - 1.0;
        return r;
    }
};

// Tank at rest: pressure against rho0 g depth and density error within the tolerance, with
// the wall pressure extrapolated into the solid (Adami et al. 2012) and the per-particle
// gradient normalisation (docs/SOLVER.md). All layers count except the top two (the
// reference's free surface is dx/2 above the top particles). The density tolerance is 0.1%.
TYPED_TEST( HydrostaticTank, PressureProfileAndDensity )
{
    constexpr int Dim = TypeParam::dim;
    const double dx = 0.01;
    const int width = Dim == 2 ? 20 : 6;
    const int depth = Dim == 2 ? 40 : 14;
    int cells[Dim];
    for ( int d = 0; d < Dim; ++d )
        cells[d] = width;
    cells[Dim - 1] = depth + 10;
    Tank<Dim, double> tank( dx, cells, depth, 0 );
    auto config = tank_config<Dim, double>( dx, cells );
    config.viscosity = 1e-4;
    config.density_tolerance = 0.001;
    config.dt_max = 1e-3;
    config.boundary_pressure = BoundaryPressure::extrapolated;
    config.local_gradient_normalisation = true;
    PcisphSolver<Dim, double, Kokkos::DefaultExecutionSpace> solver( config, water_and_wall );
    solver.set_particles( tank.fluid_x, tank.fluid_v, tank.fluid_phase, tank.solid_x,
                          tank.solid_phase );

    const double settle = Dim == 2 ? 1.5 : 0.75;
    const double average_from = settle - 0.25;
    const double g = 9.81, rho0 = 1000.0;
    LayerProbes probes( depth + 10 );
    LayerProbes centre( depth + 10, 2 * dx, width * dx ); // printed: away from the side walls
    int steps = 0, unconverged = 0;
    while ( solver.time() < settle )
    {
        const StepReport r = solver.step();
        ASSERT_EQ( r.status, StepReport::Status::ok ) << "t = " << solver.time();
        ++steps;
        unconverged += r.converged ? 0 : 1;
        if ( solver.time() >= average_from )
        {
            probes.sample<Dim>( solver, dx );
            centre.sample<Dim>( solver, dx );
        }
    }
    const double top = free_surface<Dim>( solver, dx );
    auto x = to_host( solver.fluid().x );
    auto p = to_host( solver.fluid().p );
    auto rho = to_host( solver.fluid().density );
    double particle_l2 = 0, max_compression = 0, mean_error = 0;
    int below = 0;
    for ( int i = 0; i < solver.fluid().count; ++i )
    {
        const double y = x( i )[Dim - 1];
        max_compression = std::max( max_compression, double( rho( i ) ) - 1.0 );
        mean_error += std::max( double( rho( i ) ) - 1.0, 0.0 );
        if ( y < top - 2 * dx )
        {
            const double e = p( i ) - rho0 * g * ( top + dx / 2 - y );
            particle_l2 += e * e;
            ++below;
        }
    }
    mean_error /= solver.fluid().count;
    const double height = depth * dx;
    particle_l2 = std::sqrt( particle_l2 / below ) / ( rho0 * g * height );
    const auto layer = probes.compare( rho0 * g, height, dx, false );
    const auto inner = centre.compare( rho0 * g, height, dx, false );
    std::printf( "[hydrostatic %dD] %d steps (%d unconverged); layer pressure error L2 %.4f max "
                 "%.4f of rho g H over %d layers, gradient %+.4f of rho g; per-particle L2 %.4f "
                 "(one step); mean compression %.5f, max %.5f; particles > 2 dx from the side "
                 "walls only: L2 %.4f max %.4f gradient %+.4f\n",
                 Dim, steps, unconverged, layer.l2, layer.worst, layer.layers, layer.gradient,
                 particle_l2, mean_error, max_compression, inner.l2, inner.worst, inner.gradient );
    if ( layer.l2 > 0.02 )
        probes.compare( rho0 * g, height, dx, true );

    // Gates at the measured accuracy plus margin (docs/SOLVER.md has the runs): the cell sort
    // orders particles within a cell by atomics, so OpenMP runs differ in round-off and the
    // settled state varies. Measured 2026-12-14 (1 and 2 threads, five runs): 2D L2
    // 0.0033-0.0054, max 0.008-0.017, gradient -0.0033..+0.0005, away from the side walls L2
    // 0.0034-0.0082, gradient -0.0057..-0.0018; 3D L2 0.0110, max 0.0178, gradient -0.0029,
    // away from the side walls (the 2 x 2 central columns) L2 0.0297, gradient +0.0675.
    // With the Akinci boundary term and the lattice gamma (before): 2D L2 0.020-0.030, 3D
    // 0.044-0.063 (measured over the interior only, every 10th step).
    const double gate_l2 = Dim == 2 ? 0.012 : 0.02;
    const double gate_max = Dim == 2 ? 0.035 : 0.03;
    const double gate_gradient = 0.015;
    EXPECT_GT( layer.layers, depth - 4 );
    EXPECT_LT( layer.l2, gate_l2 );
    EXPECT_LT( layer.worst, gate_max );
    EXPECT_LT( std::fabs( layer.gradient ), gate_gradient );
    EXPECT_LT( inner.l2, Dim == 2 ? 0.015 : 0.04 );
    EXPECT_LT( std::fabs( inner.gradient ), Dim == 2 ? 0.015 : 0.09 );
    EXPECT_LE( mean_error, config.density_tolerance * 1.5 );
    EXPECT_LT( max_compression, 0.01 );
}

// 10^4 steps of a 2D tank at the default tolerance (1%), with the boundary and gradient
// treatment of the accuracy test above: the free surface does not drift and the velocity
// noise stays small.
TEST( HydrostaticTank2D, NoDriftOverTenThousandSteps )
{
    constexpr int Dim = 2;
    const double dx = 0.01;
    const int width = 20, depth = 40;
    const int cells[Dim] = { width, depth + 10 };
    Tank<Dim, double> tank( dx, cells, depth, 0 );
    auto config = tank_config<Dim, double>( dx, cells );
    config.viscosity = 1e-4;
    config.dt_max = 1e-3;
    config.boundary_pressure = BoundaryPressure::extrapolated;
    config.local_gradient_normalisation = true;
    PcisphSolver<Dim, double, Kokkos::DefaultExecutionSpace> solver( config, water_and_wall );
    solver.set_particles( tank.fluid_x, tank.fluid_v, tank.fluid_phase, tank.solid_x,
                          tank.solid_phase );
    double surface_settled = 0;
    for ( int step = 1; step <= 10000; ++step )
    {
        const StepReport r = solver.step();
        ASSERT_EQ( r.status, StepReport::Status::ok ) << "step " << step;
        if ( step == 2000 )
            surface_settled = free_surface<Dim>( solver, dx );
    }
    const double surface_end = free_surface<Dim>( solver, dx );
    auto v = to_host( solver.fluid().v );
    double noise = 0;
    for ( int i = 0; i < solver.fluid().count; ++i )
        noise = std::max( noise, double( norm( v( i ) ) ) );
    noise /= std::sqrt( 9.81 * depth * dx );
    std::printf( "[hydrostatic drift] surface %.5f at step 2000, %.5f at step 10000 (dx %.3f); "
                 "max|u|/sqrt(gH) %.4f\n",
                 surface_settled, surface_end, dx, noise );
    EXPECT_LT( std::fabs( surface_end - surface_settled ), 0.25 * dx );
    EXPECT_LT( noise, 0.05 );
    EXPECT_EQ( solver.removed_total(), 0 );
}

// Martin & Moyce (1952): front x/a against T = t sqrt(2 g / a), column a x 2a, T <= 3, on a
// tank 4a x 3a at a/dx = 40. The reference series is their a = 2.25 in column of water (every Z
// is a quarter-inch mark divided by 2.25 in). Returns the mean |Z / Z_MM - 1| over the 13
// points and stores the largest in `worst`. The front is the largest x of the particles below
// 0.1 a, plus dx / 2.
template <class Solver>
double martin_moyce_deviation( Solver& solver, double a, double dx, double& worst )
{
    const auto& table = martin_moyce::front_table();
    const double t_scale = std::sqrt( 2 * 9.81 / a );
    double sum = 0;
    worst = 0;
    const int points = static_cast<int>( table.size() );
    for ( int k = 0; k < points; )
    {
        const StepReport r = solver.step();
        EXPECT_EQ( r.status, StepReport::Status::ok ) << "t = " << solver.time();
        if ( r.status != StepReport::Status::ok )
            return 1.0;
        const auto [t_ref, z_ref] = table[k];
        if ( solver.time() * t_scale < t_ref )
            continue;
        auto x = to_host( solver.fluid().x );
        double front = 0;
        for ( int i = 0; i < solver.fluid().count; ++i )
            if ( x( i )[1] < 0.1 * a )
                front = std::max( front, double( x( i )[0] ) );
        const double z = ( front + dx / 2 ) / a;
        const double deviation = ( z - z_ref ) / z_ref;
        std::printf( "[dam break] T %.2f Z %.3f (Martin-Moyce %.2f) %+.3f\n",
                     solver.time() * t_scale, z, z_ref, deviation );
        sum += std::fabs( deviation );
        worst = std::max( worst, std::fabs( deviation ) );
        ++k;
    }
    EXPECT_EQ( solver.removed_total(), 0 );
    return sum / points;
}

//! The dam break's column, tank and viscous settings for a column of width a: the Reynolds
//! number sqrt(g a) a / nu = 4.3e4 of water at a = 2.25 in (nu = 1e-6 there, 4.1e-6 at
//! a = 0.146 m), in the fluid and against the walls (no-slip floor).
template <int Dim>
PcisphConfig<Dim, double> dam_break_config( double a, double dx, const int cells[Dim] )
{
    auto config = tank_config<Dim, double>( dx, cells );
    config.viscosity = 4.1e-6 * std::pow( a / 0.146, 1.5 );
    config.boundary_viscosity = config.viscosity;
    config.dt_max = 0.07 * dx;
    return config;
}

// The pure PCISPH model (no interaction force) on a column a = 0.146 m at the experiment's
// Reynolds number (the Froude number is matched by T and Z). Measured 2026-12-14
// (docs/SOLVER.md): mean 0.121, max 0.188 at a/dx = 40 (the same at a = 2.25 in with water's
// viscosity, and at a/dx = 80): the front leads the experiment, which no resolution, tolerance
// or wall friction removes; the gate holds this measured accuracy.
TEST( DamBreak2D, FrontWithoutSurfaceTensionLeads )
{
    constexpr int Dim = 2;
    const double a = 0.146;
    const int resolution = 40; // particles across the column
    const double dx = a / resolution;
    const int cells[Dim] = { 4 * resolution, 3 * resolution };
    Tank<Dim, double> tank( dx, cells, 2 * resolution, resolution );
    PcisphSolver<Dim, double, Kokkos::DefaultExecutionSpace> solver(
        dam_break_config<Dim>( a, dx, cells ), water_and_wall );
    solver.set_particles( tank.fluid_x, tank.fluid_v, tank.fluid_phase, tank.solid_x,
                          tank.solid_phase );
    double worst = 0;
    const double mean = martin_moyce_deviation( solver, a, dx, worst );
    std::printf( "[dam break] without surface tension: mean |deviation| %.4f, max %.4f\n", mean,
                 worst );
    EXPECT_LT( mean, 0.13 );
    EXPECT_LT( worst, 0.21 );
}

// The experiment itself: the a = 2.25 in column of water, with water's viscosity (1e-6 m^2/s)
// and surface tension (0.072 N/m, per unit depth in 2D) from the cosine force at the default k,
// designed by the calibration, and a floor of c_wa / c_aa = 0.5 (Eq. 21's 90 degrees; static
// drops at this setting stand at 102-108 degrees, docs/PAIRWISE_FORCE.md 7.5; Martin & Moyce
// do not report their floor's wetting). Wetting the dry floor costs sigma (1 - cos theta) per
// area, which slows the thin toe: measured 2026-12-16 (docs/SOLVER.md) mean 0.098, max 0.170
// (0.122 / 0.193 at this scale without tension; 0.094 at a/dx = 80; 0.116 with sigma / 10).
TEST( DamBreak2D, FrontAgainstMartinMoyceWithWaterSurfaceTension )
{
    constexpr int Dim = 2;
    const double a = 0.05715; // 2.25 in
    const int resolution = 40;
    const double dx = a / resolution;
    const int cells[Dim] = { 4 * resolution, 3 * resolution };
    Tank<Dim, double> tank( dx, cells, 2 * resolution, resolution );
    auto config = dam_break_config<Dim>( a, dx, cells );
    const SurfaceTensionModel tension( Dim, ForceShape::cosine, dx );
    config.interaction_radius_factor = tension.k();
    const double c_aa = tension.cohesion_for( 0.072, 1000.0 );
    CoefficientMatrix coefficients( 2 );
    coefficients.set( 0, 0, c_aa );
    coefficients.set( 0, 1, 0.5 * c_aa );
    PcisphSolver<Dim, double, Kokkos::DefaultExecutionSpace, CubicSpline, CosineForce> solver(
        config, water_and_wall, coefficients );
    solver.set_particles( tank.fluid_x, tank.fluid_v, tank.fluid_phase, tank.solid_x,
                          tank.solid_phase );
    double worst = 0;
    const double mean = martin_moyce_deviation( solver, a, dx, worst );
    std::printf( "[dam break] with water's surface tension: mean |deviation| %.4f, max %.4f\n",
                 mean, worst );
    EXPECT_LT( mean, 0.10 ); // the goal (issue 2)
    EXPECT_LT( worst, 0.18 );
}

//! The flume of both wave-maker tests: 3.5 m, the paddle ramped over 1 s, the first harmonic
//! fitted over t = 2.5-5.5 s at 0.4 and 1.2 m.
flume::Parameters biesel_flume()
{
    flume::Parameters p;
    p.length = 3.5;
    p.ramp = 1.0;
    p.end = 5.5;
    p.window_start = 2.5;
    p.window_end = 5.5;
    p.probes = { 0.4, 1.2 };
    return p;
}

// A piston wave maker (examples/wave_flume.hpp; depth 0.2 m, period 1 s, stroke 4 cm, ramped
// over 1 s; kh = 1.04, wavelength L = 1.21 m) against Biesel's transfer function H / S = 1.015:
// the first harmonic of the surface elevation over t = 2.5-5.5 s at 0.4 m (0.33 L) and 1.2 m
// (0.99 L) from the piston, at dx = 1 cm (20 layers of water) and 2 cm. Measured 2026-12-16
// (docs/SOLVER.md, moving solids), with the free-fall time-step term (dt about 1 ms at dx =
// 1 cm): 0.87 / 0.73 of theory at dx = 1 cm, 0.81 / 0.48 at 2 cm (0.85-0.89 / 0.73-0.75 when
// the stroke changes by 5e-9 of itself: the particles' motion is chaotic; at a fixed 2 ms:
// 0.88 / 0.72 and 0.82 / 0.53; 0.89 / 0.76 at 5 mm and 1 ms; on an H200 0.868 / 0.722 in
// session 14 and 0.849 / 0.726 in session 15, after a change of round-off in the pressure
// pass): the piston makes the wave's height near it within 20% (as the flap test), and the
// numerical damping along the flume shrinks with dx.
TEST( WaveMaker2D, PistonWaveHeightAgainstBiesel )
{
    flume::Parameters p = biesel_flume();
    double near[2], far[2];
    for ( int r = 0; r < 2; ++r )
    {
        p.spacing = r == 0 ? 0.01 : 0.02;
        const flume::Result result = flume::run<double>( p );
        ASSERT_FALSE( result.blown_up );
        EXPECT_EQ( result.removed, 0 );
        near[r] = result.height[0] / result.theory_height;
        far[r] = result.height[1] / result.theory_height;
        std::printf( "[wave maker] dx %.2f m: H / H_Biesel %.4f at 0.33 L, %.4f at 0.99 L; mean "
                     "level %+.4f m\n",
                     p.spacing, near[r], far[r], result.mean_level[0] );
        EXPECT_LT( std::fabs( result.mean_level[0] ), 0.5 * p.spacing );
        EXPECT_NEAR( result.theory_height / ( 2 * p.amplitude ), 1.0151, 1e-3 );
    }
    EXPECT_NEAR( near[0], 1.0, 0.2 );                       // the wave the piston makes
    EXPECT_GT( far[0], 0.6 );                               // after a wavelength at dx = 1 cm
    EXPECT_GT( far[0] / near[0], far[1] / near[1] + 0.05 ); // less damping at the finer dx
}

// The same flume with a flap hinged on the floor in the paddle's mid-plane (a rocking solid,
// angle amplitude atan(A / h), so the stroke at the still-water level is 4 cm) against
// Biesel's flap transfer function H / S = 4 (sinh kh / kh) (kh sinh kh - cosh kh + 1) /
// (sinh 2kh + 2kh) = 0.549 at dx = 1 cm. Measured 2026-12-16: 0.85 / 0.69 of theory at 0.33 /
// 0.99 L (0.88 / 0.68 with the stroke changed by 5e-9 of itself; 0.86 / 0.80 at dx = 5 mm):
// the same share next to the paddle, and the same damping along the flume, as the piston's.
TEST( WaveMaker2D, FlapWaveHeightAgainstBiesel )
{
    flume::Parameters p = biesel_flume();
    p.flap = true;
    p.spacing = 0.01;
    const flume::Result result = flume::run<double>( p );
    ASSERT_FALSE( result.blown_up );
    EXPECT_EQ( result.removed, 0 );
    const double near = result.height[0] / result.theory_height;
    const double far = result.height[1] / result.theory_height;
    std::printf( "[flap wave maker] dx %.2f m: H / H_Biesel %.4f at 0.33 L, %.4f at 0.99 L; mean "
                 "level %+.4f m\n",
                 p.spacing, near, far, result.mean_level[0] );
    EXPECT_NEAR( result.theory_height / ( 2 * p.amplitude ), 0.5486, 1e-3 );
    EXPECT_LT( std::fabs( result.mean_level[0] ), 0.5 * p.spacing );
    EXPECT_NEAR( near, 1.0, 0.2 );
    EXPECT_GT( far, 0.55 );
    EXPECT_LT( far, near );
}

} // namespace
