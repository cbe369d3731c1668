#pragma once

//! \file runner.hpp
//! The scene runner behind `pfsph_run`: reads and validates a scene file, turns its runtime
//! choices into template arguments once (`dispatch_scene`), runs the solver with a progress
//! display and writes the run's outputs (frames, diagnostics, summary) into a directory that
//! only ever holds complete results (output_directory.hpp).
//!
//! Outputs in the run's directory:
//! - `particles.pvd` + `particles_NNNNNN.vtu`: fluid particles at every output time (velocity,
//!   pressure in Pa, density in kg/m^3, phase), `solids.vtu`: the solid particles at the start
//!   (phase, boundary volume); with moving solids (a phase's `motion` or `floating`) also
//!   `solids.pvd` +
//!   `solids_NNNNNN.vtu` at every output time;
//! - `frame_NNNNNN.png` (2D; 3D: a side view along the second axis), fluid coloured by speed
//!   on a fixed scale from 0 to the free-fall speed of the initial fluid height, solids grey;
//! - `diagnostics.csv` (columns in diagnostics.hpp), a row at every output time and at the end;
//!   with floating bodies also `bodies.csv` (runner's body_columns()), a row per body;
//! - `summary.json`: scene, dimension, precision, models, particles, steps, wall time, ms/step,
//!   final time, status;
//! - `blowup.txt` if the run blew up: it stops at the first blown-up step (or non-finite
//!   diagnostic), keeps the frames written until then (each written after a good step) and
//!   still moves the run into place; exit code 2.
//!
//! Exit codes: 0 done, 1 bad scene or I/O error (nothing written), 2 blown up, 130 interrupted
//! (nothing written). Kokkos must be initialised by the caller.

#include "pfsph/io/csv.hpp"
#include "pfsph/io/diagnostics.hpp"
#include "pfsph/io/output_directory.hpp"
#include "pfsph/io/png.hpp"
#include "pfsph/io/progress.hpp"
#include "pfsph/io/vtk.hpp"
#include "pfsph/kernels/cubic_spline.hpp"
#include "pfsph/kernels/wendland.hpp"
#include "pfsph/models/anisotropic_filter.hpp"
#include "pfsph/models/bubbles_in_air.hpp"
#include "pfsph/models/interaction_force.hpp"
#include "pfsph/scene/emitter.hpp"
#include "pfsph/scene/generate.hpp"
#include "pfsph/scene/scene_loader.hpp"
#include "pfsph/solvers/pcisph.hpp"
#include "pfsph/version.hpp"

#include <Kokkos_Core.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <exception>
#include <iostream>
#include <numeric>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

namespace pfsph
{
namespace io
{

//! Exit codes of `run_scene`.
enum RunExit : int
{
    exit_done = 0,
    exit_failure = 1,      //!< bad scene, bad options or an I/O error: nothing written
    exit_blown_up = 2,     //!< stopped at a blow-up; the frames before it were kept
    exit_interrupted = 130 //!< stopped by `RunnerOptions::interrupt`: nothing written
};

//! What to run and how.
struct RunnerOptions
{
    std::string scene;                    //!< the scene file
    std::optional<std::string> output;    //!< replaces the scene's output.directory
    std::optional<double> end;            //!< replaces the scene's time.end (> 0)
    bool quiet = false;                   //!< no progress and no notes, errors only
    std::optional<ProgressMode> progress; //!< empty: automatic (none if quiet)
    std::ostream* messages = nullptr;     //!< progress, notes and errors; nullptr: std::cerr
    const volatile std::sig_atomic_t* interrupt = nullptr; //!< the run stops once it is != 0
};

//! One combination of compile-time features: a `PcisphSolver` instantiation.
template <int Dim, class Scalar, template <int, class> class Kernel, class Force, class Filter>
struct RunChoice
{
    static constexpr int dim = Dim;
    using scalar_type = Scalar;
    using solver_type =
        PcisphSolver<Dim, Scalar, Kokkos::DefaultExecutionSpace, Kernel, Force, Filter>;

    static const char* scalar_name()
    {
        return std::is_same<Scalar, float>::value ? "float" : "double";
    }
    static const char* kernel_name() { return Kernel<Dim, Scalar>::name; }

    //! Whether `spec` asks for exactly this combination.
    static bool matches( const SceneSpec& spec )
    {
        const bool filter = spec.interaction.filter.enabled && spec.interaction.force != "none";
        return spec.dim == Dim && spec.scalar == scalar_name() && spec.kernel == kernel_name() &&
               spec.interaction.force == Force::name && filter == Filter::enabled;
    }

