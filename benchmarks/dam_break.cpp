//! \file dam_break.cpp
//! Dam-break benchmark: time per step, particle-steps/s, neighbour pair visits/s, the
//! per-stage breakdown, PCISPH iterations and peak memory of a 2D and a 3D dam break at three
//! resolutions; with --accuracy, the surge front against Martin & Moyce (1952): Z at T = 1 and
//! 2 and the mean, max and rms relative deviation over their points up to --t-end, with the run's
//! cost beside it (speed against error). --column, --no-slip, --surface-tension and
//! --contact-angle run the experiment itself (a = 2.25 in of water: docs/SOLVER.md).
//!
//! Scene (a = 0.146 m unless --column, gravity along the last axis, walls: 3 layers of particles on
//! the fluid lattice outside the tank, open top):
//!   2D: water column a x 2a at the left wall of a tank 4a x 3a.
//!   3D: water column a x a x 2a (x, y, z) at the left wall of a tank 4a x a x 3a; the column
//!       spans the tank's depth, so the flow is the 2D one between two free-slip walls.
//! The fluid count N sets the lattice: a / dx = n with N = 2 n^2 (2D) or 2 n^3 (3D).
//! See docs/BENCHMARKS.md.

#include "../examples/martin_moyce.hpp"
#include "bench_common.hpp"

#include <pfsph/models/calibration.hpp>

#include <iostream>
#include <optional>

using namespace pfsph_bench;

namespace
{

const char* usage = R"(usage: dam_break [options]
  --dim 2|3|2,3          dimensions to run (default 2,3)
  --scalar float|double  precision (default float)
  --model base|cosine|full
                         base: no interaction force; cosine: CosineForce; full: CosineForce +
                         AnisotropicFilter, min_iterations 3 (default base)
  --evaluation per_iteration|once_per_step  where the cosine force is evaluated (default
                         per_iteration)
  --min-iterations N     PCISPH minimum iterations (default 2; 3 for full)
  --max-iterations N     (default 50)
  --grid-reach N         neighbour-grid cells per search radius, 1, 2 or 3 (default 2)
  --gradient-cache on|off|auto
                         PcisphConfig::cache_kernel_gradients (default auto: on for CPU
                         backends, off for GPUs)
  --tolerance X          mean density error to stop at (default 0.01)
  --sizes a,b,c          approximate fluid counts (default 2D 5k,20k,80k; 3D 10k,100k;
                         1e6 in 3D only on request, e.g. --dim 3 --sizes 1e4,1e5,1e6)
  --warmup N             untimed steps before measuring (default 20)
  --steps N              measured steps (default 50)
  --kernels              a further pass of --steps steps timing every Kokkos kernel (labels
                         from the Kokkos Tools callbacks; each kernel fenced)
  --stage-timing inline|separate|off  per-stage timers during the measured steps (inline,
                         default on host backends), in a second run of --steps steps
                         (separate, default on CUDA: the timers fence after every stage), or off
  --accuracy             run each size to T = t sqrt(2 g / a) = --t-end (default 2) and compare
                         the front (the largest x of the fluid below 0.1 a) with Martin & Moyce
                         (default dims: 2)
  --t-end T              end of the accuracy run in units of sqrt(a / 2g) (default 2)
  --column A             column width a, m (default 0.146; Martin & Moyce's: 0.05715)
  --coefficient S        cosine-force strength: c_ww = S / (rho0 dx^Dim) (default 1)
  --wall-ratio R         c_w,wall = R c_ww (default 0.5)
  --surface-tension SIGMA  design c_ww from a surface tension (N/m in 3D, N in 2D) through the
                         calibration (SurfaceTensionModel) instead of --coefficient; needs
                         --model cosine or full
  --contact-angle THETA  with --surface-tension: the walls' c_wa from a contact angle (degrees,
                         default 90) instead of --wall-ratio
  --viscosity NU         kinematic viscosity, m^2/s (default 1e-5)
  --no-slip              the viscosity acts against the walls too (default: free-slip walls)
  --threads N            host threads (passed to Kokkos)
  --out FILE             also write the results as JSON (FILE.json) or CSV (other names)
)";

