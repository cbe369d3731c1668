//! pfsph_run: runs a scene file and writes ParaView frames, PNG images, diagnostics and a
//! summary. The work is done by pfsph::io::run_scene (include/pfsph/io/runner.hpp); this file
//! reads the command line, starts Kokkos and turns Ctrl-C into a clean stop.

#include <pfsph/io/runner.hpp>

#include <Kokkos_Core.hpp>

#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

namespace
{

volatile std::sig_atomic_t interrupted = 0;

//! The first Ctrl-C asks the run to stop cleanly; a second one ends the program at once.
extern "C" void on_interrupt( int signal )
{
    interrupted = 1;
    std::signal( signal, SIG_DFL );
}

const char* usage_text =
    R"(usage: pfsph_run SCENE.json [--output DIR] [--end T] [--quiet] [--threads N] [--kokkos-...]

Runs the scene file SCENE.json (see scenes/*.json and include/pfsph/scene/scene_spec.hpp) and
writes into DIR (default: the scene's output.directory, else out/<name>):
  particles.pvd, particles_NNNNNN.vtu   fluid frames for ParaView (velocity, pressure [Pa],
                                        density [kg/m^3], phase)
  solids.vtu                            the static solid particles (phase, volume)
  frame_NNNNNN.png                      2D: fluid coloured by speed, solids grey (3D: a side
                                        view, if the scene's output.png is true)
  diagnostics.csv                       time, step, dt, kinetic energy, max density error,
                                        PCISPH iterations, per-phase count, volume, centre of
                                        mass, mean velocity, bounding box; contact lengths
                                        between fluids; per tracked body (diagnostics.track)
                                        centre, rise velocity, circularity / sphericity,
                                        clusters; per bubble in air its film fraction, liquid
                                        and gas volume; emitted particles
  summary.json                          particles, steps, wall time, ms/step, status
  blowup.txt                            only if the run blew up (exit code 2)

The run is written into DIR.partial-XXXXXX beside DIR and moved into place at the end, so DIR
always holds complete results; an existing DIR is replaced only if it is empty or an earlier
pfsph_run output. A bad scene file is reported (file, field, what was expected) and nothing is
written. Ctrl-C stops the run and leaves DIR as it was.

options:
  --output DIR   output directory (replaces the scene's output.directory)
  --end T        simulated end time in seconds (replaces the scene's time.end)
  --quiet        no progress display, errors only
  --threads N    host threads (Kokkos' thread-count option)
  --help         this text
  --kokkos-...   passed to Kokkos (--kokkos-help lists them)

Progress goes to stderr: one updating line on a terminal, else a line every 10% of the run.

Compiled combinations: dim 2|3; scalar double with kernel cubic_spline|wendland_c2, scalar float
with cubic_spline only (to keep compile time down); interaction force none|cosine|akinci, each
force with and without the anisotropic filter.

exit codes: 0 done, 1 bad scene, options or I/O error (nothing written), 2 blown up (frames
before the blow-up kept, see blowup.txt), 130 interrupted (nothing written).
)";

int usage_error( const std::string& message )
{
    std::cerr << "pfsph_run: " << message << "\n(pfsph_run --help shows the usage)\n";
    return pfsph::io::exit_failure;
}

//! A positive number from the command line, or nothing.
bool parse_number( const std::string& text, double& value )
{
    char* end = nullptr;
    errno = 0;
    value = std::strtod( text.c_str(), &end );
    return !text.empty() && end == text.c_str() + text.size() && errno == 0;
}

} // namespace

int main( int argc, char* argv[] )
{
    pfsph::io::RunnerOptions options;
    std::vector<std::string> kokkos_args = { argv[0] };
    for ( int a = 1; a < argc; ++a )
    {
        const std::string arg = argv[a];
        auto value = [&]() -> const char* { return a + 1 < argc ? argv[++a] : nullptr; };
        if ( arg == "--help" || arg == "-h" )
        {
            std::cout << usage_text;
            return pfsph::io::exit_done;
        }
        else if ( arg == "--output" || arg == "-o" )
        {
            const char* dir = value();
            if ( dir == nullptr || *dir == '\0' )
                return usage_error( "--output needs a directory" );
            options.output = dir;
        }
        else if ( arg == "--end" )
        {
            const char* text = value();
            double end = 0.0;
            if ( text == nullptr || !parse_number( text, end ) || !( end > 0.0 ) ||
                 !std::isfinite( end ) )
                return usage_error( "--end needs a positive number of seconds" );
            options.end = end;
        }
        else if ( arg == "--quiet" || arg == "-q" )
            options.quiet = true;
        else if ( arg == "--threads" )
        {
            const char* text = value();
            double n = 0.0;
            if ( text == nullptr || !parse_number( text, n ) || n < 1 || n != std::floor( n ) ||
                 n > 4096 )
                return usage_error( "--threads needs a whole number >= 1" );
#if KOKKOS_VERSION >= 30700
            kokkos_args.push_back( "--kokkos-num-threads=" + std::to_string( int( n ) ) );
#else
            kokkos_args.push_back( "--kokkos-threads=" + std::to_string( int( n ) ) );
#endif
        }
        else if ( arg.rfind( "--kokkos-", 0 ) == 0 )
            kokkos_args.push_back( arg );
        else if ( arg.size() > 1 && arg[0] == '-' )
            return usage_error( "unknown option " + arg );
        else if ( options.scene.empty() )
            options.scene = arg;
        else
            return usage_error( "one scene file only (got " + options.scene + " and " + arg + ")" );
    }
    if ( options.scene.empty() )
        return usage_error( "no scene file given" );

    std::vector<char*> kokkos_argv;
    for ( std::string& arg : kokkos_args )
        kokkos_argv.push_back( arg.data() );
    int kokkos_argc = static_cast<int>( kokkos_argv.size() );
    kokkos_argv.push_back( nullptr );
    Kokkos::ScopeGuard kokkos( kokkos_argc, kokkos_argv.data() );

    std::signal( SIGINT, on_interrupt );
    std::signal( SIGTERM, on_interrupt );
    options.interrupt = &interrupted;
    return pfsph::io::run_scene( options );
}