    //! "2D double cubic_spline, force cosine + anisotropic filter".
    static std::string name()
    {
        return std::to_string( Dim ) + "D " + scalar_name() + " " + kernel_name() + ", force " +
               Force::name + ( Filter::enabled ? " + anisotropic filter" : "" );
    }
};

//! The force and filter combinations of one dimension, precision and kernel.
template <int Dim, class Scalar, template <int, class> class Kernel>
using ForceChoices = std::tuple<RunChoice<Dim, Scalar, Kernel, NoForce, NoFilter>,
                                RunChoice<Dim, Scalar, Kernel, CosineForce, NoFilter>,
                                RunChoice<Dim, Scalar, Kernel, CosineForce, AnisotropicFilter>,
                                RunChoice<Dim, Scalar, Kernel, AkinciForce, NoFilter>,
                                RunChoice<Dim, Scalar, Kernel, AkinciForce, AnisotropicFilter>>;

//! Every combination `pfsph_run` is built with: dim 2|3 x (double x cubic_spline|wendland_c2,
//! float x cubic_spline) x force none|cosine|akinci x filter off|on (on only with a force).
//! Float is compiled with the cubic spline only, to keep the runner's compile time down.
using RunChoices = decltype( std::tuple_cat(
    ForceChoices<2, double, CubicSpline>(), ForceChoices<2, double, WendlandC2>(),
    ForceChoices<2, float, CubicSpline>(), ForceChoices<3, double, CubicSpline>(),
    ForceChoices<3, double, WendlandC2>(), ForceChoices<3, float, CubicSpline>() ) );

namespace impl
{

template <class... Choices, class Function>
bool dispatch( std::tuple<Choices...>*, const SceneSpec& spec, Function& f, int& result )
{
    return ( ( Choices::matches( spec ) ? ( result = f( Choices{} ), true ) : false ) || ... );
}

template <class... Choices>
std::string choice_names( std::tuple<Choices...>* )
{
    std::string names;
    ( ( names += std::string( names.empty() ? "" : "; " ) + Choices::name() ), ... );
    return names;
}

} // namespace impl

//! Calls `f( Choice{} )` for the one `Choice` of the tuple `Choices` that `spec` asks for and
//! returns its result; throws `SceneError` if `Choices` lacks it. The only place where the
//! scene's model ids become template arguments.
template <class Choices = RunChoices, class Function>
int dispatch_scene( const SceneSpec& spec, Function&& f )
{
    int result = exit_failure;
    if ( !impl::dispatch( static_cast<Choices*>( nullptr ), spec, f, result ) )
        throw SceneError(
            spec.source + ": this build has no solver for dim " + std::to_string( spec.dim ) +
            ", scalar \"" + spec.scalar + "\", kernel \"" + spec.kernel +
            "\", interaction.force \"" + spec.interaction.force + "\"" +
            ( spec.interaction.filter.enabled ? " with the filter" : "" ) +
            " (it has: " + impl::choice_names( static_cast<Choices*>( nullptr ) ) + ")" );
    return result;
}

//! The solver parameters of a scene.
template <int Dim, class Scalar>
PcisphConfig<Dim, Scalar> pcisph_config( const SceneSpec& spec )
{
    auto vec = []( const std::vector<double>& values ) {
        Vec<Dim, Scalar> v = Vec<Dim, Scalar>::zero();
        for ( int d = 0; d < Dim; ++d )
            v[d] = Scalar( values[d] );
        return v;
    };
    PcisphConfig<Dim, Scalar> config;
    config.spacing = Scalar( spec.particle_spacing );
    config.support_factor = Scalar( spec.support_factor );
    config.gravity = vec( spec.gravity );
    const bool morris = spec.viscosity.id == "morris";
    config.viscosity = Scalar( morris ? spec.viscosity.nu : 0.0 );
    config.boundary_viscosity = Scalar( morris ? spec.viscosity.boundary_nu : 0.0 );
    config.wall_velocity = spec.viscosity.wall_velocity == "extrapolated"
                               ? WallVelocity::extrapolated
                               : WallVelocity::rigid;
    config.solid_volume =
        spec.solver.solid_volume == "akinci" ? SolidVolume::akinci : SolidVolume::rest;
    config.boundary_pressure = spec.solver.boundary_pressure == "extrapolated"
                                   ? BoundaryPressure::extrapolated
                                   : BoundaryPressure::akinci;
    config.local_gradient_normalisation = spec.solver.local_gradient_normalisation;
    config.cache_kernel_gradients = spec.solver.cache_kernel_gradients;
    config.surface_area_minimisation = Scalar( spec.interaction.surface_area_minimisation );
    config.particle_shifting = Scalar( spec.solver.particle_shifting );
    for ( std::size_t p = 0; p < spec.phases.size(); ++p )
    {
        if ( spec.phases[p].floating )
        {
            const FloatingSpec& f = *spec.phases[p].floating;
            FloatingBody body;
            body.phase = static_cast<int>( p );
            body.density = f.density;
            body.friction = f.friction;
            for ( std::size_t d = 0; d < 3; ++d )
            {
                body.velocity[d] = d < f.velocity.size() ? f.velocity[d] : 0.0;
                body.angular_velocity[d] = f.angular_velocity[d];
            }
            config.floating_bodies.push_back( body );
        }
        if ( !spec.phases[p].motion )
            continue;
        using motion_type = SolidMotion<Dim, Scalar>;
        const MotionSpec& m = *spec.phases[p].motion;
        const int phase = static_cast<int>( p );
        const typename motion_type::axis_type axis{ { m.axis[0], m.axis[1], m.axis[2] } };
        if ( m.id == "linear" )
            config.solid_motions.push_back(
                motion_type::lifted( phase, vec( m.velocity ), m.distance, m.ramp, m.start ) );
        else if ( m.id == "oscillation" )
            config.solid_motions.push_back(
                motion_type::oscillating( phase, vec( m.amplitude ), m.period, m.start, m.ramp ) );
        else if ( m.id == "rotation" )
            config.solid_motions.push_back( motion_type::rotating(
                phase, vec( m.pivot ), m.angular_velocity, m.angle, m.ramp, m.start, axis ) );
        else
            config.solid_motions.push_back( motion_type::rocking(
                phase, vec( m.pivot ), m.angle, m.period, m.start, m.ramp, axis ) );
    }
    config.shifting_velocity_correction = spec.solver.shifting_velocity_correction;
    config.density_tolerance = Scalar( spec.solver.density_tolerance );
    config.min_iterations = spec.solver.min_iterations;
    config.max_iterations = spec.solver.max_iterations;
    config.cfl = Scalar( spec.time.cfl );
    config.dt_max = Scalar( spec.time.dt_max );
    config.pair_force_safety = Scalar( spec.time.pair_force_safety );
    config.dt_min = Scalar( spec.time.dt_min );
    config.interaction_radius_factor = Scalar( spec.interaction.k );
    config.evaluation = spec.interaction.evaluation == "once_per_step"
                            ? InteractionEvaluation::once_per_step
                            : InteractionEvaluation::per_iteration;
    config.filter_eta = Scalar( spec.interaction.filter.eta );
    config.filter_s_min = Scalar( spec.interaction.filter.s_min );
    config.domain_lo = vec( spec.domain.min );
    config.domain_hi = vec( spec.domain.max );
    return config;
}

//! The solver's phase table of a scene.
inline std::vector<Phase> pcisph_phases( const SceneSpec& spec )
{
    std::vector<Phase> phases;
    for ( const PhaseSpec& phase : spec.phases )
        phases.push_back( Phase{ phase.name, phase.is_fluid(), phase.rest_density } );
    return phases;
}

//! Reads and validates `options.scene` with the command-line replacements applied.
inline SceneSpec load_scene_for_run( const RunnerOptions& options )
{
    nlohmann::json document = read_scene_document( options.scene );
    if ( options.end )
    {
        if ( !( std::isfinite( *options.end ) && *options.end > 0.0 ) )
            throw SceneError( "--end: expected a positive number of seconds, got " +
                              scene::format_number( *options.end ) );
        if ( document.is_object() && !document.contains( "time" ) )
            document["time"] = nlohmann::json::object();
        if ( document.is_object() && document["time"].is_object() )
            document["time"]["end"] = *options.end;
    }
    return parse_scene( document, options.scene );
}

namespace impl
{

inline std::ostream& messages( const RunnerOptions& options )
{
    return options.messages != nullptr ? *options.messages : std::cerr;
}

inline std::string format( const char* pattern, double value )
{
    char text[64];
    std::snprintf( text, sizeof( text ), pattern, value );
    return text;
}

//! Host copies of the fluid state, `dim` components per vector.
template <class Scalar>
struct FluidSnapshot
{
    std::size_t count = 0;
    std::vector<Scalar> x, v, pressure, density, relative_density;
    std::vector<int> phase;
};

//! One run of one solver instantiation.
template <class Solver>
class SceneRun
{
    static constexpr int Dim = Solver::dim;
    using Scalar = typename Solver::scalar_type;
    using vec_type = typename Solver::vec_type;