struct DamOptions
{
    std::vector<int> dims;
    std::string scalar = "float";
    Model model = Model::base;
    pfsph::InteractionEvaluation evaluation = pfsph::InteractionEvaluation::per_iteration;
    int min_iterations = -1;
    int max_iterations = 50;
    int grid_reach = 2;
    std::optional<bool> gradient_cache; //!< unset: the solver's choice for the backend
    double tolerance = 0.01;
    std::vector<long> sizes; //!< empty: per-dimension defaults
    TimingOptions timing;
    bool accuracy = false;
    double t_end = 2.0;
    double strength = 1.0;
    double wall_ratio = 0.5;
    double viscosity = 1e-5;
    bool no_slip = false;
    double surface_tension = 0; //!< > 0: c_ww designed from it (else `strength`)
    double contact_angle = 90;  //!< with surface_tension: the walls' c_wa
    double a = 0.146;           //!< column width, m
    double g = 9.81;
};

template <int Dim>
long lattice_n( long fluid_target )
{
    const double n = Dim == 2 ? std::sqrt( fluid_target / 2.0 ) : std::cbrt( fluid_target / 2.0 );
    return std::max( 4L, static_cast<long>( std::lround( n ) ) );
}

//! The domain spans the walls' three layers (as in tests/test_validation.cpp), so fluid pressed
//! against a wall is never removed for touching its face; only fluid that leaks through a wall
//! (or leaves over the open top, 4a) is.
template <int Dim, class Scalar>
Scene<Dim, Scalar> dam_scene( long fluid_target, double a )
{
    const long n = lattice_n<Dim>( fluid_target );
    Scene<Dim, Scalar> s;
    s.name = "dam_break";
    s.dx = a / double( n );
    const int layers = 3;
    if ( Dim == 2 )
    {
        s.add_fluid_block( { 0, 0, 0 }, { n, 2 * n, 1 } );
        s.add_container( { 4 * n, 3 * n, 1 }, layers );
        s.domain_hi[0] = Scalar( 4 * a + layers * s.dx );
    }
    else
    {
        s.add_fluid_block( { 0, 0, 0 }, { n, n, 2 * n } );
        s.add_container( { 4 * n, n, 3 * n }, layers );
        s.domain_hi[0] = Scalar( 4 * a + layers * s.dx );
        s.domain_hi[1] = Scalar( a + layers * s.dx );
    }
    for ( int d = 0; d < Dim; ++d )
        s.domain_lo[d] = Scalar( -layers * s.dx );
    s.domain_hi[Dim - 1] = Scalar( 4 * a );
    return s;
}

template <int Dim, class Scalar>
pfsph::PcisphConfig<Dim, Scalar> dam_config( const Scene<Dim, Scalar>& s, const DamOptions& o )
{
    pfsph::PcisphConfig<Dim, Scalar> c;
    c.spacing = Scalar( s.dx );
    c.support_factor = Scalar( 2 );
    c.gravity = pfsph::Vec<Dim, Scalar>::zero();
    c.gravity[Dim - 1] = Scalar( -o.g );
    c.viscosity = Scalar( o.viscosity );
    c.boundary_viscosity = Scalar( o.no_slip ? o.viscosity : 0.0 );
    c.solid_volume = pfsph::SolidVolume::rest;
    c.density_tolerance = Scalar( o.tolerance );
    c.min_iterations = o.min_iterations > 0 ? o.min_iterations : ( o.model == Model::full ? 3 : 2 );
    c.max_iterations = std::max( o.max_iterations, c.min_iterations );
    c.grid_reach = o.grid_reach;
    c.cache_kernel_gradients = o.gradient_cache;
    c.cfl = Scalar( 0.4 );
    c.dt_max = Scalar( 0.07 * s.dx ); // seconds, dx in metres
    c.dt_min = Scalar( 1e-7 );
    c.evaluation = o.evaluation;
    c.domain_lo = s.domain_lo;
    c.domain_hi = s.domain_hi;
    return c;
}

