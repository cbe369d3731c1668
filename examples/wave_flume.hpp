#pragma once
//! \file wave_flume.hpp
//! A 2D wave flume with a piston or a flap wave maker (a solid phase oscillating along x or
//! rocking about a hinge on the floor, pfsph::SolidMotion): still water of depth h, the paddle
//! at x = 0 with stroke S = 2 A at the still-water level and period T, a wall at the far end.
//! The surface elevation at probes is compared with linear wave-maker theory (Biesel 1951;
//! Dean & Dalrymple, "Water wave mechanics for engineers and scientists", section 6.3): a
//! piston gives waves of height H = S 2 (cosh 2kh - 1) / (sinh 2kh + 2kh), a flap hinged at
//! the floor H = S 4 (sinh kh / kh) (kh sinh kh - cosh kh + 1) / (sinh 2kh + 2kh), k from the
//! dispersion relation omega^2 = g k tanh(kh). Used by examples/2d/wave_maker.cpp and
//! tests/test_validation.cpp. Not part of the library.

#include <pfsph/solvers/pcisph.hpp>

#include <Eigen/Dense>
#include <Kokkos_Core.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace flume
{

struct Parameters
{
    double depth = 0.2;      //!< h, m
    double period = 1.0;     //!< T, s
    double amplitude = 0.02; //!< A = S / 2 (at the still-water level), m
    bool flap = false;       //!< a flap hinged at the floor instead of a piston
    double ramp = 2.0;       //!< s over which the piston's amplitude grows from 0 to A
    double spacing = 0.01;   //!< dx, m
    double length = 4.0;     //!< still-water length from the piston to the far wall, m
    double nu = 1e-6;        //!< kinematic viscosity (fluid; free-slip walls), m^2/s
    double dt_max = 2e-3;    //!< s
    int min_iterations = 2;  //!< PCISPH correction iterations at least
    double end = 6.0;        //!< s
    std::vector<double> probes = { 1.5, 2.0 }; //!< x of the probes from the piston's rest, m
    double window_start = 3.0;                 //!< the fit's window starts here (s) ...
    double window_end = 6.0;                   //!< ... and end here
};

//! Wavenumber k of linear waves of angular frequency omega in depth h (Newton on
//! omega^2 = g k tanh(kh)).
inline double wavenumber( double omega, double depth, double g = 9.81 )
{
    double k = omega * omega / g; // deep water
    for ( int i = 0; i < 50; ++i )
    {
        const double t = std::tanh( k * depth );
        const double f = g * k * t - omega * omega;
        const double df = g * t + g * k * depth * ( 1 - t * t );
        const double step = f / df;
        k -= step;
        if ( std::fabs( step ) < 1e-14 * k )
            break;
    }
    return k;
}

//! Biesel's piston transfer function H / S.
inline double piston_height_ratio( double k, double depth )
{
    const double kh2 = 2 * k * depth;
    return 2 * ( std::cosh( kh2 ) - 1 ) / ( std::sinh( kh2 ) + kh2 );
}

//! Biesel's transfer function H / S of a flap hinged at the floor.
inline double flap_height_ratio( double k, double depth )
{
    const double kh = k * depth;
    return 4 * ( std::sinh( kh ) / kh ) * ( kh * std::sinh( kh ) - std::cosh( kh ) + 1 ) /
           ( std::sinh( 2 * kh ) + 2 * kh );
}

struct Result
{
    double k = 0;                   //!< wavenumber of linear theory, 1/m
    double theory_height = 0;       //!< H of Biesel's transfer function, m
    std::vector<double> height;     //!< mean crest-to-trough height per probe over the window, m
    std::vector<double> mean_level; //!< mean elevation per probe over the window, m
    int fluid = 0, steps = 0, samples = 0;
    double mean_iterations = 0;
    bool blown_up = false;
    int removed = 0;
};

//! Runs the flume; the elevation at a probe is the top of the highest fluid particle within
//! dx of its x (position + dx/2) above the still level, sampled after every step of the window.
template <class Scalar>
Result run( const Parameters& p )
{
    using Vec = pfsph::Vec<2, Scalar>;
    const double dx = p.spacing;
    const int nx = static_cast<int>( std::lround( p.length / dx ) );
    const int ny = static_cast<int>( std::lround( p.depth / dx ) );
    const int layers = 3;
    const int wall_top = static_cast<int>( std::ceil( 1.6 * p.depth / dx ) );
    // how far the paddle's back reaches behind x = 0 (a flap's top swings the most)
    const double reach = p.flap ? wall_top * dx * p.amplitude / p.depth : p.amplitude;
    const int travel = static_cast<int>( std::ceil( reach / dx ) ) + layers + 2;
    auto at = [dx]( int i, int j ) {
        return Vec{ { Scalar( ( i + 0.5 ) * dx ), Scalar( ( j + 0.5 ) * dx ) } };
    };
    std::vector<Vec> fluid, velocity, solid;
    std::vector<int> solid_phase;
    for ( int i = 0; i < nx; ++i )
        for ( int j = 0; j < ny; ++j )
            fluid.push_back( at( i, j ) );
    velocity.assign( fluid.size(), Vec{ { Scalar( 0 ), Scalar( 0 ) } } );
    // floor (under the paddle's travel too) and the far wall: phase 1; the paddle: phase 2
    for ( int i = -travel - layers; i < nx + layers; ++i )
        for ( int j = -layers; j < 0; ++j )
        {
            solid.push_back( at( i, j ) );
            solid_phase.push_back( 1 );
        }
    for ( int i = nx; i < nx + layers; ++i )
        for ( int j = 0; j < wall_top; ++j )
        {
            solid.push_back( at( i, j ) );
            solid_phase.push_back( 1 );
        }
    for ( int i = -layers; i < 0; ++i )
        for ( int j = 0; j < wall_top; ++j )
        {
            solid.push_back( at( i, j ) );
            solid_phase.push_back( 2 );
        }
    pfsph::PcisphConfig<2, Scalar> config;
    config.spacing = Scalar( dx );
    config.gravity = Vec{ { Scalar( 0 ), Scalar( -9.81 ) } };
    config.solid_volume = pfsph::SolidVolume::rest;
    config.viscosity = Scalar( p.nu );
    config.dt_max = Scalar( p.dt_max );
    config.min_iterations = p.min_iterations;
    config.domain_lo = Vec{ { Scalar( -( travel + layers ) * dx ), Scalar( -layers * dx ) } };
    config.domain_hi = Vec{ { Scalar( ( nx + layers ) * dx ), Scalar( 2.5 * p.depth ) } };
    using Motion = pfsph::SolidMotion<2, Scalar>;
    if ( p.flap )
    {
        // hinged on the floor in the paddle's mid-plane; its face (x = 0) moves by A at the
        // still-water level, h tan(theta) = A
        const Vec hinge{ { Scalar( -0.5 * layers * dx ), Scalar( 0 ) } };
        // clockwise for positive angles: the face moves towards +x above the hinge
        const typename Motion::axis_type down{ { 0, 0, -1 } };
        config.solid_motions.push_back( Motion::rocking(
            2, hinge, std::atan( p.amplitude / p.depth ), p.period, 0.0, p.ramp, down ) );
    }
    else
    {
        const Vec amplitude{ { Scalar( p.amplitude ), Scalar( 0 ) } };
        config.solid_motions.push_back(
            Motion::oscillating( 2, amplitude, p.period, 0.0, p.ramp ) );
    }
    pfsph::PcisphSolver<2, Scalar> solver(
        config, { { "water", true, 1000.0 }, { "wall", false, 0.0 }, { "paddle", false, 0.0 } } );
    solver.set_particles( fluid, velocity, std::vector<int>( fluid.size(), 0 ), solid,
                          solid_phase );

    Result r;
    r.fluid = static_cast<int>( fluid.size() );
    const double omega = 2 * pfsph::pi<double> / p.period;
    r.k = wavenumber( omega, p.depth );
    r.theory_height =
        2 * p.amplitude *
        ( p.flap ? flap_height_ratio( r.k, p.depth ) : piston_height_ratio( r.k, p.depth ) );
    const std::size_t np = p.probes.size();
    // Least squares of eta(t) = a cos(omega t) + b sin(omega t) + c over the window, per probe:
    // the normal equations' sums.
    std::vector<Eigen::Matrix3d> m( np, Eigen::Matrix3d::Zero() );
    std::vector<Eigen::Vector3d> rhs( np, Eigen::Vector3d::Zero() );
    long long iterations = 0;
    while ( solver.time() < p.end )
    {
        const pfsph::StepReport report = solver.step();
        iterations += report.iterations;
        ++r.steps;
        if ( report.status != pfsph::StepReport::Status::ok )
        {
            r.blown_up = true;
            break;
        }
        const double t = solver.time();
        if ( t < p.window_start || t > p.window_end )
            continue;
        const auto x = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), solver.fluid().x );
        const Eigen::Vector3d basis( std::cos( omega * t ), std::sin( omega * t ), 1.0 );
        for ( std::size_t k = 0; k < np; ++k )
        {
            double top = -1e9;
            for ( int i = 0; i < solver.fluid().count; ++i )
                if ( std::fabs( double( x( i )[0] ) - p.probes[k] ) < dx )
                    top = std::max( top, double( x( i )[1] ) );
            const double eta = top + 0.5 * dx - p.depth;
            rhs[k] += basis * eta;
            m[k] += basis * basis.transpose();
        }
        ++r.samples;
    }
    for ( std::size_t k = 0; k < np; ++k )
    {
        const Eigen::Vector3d f = r.samples >= 3 ? Eigen::Vector3d( m[k].ldlt().solve( rhs[k] ) )
                                                 : Eigen::Vector3d::Zero();
        const double a = f[0], b = f[1], c = f[2];
        r.height.push_back( 2 * std::sqrt( a * a + b * b ) );
        r.mean_level.push_back( c );
    }
    r.mean_iterations = r.steps > 0 ? double( iterations ) / r.steps : 0.0;
    r.removed = solver.removed_total();
    return r;
}

} // namespace flume