  public:
    //! Builds the solver and loads the particles: every check happens here, before any output.
    SceneRun( const SceneSpec& spec, const ParticleSet& particles, const RunnerOptions& options,
              std::string choice )
        : _spec( spec ),
          _options( options ),
          _out( messages( options ) ),
          _choice( std::move( choice ) ),
          _solver( make_solver( spec ) )
    {
        for ( const PhaseSpec& phase : spec.phases )
            _rest_density.push_back( phase.is_fluid() ? phase.rest_density : 0.0 );
        for ( std::size_t p = 0; p < spec.phases.size(); ++p )
            if ( spec.phases[p].is_fluid() )
            {
                _fluid_phases.push_back( static_cast<int>( p ) );
                _fluid_names.push_back( spec.phases[p].name );
            }
        auto vectors = [&]( const std::vector<double>& values ) {
            std::vector<vec_type> result( values.size() / Dim );
            for ( std::size_t i = 0; i < result.size(); ++i )
                for ( int d = 0; d < Dim; ++d )
                    result[i][d] = Scalar( values[i * Dim + d] );
            return result;
        };
        // Emitters: room for the initial fluid and every layer due by the end (or the scene's
        // fluid_capacity).
        long long capacity = static_cast<long long>( particles.fluid_count() );
        for ( const EmitterSpec& e : spec.emitters )
        {
            _emitters.emplace_back( Dim, spec.particle_spacing, e.geometry );
            capacity += static_cast<long long>( _emitters.back().per_layer() ) *
                        _emitters.back().layers_due( spec.time.end );
        }
        if ( spec.fluid_capacity > 0 )
        {
            if ( spec.fluid_capacity < static_cast<long long>( particles.fluid_count() ) )
                throw SceneError( spec.source + ": \"fluid_capacity\": expected at least the " +
                                  std::to_string( particles.fluid_count() ) +
                                  " fluid particles of the fluid blocks, got " +
                                  std::to_string( spec.fluid_capacity ) );
            capacity = spec.fluid_capacity;
        }
        if ( capacity > 2147483647LL )
            throw SceneError( spec.source + ": the emitters need room for " +
                              std::to_string( capacity ) +
                              " fluid particles, more than 2^31-1 (set fluid_capacity)" );
        try
        {
            _solver.set_particles( vectors( particles.fluid_positions ),
                                   vectors( particles.fluid_velocities ), particles.fluid_phase,
                                   vectors( particles.solid_positions ), particles.solid_phase,
                                   static_cast<int>( capacity ) );
        }
        catch ( const std::invalid_argument& error )
        {
            throw SceneError( spec.source + ": the solver rejects the particles: " + error.what() );
        }
        for ( const TrackSpec& body : spec.diagnostics.track )
        {
            std::vector<char> in_body( spec.phases.size(), 0 );
            for ( int p : body.phases )
                in_body[static_cast<std::size_t>( p )] = 1;
            _tracked.push_back( in_body );
            _tracked_names.push_back( body.name );
        }
        // Rise direction: against gravity; the last axis without gravity.
        double g = 0.0;
        for ( int d = 0; d < Dim; ++d )
            g += spec.gravity[d] * spec.gravity[d];
        g = std::sqrt( g );
        for ( int d = 0; d < Dim; ++d )
            _up[d] = g > 0.0 ? -spec.gravity[d] / g : ( d == Dim - 1 ? 1.0 : 0.0 );
        if ( spec.bubbles_in_air.enabled )
        {
            std::vector<FilmBubble> bubbles;
            for ( const FilmBubbleSpec& b : spec.bubbles_in_air.bubbles )
            {
                bubbles.push_back(
                    FilmBubble{ b.surface_phase, b.interior_phase, b.liquid_fraction } );
                _film_names.push_back( spec.phases[b.surface_phase].name );
            }
            const int np = static_cast<int>( spec.phases.size() );
            _film.emplace( bubbles, CoefficientMatrix( np, spec.interaction.coefficients ),
                           spec.bubbles_in_air.c_liquid, spec.bubbles_in_air.c_liquid_gas,
                           spec.bubbles_in_air.c_gas, _rest_density,
                           spec.bubbles_in_air.between_bubbles );
        }
        _initial_fluid = particles.fluid_count();
        _solid_count = particles.solid_count();
        setup_image( particles );
    }