//! c_ww and c_w,wall: from --coefficient and --wall-ratio, or designed from a surface tension
//! and a contact angle (cosine force at the default k, the calibration's measured lambda).
template <int Dim>
pfsph::CoefficientMatrix dam_coefficients( double dx, const DamOptions& o )
{
    if ( !( o.surface_tension > 0 ) )
        return water_wall_coefficients<Dim>( dx, o.strength, o.wall_ratio );
    const pfsph::SurfaceTensionModel tension( Dim, pfsph::ForceShape::cosine, dx );
    const double c = tension.cohesion_for( o.surface_tension, 1000.0 );
    const double wall = c * tension.adhesion_ratio_for( o.contact_angle );
    return pfsph::CoefficientMatrix( 2, { c, wall, wall, 0.0 } );
}

//! x_front: the largest x of a fluid particle below 0.1 a plus half a spacing (a particle's
//! extent), so the initial column gives Z = 1 (the test's front, tests/test_validation.cpp).
template <class Solver>
double front( const Solver& s, double dx, double a )
{
    auto x = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), s.fluid().x );
    constexpr int up = Solver::dim - 1;
    double m = 0;
    for ( int i = 0; i < s.fluid().count; ++i )
        if ( x( i )[up] < 0.1 * a )
            m = std::max( m, double( x( i )[0] ) );
    return m + 0.5 * dx;
}

