//! A piston or flap wave maker in a 2D flume (examples/wave_flume.hpp): prints the wave height
//! at the probes against linear wave-maker theory (Biesel's transfer functions), with the
//! run's cost. --amplitude is half the stroke at the still-water level (for --flap too).
//!
//!   wave_maker [--flap] [--depth 0.2] [--period 1] [--amplitude 0.02] [--ramp 2] [--dx 0.01]
//!              [--length 4] [--nu 1e-6] [--dt 2e-3] [--end 6] [--window 3,6]
//!              [--probes 1.5,2] [--min-iterations 2] [--float]
#include "../surface_tension_common.hpp"
#include "../wave_flume.hpp"

#include <Kokkos_Core.hpp>

#include <cstdio>

template <class Scalar>
int run( const flume::Parameters& p, const char* scalar )
{
    const st::Clock clock;
    const flume::Result r = flume::run<Scalar>( p );
    const double seconds = clock.seconds();
    const double L = 2 * pfsph::pi<double> / r.k;
    std::printf( "wave_maker (%s, %s): depth %g m, period %g s, stroke %g m, dx %g m (%d fluid)\n",
                 p.flap ? "flap" : "piston", scalar, p.depth, p.period, 2 * p.amplitude, p.spacing,
                 r.fluid );
    std::printf( "  linear theory: k h %.4f, wavelength %.4f m, H / S %.4f, H %.5f m\n",
                 r.k * p.depth, L, r.theory_height / ( 2 * p.amplitude ), r.theory_height );
    for ( std::size_t k = 0; k < p.probes.size(); ++k )
        std::printf( "  probe x = %.3f m (%.2f L): H %.5f m = %.4f of theory, mean level %+.5f m "
                     "(%d samples in [%g, %g] s)\n",
                     p.probes[k], p.probes[k] / L, r.height[k], r.height[k] / r.theory_height,
                     r.mean_level[k], r.samples, p.window_start, p.window_end );
    std::printf( "  %d steps, %.2f iterations/step, %.1f s wall, %.2f ms/step, removed %d%s\n",
                 r.steps, r.mean_iterations, seconds, 1e3 * seconds / std::max( r.steps, 1 ),
                 r.removed, r.blown_up ? ", BLOWN UP" : "" );
    return r.blown_up ? 2 : 0;
}

int main( int argc, char* argv[] )
{
    Kokkos::ScopeGuard guard( argc, argv );
    const st::Options opt{ argc, argv };
    flume::Parameters p;
    p.flap = opt.has( "--flap" );
    p.depth = opt.number( "--depth", p.depth );
    p.period = opt.number( "--period", p.period );
    p.amplitude = opt.number( "--amplitude", p.amplitude );
    p.ramp = opt.number( "--ramp", p.ramp );
    p.spacing = opt.number( "--dx", p.spacing );
    p.length = opt.number( "--length", p.length );
    p.nu = opt.number( "--nu", p.nu );
    p.dt_max = opt.number( "--dt", p.dt_max );
    p.min_iterations = int( opt.number( "--min-iterations", p.min_iterations ) );
    p.end = opt.number( "--end", p.end );
    const std::vector<double> window = opt.numbers( "--window", "3,6" );
    p.window_start = window.at( 0 );
    p.window_end = window.at( 1 );
    p.probes = opt.numbers( "--probes", "1.5,2" );
    return opt.has( "--float" ) ? run<float>( p, "float" ) : run<double>( p, "double" );
}