    int execute()
    {
        const std::string target = _options.output ? *_options.output : _spec.output.directory;
        OutputDirectory directory( target );
        const std::filesystem::path dir = directory.path();
        const ProgressMode mode = _options.progress ? *_options.progress
                                  : _options.quiet  ? ProgressMode::none
                                                    : automatic_progress_mode( _out );
        if ( !_options.quiet )
            _out << "pfsph_run: " << _spec.name << ": " << _choice << ", " << _initial_fluid
                 << " fluid + " << _solid_count << " solid particles, end " << _spec.time.end
                 << " s, output every " << _spec.output.interval << " s to " << target << "\n";
        if ( !_options.quiet && !_spec.interaction.lambda_source.empty() )
            _out << "pfsph_run: coefficients designed from the scene's physical targets with "
                    "lambda = "
                 << _spec.interaction.lambda_ratio << " x mean field ("
                 << ( _spec.interaction.lambda_source == "measured"
                          ? "measured for this force, kernel, k and h/dx"
                          : "the default setting's ratio: not measured for this setting" )
                 << ")\n";
        if ( !_options.quiet && !_spec.interaction.contact_angle_source.empty() )
            _out << "pfsph_run: contact angles designed by "
                 << ( _spec.interaction.contact_angle_source == "measured"
                          ? "the map measured for this force, kernel, k and h/dx"
                          : "Eq. (21), (1 + cos theta) / 2: not measured for this setting" )
                 << "\n";

        if ( _spec.output.vtk )
        {
            _series.emplace( dir, "particles" );
            write_solids( dir / "solids.vtu" );
            if ( _solver.moves_solids() )
                _solid_series.emplace( dir, "solids" );
        }
        if ( _spec.output.csv )
            _csv.emplace( dir / "diagnostics.csv",
                          diagnostics_columns( Dim, _fluid_names, _tracked_names, _film_names,
                                               !_emitters.empty(),
                                               _spec.output.interaction_energy ) );
        if ( _spec.output.csv && !_solver.floating_bodies().empty() )
            _bodies_csv.emplace( dir / "bodies.csv", body_columns() );

        ProgressDisplay progress( _out, mode );
        const double end = _spec.time.end;
        const double interval = _spec.output.interval;
        const double eps = 1e-6 * std::min( interval, end );
        const double request = _spec.time.dt ? *_spec.time.dt : _spec.time.dt_max;
        StepReport report;
        emit_particles(); // layers due at t = 0
        if ( _film )
        {
            // The film needs neighbour rows before the first step; then it follows every step.
            _solver.update_neighbours();
            update_film();
        }
        std::string failure = write_output( dir, 0.0, report );
        long long next = 1;
        auto target_of = [&]( long long k ) {
            const double t = static_cast<double>( k ) * interval;
            return t > end - eps ? end : t;
        };
        bool interrupted = false;
        while ( failure.empty() && _solver.time() < end - eps )
        {
            if ( _options.interrupt != nullptr && *_options.interrupt != 0 )
            {
                interrupted = true;
                break;
            }
            // Split the time to the next output into equal steps no longer than the stable one.
            const double target_time = target_of( next );
            const double remaining = target_time - _solver.time();
            const double planned =
                std::min( request, static_cast<double>( _solver.stable_time_step() ) );
            const double pieces = std::max( 1.0, std::ceil( remaining / planned - 1e-9 ) );
            const auto step_start = std::chrono::steady_clock::now();
            report = _solver.step( Scalar( remaining / pieces ) );
            _step_seconds +=
                std::chrono::duration<double>( std::chrono::steady_clock::now() - step_start )
                    .count();
            ++_steps;
            _iterations += report.iterations;
            _unconverged += report.converged ? 0 : 1;
            if ( report.status == StepReport::Status::blown_up )
                failure = blow_up_reason( report );
            else if ( !std::isfinite( report.density_error ) || !std::isfinite( report.dt ) )
                failure = "non-finite density error or time step reported by the solver";
            // The film first: it needs the neighbour rows of this step, which cover the
            // particles before the emitters add theirs (labelled at the next update).
            if ( failure.empty() && _film )
                update_film();
            if ( failure.empty() )
                emit_particles();
            if ( failure.empty() && _solver.time() >= target_time - eps )
            {
                // Frames carry the nominal output time (float runs reach it to ~1e-9 s).
                failure = write_output( dir, target_time, report );
                ++next;
            }
            progress.update( ProgressState{ _solver.time(), end, _steps, report.dt,
                                            report.iterations, report.density_error,
                                            static_cast<std::size_t>( _solver.fluid().count ) } );
        }
        progress.finish();
        const double wall = progress.wall_seconds();

        if ( interrupted )
        {
            _out << "pfsph_run: interrupted at t = " << _solver.time() << " s (step " << _steps
                 << "); nothing written, " << target << " left as it was\n";
            return exit_interrupted;
        }
        const bool blown_up = !failure.empty();
        if ( blown_up )
            write_blowup( dir / "blowup.txt", failure, report );
        _csv.reset();
        _bodies_csv.reset();
        write_summary( dir / run_summary_file, blown_up ? "blown_up" : "ok", wall );
        directory.commit();
        if ( blown_up )
        {
            _out << "pfsph_run: BLOWN UP at t = " << _solver.time() << " s, step " << _steps << ": "
                 << failure << "\n  kept " << _frames << " good frame(s); see "
                 << ( std::filesystem::path( target ) / "blowup.txt" ).string() << "\n";
            return exit_blown_up;
        }
        if ( !_options.quiet )
            _out << "pfsph_run: done: " << _steps << " steps in " << format( "%.1f", wall )
                 << " s (" << format( "%.3g", ms_per_step() ) << " ms/step), " << _frames
                 << " frames in " << target << "\n";
        return exit_done;
    }

  private:
    static Solver make_solver( const SceneSpec& spec )
    {
        std::vector<double> c = spec.interaction.coefficients;
        const std::size_t phases = spec.phases.size();
        // Bubbles in air: the largest coefficient Eq. 24 can give between bubble phases, so the
        // solver's pair-force time-step bound holds for every film fraction (bubbles_in_air.hpp).
        const BubblesInAirSpec& air = spec.bubbles_in_air;
        const double largest = std::max( air.c_liquid, std::max( air.c_liquid_gas, air.c_gas ) );
        for ( const FilmBubbleSpec& a : air.bubbles )
            for ( const FilmBubbleSpec& b : air.bubbles )
                for ( int p : { a.surface_phase, a.interior_phase } )
                    for ( int q : { b.surface_phase, b.interior_phase } )
                        c[static_cast<std::size_t>( p ) * phases + static_cast<std::size_t>( q )] =
                            largest;
        try
        {
            return Solver( pcisph_config<Dim, Scalar>( spec ), pcisph_phases( spec ),
                           CoefficientMatrix( static_cast<int>( phases ), c ) );
        }
        catch ( const std::invalid_argument& error )
        {
            throw SceneError( spec.source + ": the solver rejects the scene: " + error.what() );
        }
    }