template <class Solver>
void accuracy_run( Solver& s, const DamOptions& o, CaseResult& r )
{
    using clock = std::chrono::steady_clock;
    const double tscale = std::sqrt( 2 * o.g / o.a ); // T = t * tscale
    const std::vector<double> marks = { 0.5, 1.0, 1.5, 2.0, 2.5, 3.0 };
    std::vector<double> z_at( marks.size(), std::nan( "" ) );
    double T_prev = 0, Z_prev = 1;
    std::vector<std::pair<double, double>> series; // (T, Z) each step
    series.emplace_back( 0.0, 1.0 );
    r.load_begin = load_average();
    r.fluid = s.fluid().count;
    r.solid = s.solid().count;
    long steps = 0;
    double iters = 0, err = 0, sim_wall = 0;
    const auto t0 = clock::now();
    while ( s.time() * tscale < o.t_end && !r.blown_up )
    {
        const auto a0 = clock::now();
        const pfsph::StepReport rep = s.step();
        Kokkos::fence();
        sim_wall += std::chrono::duration<double>( clock::now() - a0 ).count();
        r.blown_up = rep.status != pfsph::StepReport::Status::ok;
        ++steps;
        iters += rep.iterations;
        err += rep.density_error;
        const double T = s.time() * tscale;
        const double Z = front( s, r.dx, o.a ) / o.a;
        for ( std::size_t k = 0; k < marks.size(); ++k )
            if ( T_prev < marks[k] && T >= marks[k] )
                z_at[k] = Z_prev + ( Z - Z_prev ) * ( marks[k] - T_prev ) / ( T - T_prev );
        series.emplace_back( T, Z );
        T_prev = T;
        Z_prev = Z;
    }
    const double total = std::chrono::duration<double>( clock::now() - t0 ).count();
    r.steps = static_cast<int>( steps );
    r.step_ms = Stats{ 1e3 * sim_wall / double( std::max( 1L, steps ) ),
                       1e3 * sim_wall / double( std::max( 1L, steps ) ), 0, 0 };
    r.iterations = iters / double( std::max( 1L, steps ) );
    r.density_error = err / double( std::max( 1L, steps ) );
    r.particle_steps_per_s = double( r.fluid ) * double( steps ) / sim_wall;
    r.load_end = load_average();
    r.kokkos_peak_mb = MemoryTracker::peak_mb_total();
    r.kokkos_peak = MemoryTracker::summary();
    r.rss_peak_mb = peak_rss_mb();
    r.device_used_mb = device_used_mb();
    for ( std::size_t k = 0; k < marks.size(); ++k )
        if ( marks[k] <= o.t_end + 1e-12 )
        {
            r.extra_names.push_back( "Z_T" + fixed( marks[k], 1 ) );
            r.extra.emplace_back( z_at[k], martin_moyce::front( marks[k] ) );
        }
    // Relative deviations at the table's points up to t_end (Z interpolated in the run).
    double sq = 0, sum = 0, worst = 0;
    int count = 0;
    for ( const auto& p : martin_moyce::front_table() )
    {
        if ( p.first > T_prev )
            break;
        std::size_t k = 1;
        while ( k + 1 < series.size() && series[k].first < p.first )
            ++k;
        const auto& A = series[k - 1];
        const auto& B = series[k];
        const double z = A.second + ( B.second - A.second ) * ( p.first - A.first ) /
                                        std::max( 1e-300, B.first - A.first );
        const double e = z / p.second - 1;
        sq += e * e;
        sum += std::fabs( e );
        worst = std::max( worst, std::fabs( e ) );
        ++count;
    }
    const double none = std::nan( "" );
    r.extra_names.push_back( "rms_rel_error_vs_martin_moyce" );
    r.extra.emplace_back( count ? std::sqrt( sq / count ) : none, none );
    r.extra_names.push_back( "mean_rel_error_vs_martin_moyce" );
    r.extra.emplace_back( count ? sum / count : none, none );
    r.extra_names.push_back( "max_rel_error_vs_martin_moyce" );
    r.extra.emplace_back( count ? worst : none, none );
    r.extra_names.push_back( "a_over_dx" );
    r.extra.emplace_back( o.a / r.dx, none );
    r.extra_names.push_back( "removed" );
    r.extra.emplace_back( double( s.removed_total() ), none );
    r.extra_names.push_back( "run_wall_s" );
    r.extra.emplace_back( total, std::nan( "" ) );
    r.extra_names.push_back( "T_end" );
    r.extra.emplace_back( T_prev, std::nan( "" ) );
}

template <class Solver>
CaseResult run_case( const Scene<Solver::dim, typename Solver::scalar_type>& scene,
                     const DamOptions& o )
{
    using Scalar = typename Solver::scalar_type;
    constexpr int Dim = Solver::dim;
    CaseResult r;
    r.label = scene.name;
    r.model = model_name( o.model );
    MemoryTracker::reset_peaks();
    const auto config = dam_config<Dim, Scalar>( scene, o );
    Solver s( config, water_and_wall(), dam_coefficients<Dim>( scene.dx, o ) );
    s.set_particles( scene.fluid_x, scene.fluid_v, scene.fluid_phase, scene.solid_x,
                     scene.solid_phase );
    describe_solver( s, r );
    if ( o.accuracy )
        accuracy_run( s, o, r );
    else
        time_steps( s, o.timing, r );
    return r;
}

template <int Dim, class Scalar, class Force, class Filter>
using SolverOf = pfsph::PcisphSolver<Dim, Scalar, Kokkos::DefaultExecutionSpace, pfsph::CubicSpline,
                                     Force, Filter>;