    //! Adds the emitters' layers due by now, as many as the capacity holds; says once when it
    //! is full.
    void emit_particles()
    {
        if ( _emitters.empty() )
            return;
        const double t = _solver.time();
        std::vector<vec_type> x, v;
        std::vector<int> phase;
        std::vector<std::size_t> end( _emitters.size() ); // each emitter's particles end here
        for ( std::size_t e = 0; e < _emitters.size(); ++e )
        {
            std::vector<double> xe, ve;
            const std::size_t n = _emitters[e].emit( t, xe, ve );
            for ( std::size_t i = 0; i < n; ++i )
            {
                vec_type xi, vi;
                for ( int d = 0; d < Dim; ++d )
                {
                    xi[d] = Scalar( xe[i * Dim + d] );
                    vi[d] = Scalar( ve[i * Dim + d] );
                }
                x.push_back( xi );
                v.push_back( vi );
                phase.push_back( _spec.emitters[e].phase );
            }
            end[e] = x.size();
        }
        if ( x.empty() )
            return;
        const int added = _solver.add_fluid_particles( x, v, phase );
        _emitted += added;
        if ( _film )
        {
            // whole layers first, in emitter order: a layer's rim carries the film
            const double v0 = static_cast<double>( _solver.rest_volume() );
            std::size_t begin = 0;
            for ( std::size_t e = 0; e < _emitters.size(); ++e )
            {
                const std::size_t n = std::min( end[e], static_cast<std::size_t>( added ) ) -
                                      std::min( begin, static_cast<std::size_t>( added ) );
                const double layers =
                    static_cast<double>( n ) / static_cast<double>( _emitters[e].per_layer() );
                _film->note_added( _spec.emitters[e].phase, static_cast<int>( n ), v0,
                                   _spec.emitters[e].liquid_fraction *
                                       static_cast<double>( _emitters[e].rim_per_layer() ) *
                                       layers * v0 );
                begin = end[e];
            }
        }
        const long long missed = static_cast<long long>( x.size() ) - added;
        if ( missed > 0 && _not_emitted == 0 )
        {
            _capacity_full_at = t;
            if ( !_options.quiet )
                _out << "pfsph_run: note: fluid capacity of " << _solver.fluid().capacity()
                     << " particles full at t = " << t
                     << " s: the emitters' particles that do not fit are left out (counted in "
                        "diagnostics.csv not_emitted; raise fluid_capacity)\n";
        }
        _not_emitted += missed;
    }

    //! Relabels the bubbles in air and records how well their liquid volume is kept.
    void update_film()
    {
        for ( const FilmBubbleState& b : _film->update( _solver ) )
        {
            if ( b.liquid_target > 0.0 )
                _film_liquid_error =
                    std::max( _film_liquid_error,
                              std::fabs( b.liquid_volume - b.liquid_target ) / b.liquid_target );
            _film_clamped += b.clamped ? 1 : 0;
        }
    }

    double ms_per_step() const { return _steps > 0 ? 1e3 * _step_seconds / _steps : 0.0; }

    std::string blow_up_reason( const StepReport& report ) const
    {
        const double dx = _spec.particle_spacing;
        if ( std::isfinite( report.max_speed ) && report.max_speed * _spec.time.dt_min > dx )
            return "max speed " + format( "%.3g", report.max_speed ) +
                   " m/s moves a particle more than the particle spacing (" + format( "%g", dx ) +
                   " m) even in the smallest time step time.dt_min = " +
                   format( "%g", _spec.time.dt_min ) + " s";
        return "non-finite particle state (NaN or infinite positions or velocities)";
    }

    FluidSnapshot<Scalar> snapshot() const
    {
        const auto& fluid = _solver.fluid();
        const auto x = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), fluid.x );
        const auto v = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), fluid.v );
        const auto p = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), fluid.p );
        const auto rho = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), fluid.density );
        const auto phase = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), fluid.phase );
        FluidSnapshot<Scalar> s;
        s.count = static_cast<std::size_t>( fluid.count );
        s.x.resize( s.count * Dim );
        s.v.resize( s.count * Dim );
        s.pressure.resize( s.count );
        s.density.resize( s.count );
        s.relative_density.resize( s.count );
        s.phase.resize( s.count );
        for ( std::size_t i = 0; i < s.count; ++i )
        {
            for ( int d = 0; d < Dim; ++d )
            {
                s.x[i * Dim + d] = x( i )[d];
                s.v[i * Dim + d] = v( i )[d];
            }
            s.pressure[i] = p( i );
            s.relative_density[i] = rho( i );
            s.phase[i] = phase( i );
            s.density[i] = Scalar( rho( i ) * _rest_density[phase( i )] );
        }
        return s;
    }

    //! The first non-finite value of the snapshot, or "".
    static std::string non_finite( const FluidSnapshot<Scalar>& s )
    {
        auto check = [&]( const std::vector<Scalar>& values, int components,
                          const char* name ) -> std::string {
            for ( std::size_t k = 0; k < values.size(); ++k )
                if ( !std::isfinite( static_cast<double>( values[k] ) ) )
                    return std::string( "non-finite " ) + name + " of fluid particle " +
                           std::to_string( k / components );
            return "";
        };
        for ( std::string bad :
              { check( s.x, Dim, "position" ), check( s.v, Dim, "velocity" ),
                check( s.pressure, 1, "pressure" ), check( s.density, 1, "density" ) } )
            if ( !bad.empty() )
                return bad;
        return "";
    }

    //! Writes the frame, image and diagnostics row of the current state; returns "" or, without
    //! writing anything, what is not finite.
    std::string write_output( const std::filesystem::path& dir, double time,
                              const StepReport& report )
    {
        const FluidSnapshot<Scalar> s = snapshot();
        std::string bad = non_finite( s );
        if ( !bad.empty() )
            return bad;
        DiagnosticsRow row;
        row.time = time;
        row.step = _steps;
        row.dt = _steps > 0 ? report.dt : 0.0;
        const double v0 = static_cast<double>( _solver.rest_volume() );
        row.kinetic_energy =
            kinetic_energy( Dim, s.count, s.v.data(), s.phase.data(), _rest_density, v0 );
        row.max_density_error = max_density_error( s.count, s.relative_density.data() );
        row.pcisph_iterations = report.iterations;
        row.density_error = report.density_error;
        row.removed = _solver.removed_total();
        const std::vector<PhaseStatistics> all = phase_statistics(
            Dim, s.count, s.x.data(), s.v.data(), s.phase.data(), _rest_density, v0 );
        for ( int p : _fluid_phases )
            row.phases.push_back( all[static_cast<std::size_t>( p )] );
        if ( _fluid_phases.size() >= 2 )
        {
            const std::size_t np = _spec.phases.size();
            const std::vector<double> contact = contact_lengths(
                Dim, s.count, s.x.data(), s.phase.data(), np, _spec.particle_spacing );
            for ( std::size_t a = 0; a < _fluid_phases.size(); ++a )
                for ( std::size_t b = a + 1; b < _fluid_phases.size(); ++b )
                    row.contacts.push_back(
                        contact[static_cast<std::size_t>( _fluid_phases[a] ) * np +
                                static_cast<std::size_t>( _fluid_phases[b] )] );
        }
        if ( !_tracked.empty() )
        {
            const auto w = _solver.kernel();
            auto weight = [&w]( double r ) {
                return static_cast<double>( w.value( Scalar( r ) ) );
            };
            for ( const std::vector<char>& in_body : _tracked )
                row.tracked.push_back(
                    tracked_statistics( Dim, s.count, s.x.data(), s.v.data(), s.phase.data(),
                                        in_body, _up, _spec.particle_spacing,
                                        static_cast<double>( _solver.support() ), v0, weight ) );
        }
        row.emitted = _emitted;
        row.not_emitted = _not_emitted;
        if ( _spec.output.interaction_energy )
            row.interaction_energy = _solver.interaction_energy();
        if ( _film )
            for ( const FilmBubbleState& b : _film->state() )
                row.films.push_back( FilmColumns{ b.fraction,
                                                  static_cast<double>( b.surface_particles ),
                                                  b.liquid_volume, b.gas_volume } );
        bad = row.first_non_finite( Dim, _fluid_names );
        if ( !bad.empty() )
            return "non-finite diagnostic: " + bad;

        if ( _series )
            _series->write_frame( time, Dim, s.count, PointArray( "position", s.x.data(), Dim ),
                                  { PointArray( "velocity", s.v.data(), Dim ),
                                    PointArray( "pressure", s.pressure.data() ),
                                    PointArray( "density", s.density.data() ),
                                    PointArray( "phase", s.phase.data() ) } );
        if ( _solid_series )
            write_solids( std::nullopt, time );
        if ( _spec.output.png )
            write_image( dir, s );
        if ( _csv )
            _csv->write_row( diagnostics_values( Dim, row, !_emitters.empty(),
                                                 _spec.output.interaction_energy ) );
        if ( _bodies_csv )
            for ( std::size_t k = 0; k < _solver.floating_bodies().size(); ++k )
                _bodies_csv->write_row( body_values( time, k ) );
        ++_frames;
        _last_frame_time = time;
        return "";
    }

    //! Columns of bodies.csv: a row per floating body and output time (the phase by its index;
    //! centre of mass, its velocity, the angle turned about z in 2D or the rotation matrix's
    //! rows in 3D, angular velocity, the fluid's force and torque of the last step).
    static std::vector<std::string> body_columns()
    {
        std::vector<std::string> c = { "time", "phase" };
        const char* axes = "xyz";
        for ( const char* what : { "centre_", "velocity_" } )
            for ( int d = 0; d < Dim; ++d )
                c.push_back( what + std::string( 1, axes[d] ) );
        if ( Dim == 2 )
            c.push_back( "angle" );
        else
            for ( int a = 0; a < 3; ++a )
                for ( int b = 0; b < 3; ++b )
                    c.push_back( "rotation_" + std::to_string( a ) + std::to_string( b ) );
        for ( const char* what : { "angular_velocity_", "torque_" } )
            for ( int d = Dim == 2 ? 2 : 0; d < 3; ++d )
                c.push_back( what + std::string( 1, axes[d] ) );
        for ( int d = 0; d < Dim; ++d )
            c.push_back( "force_" + std::string( 1, axes[d] ) );
        return c;
    }

    std::vector<double> body_values( const double time, const std::size_t k ) const
    {
        const FloatingBodyState& b = _solver.floating_bodies()[k];
        std::vector<double> v = { time, double( _solver.config().floating_bodies[k].phase ) };
        for ( const auto* what : { &b.centre, &b.velocity } )
            for ( int d = 0; d < Dim; ++d )
                v.push_back( ( *what )[d] );
        if ( Dim == 2 )
            v.push_back( b.angle() );
        else
            for ( int r = 0; r < 3; ++r )
                for ( int c = 0; c < 3; ++c )
                    v.push_back( b.rotation( r, c ) );
        for ( const auto* what : { &b.angular_velocity, &b.torque } )
            for ( int d = Dim == 2 ? 2 : 0; d < 3; ++d )
                v.push_back( ( *what )[d] );
        for ( int d = 0; d < Dim; ++d )
            v.push_back( b.force[d] );
        return v;
    }

    //! The solids into `path`, or (no path) as the next frame of the moving solids' series.
    void write_solids( const std::optional<std::filesystem::path>& path, double time = 0.0 )
    {
        const auto& solid = _solver.solid();
        const auto x = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), solid.x );
        const auto volume =
            Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), solid.volume );
        const auto phase = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), solid.phase );
        const std::size_t n = static_cast<std::size_t>( solid.count );
        std::vector<Scalar> positions( n * Dim ), volumes( n );
        std::vector<int> phases( n );
        for ( std::size_t i = 0; i < n; ++i )
        {
            for ( int d = 0; d < Dim; ++d )
                positions[i * Dim + d] = x( i )[d];
            volumes[i] = volume( i );
            phases[i] = phase( i );
        }
        const PointArray at( "position", positions.data(), Dim );
        const std::vector<PointArray> arrays = { PointArray( "phase", phases.data() ),
                                                 PointArray( "volume", volumes.data() ) };
        if ( path )
            write_vtu( *path, Dim, n, at, arrays );
        else
            _solid_series->write_frame( time, Dim, n, at, arrays );
        if ( _solver.moves_solids() )
            picture_solids( positions );
    }

    //! The solids the picture draws, from their positions (Dim per particle); in 3D (a side
    //! view) without the walls in front of and behind the fluid.
    template <class Value>
    void picture_solids( const std::vector<Value>& positions )
    {
        _image_solids.clear();
        for ( std::size_t i = 0; i + Dim <= positions.size(); i += Dim )
        {
            const double y = static_cast<double>( positions[i + 1] );
            if ( Dim == 3 && ( y < _spec.domain.min[1] || y > _spec.domain.max[1] ) )
                continue;
            for ( int d = 0; d < 3; ++d )
                _image_solids.push_back( d < Dim ? static_cast<double>( positions[i + d] ) : 0.0 );
        }
    }

    //! The picture's frame (domain and solids), the solids drawn and the speed scale.
    void setup_image( const ParticleSet& particles )
    {
        const double dx = _spec.particle_spacing;
        for ( int d = 0; d < 3; ++d )
        {
            _box_min[d] = d < Dim ? _spec.domain.min[d] : 0.0;
            _box_max[d] = d < Dim ? _spec.domain.max[d] : 0.0;
        }
        for ( std::size_t i = 0; i < particles.solid_count(); ++i )
        {
            const double* x = &particles.solid_positions[i * Dim];
            for ( int d = 0; d < Dim; ++d )
            {
                _box_min[d] = std::min( _box_min[d], x[d] - 0.5 * dx );
                _box_max[d] = std::max( _box_max[d], x[d] + 0.5 * dx );
            }
        }
        picture_solids( particles.solid_positions );
        // Speed scale: the free-fall speed over the initial fluid height along gravity.
        double g = 0.0;
        for ( int d = 0; d < Dim; ++d )
            g += _spec.gravity[d] * _spec.gravity[d];
        g = std::sqrt( g );
        double lo = 0.0, hi = 0.0, speed = 0.0;
        for ( std::size_t i = 0; i < particles.fluid_count(); ++i )
        {
            double height = 0.0, v2 = 0.0;
            for ( int d = 0; d < Dim; ++d )
            {
                if ( g > 0.0 )
                    height -= particles.fluid_positions[i * Dim + d] * _spec.gravity[d] / g;
                v2 += particles.fluid_velocities[i * Dim + d] *
                      particles.fluid_velocities[i * Dim + d];
            }
            lo = i == 0 ? height : std::min( lo, height );
            hi = i == 0 ? height : std::max( hi, height );
            speed = std::max( speed, std::sqrt( v2 ) );
        }
        for ( const EmitterSpec& e : _spec.emitters )
            speed = std::max( speed, e.geometry.speed );
        _speed_scale = std::max( speed, std::sqrt( 2.0 * g * ( hi - lo + dx ) ) );
    }

    void write_image( const std::filesystem::path& dir, const FluidSnapshot<Scalar>& s ) const
    {
        // Positions as 3 doubles each; in 3D drawn from back (large y) to front.
        std::vector<std::size_t> order( s.count );
        std::iota( order.begin(), order.end(), std::size_t( 0 ) );
        if ( Dim == 3 )
            std::sort( order.begin(), order.end(), [&]( std::size_t a, std::size_t b ) {
                return s.x[a * Dim + 1] > s.x[b * Dim + 1];
            } );
        std::vector<double> positions( 3 * s.count, 0.0 ), speed( s.count );
        for ( std::size_t k = 0; k < s.count; ++k )
        {
            const std::size_t i = order[k];
            double v2 = 0.0;
            for ( int d = 0; d < Dim; ++d )
            {
                positions[3 * k + d] = static_cast<double>( s.x[i * Dim + d] );
                v2 += static_cast<double>( s.v[i * Dim + d] ) *
                      static_cast<double>( s.v[i * Dim + d] );
            }
            speed[k] = std::sqrt( v2 );
        }
        RenderOptions options;
        options.stride = 3;
        options.axis_x = 0;
        options.axis_y = Dim - 1;
        options.value_min = 0.0;
        options.value_max = _speed_scale; // 0: per-frame range
        options.particle_radius = 0.55 * _spec.particle_spacing;
        options.solid_positions = _image_solids.data();
        options.solid_count = _image_solids.size() / 3;
        const Image image = render_particles_2d( positions.data(), speed.data(), s.count, _box_min,
                                                 _box_max, _spec.output.image_width, options );
        char name[32];
        std::snprintf( name, sizeof( name ), "frame_%06lld.png", _frames );
        write_png( dir / name, image );
    }

    void write_blowup( const std::filesystem::path& path, const std::string& failure,
                       const StepReport& report ) const
    {
        std::ostringstream text;
        text.precision( 10 );
        text << "pfsph_run: the run of " << _spec.source << " blew up\n"
             << "what:            " << failure << "\n"
             << "time:            " << _solver.time() << " s (end " << _spec.time.end << " s)\n"
             << "step:            " << _steps << "\n"
             << "max speed:       " << report.max_speed << " m/s\n"
             << "max acceleration:"
             << " " << report.max_acceleration << " m/s^2\n"
             << "last dt:         " << report.dt << " s (dt_min " << _spec.time.dt_min
             << ", dt_max " << _spec.time.dt_max << ")\n"
             << "iterations:      " << report.iterations << ", density error "
             << report.density_error << ( report.converged ? "" : " (not converged)" ) << "\n"
             << "fluid particles: " << _solver.fluid().count << "\n"
             << "frames kept:     " << _frames;
        if ( _frames > 0 )
            text << ", the last at t = " << _last_frame_time
                 << " s (all written after good "
                    "steps)";
        text << "\nThe state after this step was not written. Try a smaller time.dt_max or "
                "time.cfl, or check gravity and initial velocities.\n";
        write_file_atomic( path, text.str() );
    }

    void write_summary( const std::filesystem::path& path, const std::string& status,
                        double wall ) const
    {
        nlohmann::json summary;
        summary["generator"] = "pfsph_run";
        summary["pfsph_version"] = std::to_string( version_major ) + "." +
                                   std::to_string( version_minor ) + "." +
                                   std::to_string( version_patch );
        summary["scene"] = _spec.name;
        summary["scene_file"] = _spec.source;
        summary["dim"] = Dim;
        summary["scalar"] = std::is_same<Scalar, float>::value ? "float" : "double";
        summary["kernel"] = _spec.kernel;
        summary["force"] = _spec.interaction.force;
        summary["filter"] = _spec.interaction.filter.enabled && _spec.interaction.force != "none";
        summary["surface_area_minimisation"] = _spec.interaction.surface_area_minimisation;
        summary["pair_force_safety"] = _spec.time.pair_force_safety;
        summary["cache_kernel_gradients"] = _solver.caches_kernel_gradients();
        summary["execution_space"] = Kokkos::DefaultExecutionSpace::name();
        summary["concurrency"] = Kokkos::DefaultExecutionSpace().concurrency();
        summary["particles"] = { { "fluid", _initial_fluid },
                                 { "fluid_final", _solver.fluid().count },
                                 { "solid", _solid_count } };
        summary["steps"] = _steps;
        summary["frames"] = _frames;
        summary["mean_iterations"] = _steps > 0 ? static_cast<double>( _iterations ) / _steps : 0.0;
        summary["unconverged_steps"] = _unconverged;
        summary["wall_time_s"] = wall;
        summary["step_time_s"] = _step_seconds;
        summary["ms_per_step"] = ms_per_step();
        summary["end_time_s"] = _spec.time.end;
        summary["final_time_s"] = _solver.time();
        summary["image_speed_scale_m_per_s"] = _speed_scale;
        if ( _film )
            summary["bubbles_in_air"] = { { "max_liquid_volume_error", _film_liquid_error },
                                          { "clamped_updates", _film_clamped } };
        if ( !_emitters.empty() )
        {
            summary["emitters"] = { { "count", _emitters.size() },
                                    { "capacity", _solver.fluid().capacity() },
                                    { "emitted", _emitted },
                                    { "not_emitted", _not_emitted } };
            if ( _not_emitted > 0 )
                summary["emitters"]["capacity_full_at_s"] = _capacity_full_at;
        }
        summary["status"] = status;
        write_file_atomic( path, summary.dump( 2 ) + "\n" );
    }

    const SceneSpec& _spec;
    const RunnerOptions& _options;
    std::ostream& _out;
    std::string _choice;
    Solver _solver;
    std::vector<double> _rest_density;       //!< per phase (0 for solids)
    std::vector<int> _fluid_phases;          //!< indices of the fluid phases
    std::vector<std::string> _fluid_names;   //!< their names
    std::vector<std::vector<char>> _tracked; //!< per tracked body: in_body[phase]
    std::vector<std::string> _tracked_names;
    double _up[3] = { 0, 0, 0 };              //!< rise direction of the tracked bodies
    std::optional<FilmBubbles<Solver>> _film; //!< bubbles in air (only if the scene has them)
    std::vector<std::string> _film_names;     //!< their surface phases
    double _film_liquid_error = 0.0;          //!< max relative liquid volume error over the updates
    long long _film_clamped = 0;              //!< updates of a bubble whose liquid did not fit
    std::vector<Emitter> _emitters;
    long long _emitted = 0;       //!< particles the emitters added
    long long _not_emitted = 0;   //!< particles left out for want of capacity
    double _capacity_full_at = 0; //!< when that first happened
    std::size_t _initial_fluid = 0;
    std::size_t _solid_count = 0;
    std::optional<VtkSeries> _series;
    std::optional<VtkSeries> _solid_series; //!< moving solids only
    std::optional<CsvWriter> _csv;
    std::optional<CsvWriter> _bodies_csv; //!< bodies.csv (with floating bodies)
    long long _steps = 0;
    long long _iterations = 0;
    long long _unconverged = 0;
    long long _frames = 0;
    double _last_frame_time = 0.0;
    double _step_seconds = 0.0;
    double _box_min[3] = {};
    double _box_max[3] = {};
    std::vector<double> _image_solids; //!< 3 components each
    double _speed_scale = 0.0;
};

} // namespace impl