void print_timing( const std::vector<CaseResult>& results, std::ostream& os )
{
    Table t( { "dim", "model", "scalar", "fluid", "solid", "steps", "median ms", "mean ms",
               "CPU ms", "M fluid-steps/s", "visits/particle-step", "G pair visits/s", "iters",
               "density err", "Kokkos MB", "RSS MB", "load 1m" } );
    for ( const auto& r : results )
        t.add( { std::to_string( r.dim ) + "D",
                 r.model + ( r.evaluation == "once_per_step" ? " (once)" : "" ), r.scalar,
                 std::to_string( r.fluid ), std::to_string( r.solid ), std::to_string( r.steps ),
                 fixed( r.step_ms.median, 2 ), fixed( r.step_ms.mean, 2 ),
                 fixed( r.cpu_ms.median, 2 ), fixed( 1e-6 * r.particle_steps_per_s, 3 ),
                 fixed( r.pair_visits_per_step / double( std::max( 1L, r.fluid ) ), 0 ),
                 fixed( 1e-9 * r.pair_visits_per_s, 3 ), fixed( r.iterations, 2 ),
                 fmt( r.density_error, 3 ) + ( r.blown_up ? " BLOWN UP" : "" ),
                 fixed( r.kokkos_peak_mb, 1 ), fixed( r.rss_peak_mb, 0 ),
                 fixed( r.load_begin[0], 2 ) + "-" + fixed( r.load_end[0], 2 ) } );
    t.print( os );
    os << "\nPer-stage time, ms/step (share of the timed steps' wall time):\n";
    std::vector<std::string> h = { "dim", "model", "fluid", "timers" };
    for ( const auto& s : stage_header() )
        h.push_back( s );
    Table st( h );
    for ( const auto& r : results )
    {
        std::vector<std::string> row = { std::to_string( r.dim ) + "D", r.model,
                                         std::to_string( r.fluid ), r.stage_timing };
        add_stage_columns( r, row );
        st.add( row );
    }
    st.print( os );
}

void print_accuracy( const std::vector<CaseResult>& results, std::ostream& os )
{
    Table t( { "dim",   "model",       "scalar",    "fluid",   "a/dx",    "steps",  "ms/step",
               "iters", "density err", "Z(T=1)",    "MM",      "err",     "Z(T=2)", "MM",
               "err",   "mean |err|",  "max |err|", "rms err", "removed", "wall s", "load 1m" } );
    for ( const auto& r : results )
    {
        auto get = [&]( const std::string& name ) {
            for ( std::size_t k = 0; k < r.extra.size(); ++k )
                if ( r.extra_names[k] == name )
                    return r.extra[k];
            return std::pair<double, double>( std::nan( "" ), std::nan( "" ) );
        };
        const auto z1 = get( "Z_T1.0" ), z2 = get( "Z_T2.0" );
        auto rel = []( const std::pair<double, double>& z ) {
            return std::isnan( z.first ) ? std::string( "-" )
                                         : fixed( 100 * ( z.first / z.second - 1 ), 1 ) + "%";
        };
        t.add( { std::to_string( r.dim ) + "D",
                 r.model,
                 r.scalar,
                 std::to_string( r.fluid ),
                 fixed( get( "a_over_dx" ).first, 0 ),
                 std::to_string( r.steps ),
                 fixed( r.step_ms.mean, 2 ),
                 fixed( r.iterations, 2 ),
                 fmt( r.density_error, 3 ) + ( r.blown_up ? " BLOWN UP" : "" ),
                 fixed( z1.first, 3 ),
                 fixed( z1.second, 3 ),
                 rel( z1 ),
                 fixed( z2.first, 3 ),
                 fixed( z2.second, 3 ),
                 rel( z2 ),
                 fixed( 100 * get( "mean_rel_error_vs_martin_moyce" ).first, 1 ) + "%",
                 fixed( 100 * get( "max_rel_error_vs_martin_moyce" ).first, 1 ) + "%",
                 fixed( 100 * get( "rms_rel_error_vs_martin_moyce" ).first, 1 ) + "%",
                 fixed( get( "removed" ).first, 0 ),
                 fixed( get( "run_wall_s" ).first, 1 ),
                 fixed( r.load_begin[0], 2 ) + "-" + fixed( r.load_end[0], 2 ) } );
    }
    t.print( os );
}