//! Runs `spec` (validated, with its particles) with the solver of `Choice` (a `RunChoice`).
template <class Choice>
int run_scene_as( const SceneSpec& spec, const ParticleSet& particles,
                  const RunnerOptions& options )
{
    impl::SceneRun<typename Choice::solver_type> run( spec, particles, options, Choice::name() );
    return run.execute();
}

//! Reads, validates and runs `options.scene` with the one of `Choices` it asks for. Errors are
//! printed to `options.messages`; returns a `RunExit` code.
template <class Choices = RunChoices>
int run_scene( const RunnerOptions& options )
{
    std::ostream& out = impl::messages( options );
    try
    {
        const SceneSpec spec = load_scene_for_run( options );
        const ParticleSet particles = generate_particles( spec );
        return dispatch_scene<Choices>( spec, [&]( auto choice ) {
            return run_scene_as<decltype( choice )>( spec, particles, options );
        } );
    }
    catch ( const SceneError& error )
    {
        out << "pfsph_run: " << error.what() << "\n";
    }
    catch ( const IoError& error )
    {
        out << "pfsph_run: output: " << error.what() << "\n";
    }
    catch ( const std::exception& error )
    {
        out << "pfsph_run: error: " << error.what() << "\n";
    }
    return exit_failure;
}

} // namespace io
} // namespace pfsph