template <int Dim, class Scalar>
void run_dimension( const DamOptions& o, std::vector<CaseResult>& results )
{
    std::vector<long> sizes = o.sizes;
    if ( sizes.empty() )
        sizes =
            Dim == 2 ? std::vector<long>{ 5000, 20000, 80000 } : std::vector<long>{ 10000, 100000 };
    for ( const long n : sizes )
    {
        const auto scene = dam_scene<Dim, Scalar>( n, o.a );
        std::cerr << "[dam_break] " << Dim << "D " << model_name( o.model ) << " fluid "
                  << scene.fluid_x.size() << " solid " << scene.solid_x.size() << " ..."
                  << std::flush;
        CaseResult r;
        switch ( o.model )
        {
            case Model::base:
                r = run_case<SolverOf<Dim, Scalar, pfsph::NoForce, pfsph::NoFilter>>( scene, o );
                break;
            case Model::cosine:
                r = run_case<SolverOf<Dim, Scalar, pfsph::CosineForce, pfsph::NoFilter>>( scene,
                                                                                          o );
                break;
            case Model::full:
                r = run_case<SolverOf<Dim, Scalar, pfsph::CosineForce, pfsph::AnisotropicFilter>>(
                    scene, o );
                break;
        }
        std::cerr << " " << fixed( r.step_ms.median, 2 ) << " ms/step\n";
        results.push_back( r );
    }
}

template <class Scalar>
void run_scalar( const DamOptions& o, std::vector<CaseResult>& results )
{
    for ( const int d : o.dims )
    {
        if ( d == 2 )
            run_dimension<2, Scalar>( o, results );
        else
            run_dimension<3, Scalar>( o, results );
    }
}

} // namespace

int main( int argc, char* argv[] )
{
    KokkosArguments kargs( argc, argv );
    Kokkos::ScopeGuard guard( kargs.argc_, kargs.argv() );
    MemoryTracker::install();
    try
    {
        const Options opt( argc, argv, { "accuracy", "help", "kernels", "no-slip" } );
        if ( opt.has( "help" ) )
        {
            std::cout << usage;
            return 0;
        }
        DamOptions o;
        o.accuracy = opt.has( "accuracy" );
        const std::string dims = opt.get( "dim", o.accuracy ? "2" : "2,3" );
        for ( char ch : dims )
            if ( ch == '2' || ch == '3' )
                o.dims.push_back( ch - '0' );
            else if ( ch != ',' )
                throw std::invalid_argument( "--dim must be 2, 3 or 2,3" );
        o.scalar = opt.get( "scalar", o.scalar );
        if ( o.scalar != "float" && o.scalar != "double" )
            throw std::invalid_argument( "--scalar must be float or double" );
        o.model = parse_model( opt.get( "model", "base" ) );
        o.evaluation = parse_evaluation( opt.get( "evaluation", "per_iteration" ) );
        o.min_iterations = static_cast<int>( opt.get_int( "min-iterations", -1 ) );
        o.grid_reach = static_cast<int>( opt.get_int( "grid-reach", 2 ) );
        const std::string cache = opt.get( "gradient-cache", "auto" );
        if ( cache != "on" && cache != "off" && cache != "auto" )
            throw std::invalid_argument( "--gradient-cache must be on, off or auto" );
        if ( cache != "auto" )
            o.gradient_cache = cache == "on";
        o.max_iterations = static_cast<int>( opt.get_int( "max-iterations", 50 ) );
        o.tolerance = opt.get_double( "tolerance", o.tolerance );
        o.sizes = opt.get_counts( "sizes", {} );
        o.timing.warmup = static_cast<int>( opt.get_int( "warmup", 20 ) );
        o.timing.steps = static_cast<int>( opt.get_int( "steps", 50 ) );
        o.timing.stage_timing = opt.get( "stage-timing", default_stage_timing() );
        o.timing.kernels = opt.has( "kernels" );
        if ( o.timing.stage_timing != "inline" && o.timing.stage_timing != "separate" &&
             o.timing.stage_timing != "off" )
            throw std::invalid_argument( "--stage-timing must be inline, separate or off" );
        if ( o.timing.steps < 1 || o.timing.warmup < 0 )
            throw std::invalid_argument( "need --steps >= 1 and --warmup >= 0" );
        o.t_end = opt.get_double( "t-end", o.t_end );
        o.strength = opt.get_double( "coefficient", o.strength );
        o.wall_ratio = opt.get_double( "wall-ratio", o.wall_ratio );
        o.viscosity = opt.get_double( "viscosity", o.viscosity );
        o.no_slip = opt.has( "no-slip" );
        o.a = opt.get_double( "column", o.a );
        if ( !( o.a > 0 ) || !std::isfinite( o.a ) )
            throw std::invalid_argument( "--column must be a positive width in metres" );
        o.surface_tension = opt.get_double( "surface-tension", 0.0 );
        o.contact_angle = opt.get_double( "contact-angle", o.contact_angle );
        if ( opt.has( "contact-angle" ) && !( o.surface_tension > 0 ) )
            throw std::invalid_argument( "--contact-angle designs the walls' adhesion with "
                                         "--surface-tension: give both (or --wall-ratio)" );
        if ( o.surface_tension < 0 || !std::isfinite( o.surface_tension ) )
            throw std::invalid_argument( "--surface-tension must be a positive tension" );
        if ( o.surface_tension > 0 && o.model == Model::base )
            throw std::invalid_argument(
                "--surface-tension needs an interaction force: --model cosine or full" );
        const std::string out = opt.get( "out", "" );
        opt.get( "threads", "" );
        opt.check_all_used();

        const Machine m = Machine::describe();
        m.print( std::cout );
        std::cout << "# dam break: a = " << o.a << " m, column a x 2a (2D) / a x a x 2a (3D), "
                  << "tank 4a x 3a / 4a x a x 3a, 3 wall layers, dt_max = 0.07 dx, cubic spline "
                  << "h = 2 dx, tolerance " << o.tolerance << ", viscosity " << o.viscosity
                  << ( o.no_slip ? " (no-slip walls)" : " (free-slip walls)" );
        if ( o.model != Model::base && o.surface_tension > 0 )
            std::cout << ", surface tension " << o.surface_tension << ", walls' contact angle "
                      << o.contact_angle << " deg (coefficients from the calibration)";
        else if ( o.model != Model::base )
            std::cout << ", cosine strength " << fmt( o.strength ) << " (wall x"
                      << fmt( o.wall_ratio ) << ")";
        std::cout << "\n";
        std::vector<CaseResult> results;
        if ( o.scalar == "float" )
            run_scalar<float>( o, results );
        else
            run_scalar<double>( o, results );
        std::cout << "\n";
        if ( o.accuracy )
        {
            std::cout << "Accuracy: front Z = x_front/a at T = t sqrt(2g/a) against Martin & "
                         "Moyce (1952), interpolated (MM); err = Z/MM - 1\n";
            print_accuracy( results, std::cout );
        }
        else
        {
            std::cout << "Timing: " << o.timing.warmup << " warm-up + " << o.timing.steps
                      << " measured steps from the release of the column; M fluid-steps/s and "
                         "G pair visits/s from the median step\n";
            print_timing( results, std::cout );
            print_kernels( results, std::cout );
        }
        if ( !out.empty() )
        {
            write_results( out, "dam_break", m, command_line( argc, argv ), results );
            std::cout << "\nwrote " << out << "\n";
        }
    }
    catch ( const std::exception& e )
    {
        std::cerr << "dam_break: " << e.what() << "\n";
        return 2;
    }
    return 0;
}
