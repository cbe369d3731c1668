//! \file feature_cost.cpp
//! The speed of each feature: one scene (a block of water at rest in an open tank) stepped
//! with the features switched on one at a time: no viscosity, viscosity (the base model), the
//! cosine interaction force evaluated once per step, per iteration, and per iteration with the
//! anisotropic filter. Time per step, per-stage breakdown, iterations and pair visits for each.
//!
//! Scene: a block of n x n (2D) or n x n x n (3D) particles filling the width (and depth) of a
//! tank whose walls are 1.5 n high (3 layers of particles on the fluid lattice outside the
//! tank), gravity along the last axis, dx = 1 cm, dt_max = 0.07 dx, cubic spline h = 2 dx.
//! The "error" column is the mean density error of the measured steps (a placeholder: the
//! error of the interaction force is to come from the Laplace test). See docs/BENCHMARKS.md.

#include "bench_common.hpp"

#include <iostream>

using namespace pfsph_bench;

namespace
{

const char* usage = R"(usage: feature_cost [options]
  --dim 2|3|2,3          dimensions to run (default 2,3)
  --scalar float|double  precision (default float)
  --size2 N, --size3 N   approximate fluid counts (default 20000 and 50000)
  --min-iterations N     PCISPH minimum iterations, the same for every feature (default 3)
  --warmup N             untimed steps before measuring (default 10)
  --steps N              measured steps (default 30)
  --kernels              a further pass of --steps steps timing every Kokkos kernel (labels
                         from the Kokkos Tools callbacks; each kernel fenced)
  --stage-timing inline|separate|off  (see dam_break --help)
  --coefficient S        cosine-force strength: c_ww = S / (rho0 dx^Dim) (default 1)
  --wall-ratio R         c_w,wall = R c_ww (default 0.5)
  --viscosity NU         kinematic viscosity of the rows with viscosity (default 1e-5)
  --threads N            host threads (passed to Kokkos)
  --out FILE             also write the results as JSON (FILE.json) or CSV (other names)
)";

struct FeatureOptions
{
    std::vector<int> dims;
    std::string scalar = "float";
    long size2 = 20000, size3 = 50000;
    int min_iterations = 3;
    TimingOptions timing;
    double strength = 1.0;
    double wall_ratio = 0.5;
    double viscosity = 1e-5;
    double dx = 0.01;
};

//! One row of the table: a feature set.
struct Feature
{
    std::string label;
    Model model;
    pfsph::InteractionEvaluation evaluation;
    bool viscosity;
};

const std::vector<Feature>& features()
{
    using E = pfsph::InteractionEvaluation;
    static const std::vector<Feature> f = {
        { "no viscosity", Model::base, E::per_iteration, false },
        { "viscosity (base)", Model::base, E::per_iteration, true },
        { "cosine, once per step", Model::cosine, E::once_per_step, true },
        { "cosine, per iteration", Model::cosine, E::per_iteration, true },
        { "cosine + filter, per iteration", Model::full, E::per_iteration, true } };
    return f;
}

template <int Dim, class Scalar>
Scene<Dim, Scalar> resting_block( long fluid_target, double dx )
{
    const double c =
        Dim == 2 ? std::sqrt( double( fluid_target ) ) : std::cbrt( double( fluid_target ) );
    const long n = std::max( 4L, static_cast<long>( std::lround( c ) ) );
    Scene<Dim, Scalar> s;
    s.name = "resting_block";
    s.dx = dx;
    std::array<long, 3> hi{ n, n, Dim == 3 ? n : 1 };
    s.add_fluid_block( { 0, 0, 0 }, hi );
    std::array<long, 3> tank = hi;
    tank[Dim - 1] = n + n / 2;
    s.add_container( tank, 3 );
    for ( int d = 0; d < Dim; ++d )
        s.domain_hi[d] = Scalar( double( tank[d] ) * dx );
    s.domain_hi[Dim - 1] = Scalar( 2.0 * double( n ) * dx );
    return s;
}

template <class Solver>
CaseResult run_feature( const Scene<Solver::dim, typename Solver::scalar_type>& scene,
                        const Feature& f, const FeatureOptions& o )
{
    using Scalar = typename Solver::scalar_type;
    constexpr int Dim = Solver::dim;
    pfsph::PcisphConfig<Dim, Scalar> c;
    c.spacing = Scalar( scene.dx );
    c.support_factor = Scalar( 2 );
    c.gravity = pfsph::Vec<Dim, Scalar>::zero();
    c.gravity[Dim - 1] = Scalar( -9.81 );
    c.viscosity = Scalar( f.viscosity ? o.viscosity : 0.0 );
    c.boundary_viscosity = Scalar( 0 );
    c.solid_volume = pfsph::SolidVolume::rest;
    c.density_tolerance = Scalar( 0.01 );
    c.min_iterations = o.min_iterations;
    c.max_iterations = std::max( 50, o.min_iterations );
    c.dt_max = Scalar( 0.07 * scene.dx );
    c.evaluation = f.evaluation;
    c.domain_lo = scene.domain_lo;
    c.domain_hi = scene.domain_hi;

    CaseResult r;
    r.label = f.label;
    r.model = model_name( f.model );
    MemoryTracker::reset_peaks();
    Solver s( c, water_and_wall(),
              water_wall_coefficients<Dim>( scene.dx, o.strength, o.wall_ratio ) );
    s.set_particles( scene.fluid_x, scene.fluid_v, scene.fluid_phase, scene.solid_x,
                     scene.solid_phase );
    describe_solver( s, r );
    time_steps( s, o.timing, r );
    return r;
}

template <int Dim, class Scalar, class Force, class Filter>
using SolverOf = pfsph::PcisphSolver<Dim, Scalar, Kokkos::DefaultExecutionSpace, pfsph::CubicSpline,
                                     Force, Filter>;

template <int Dim, class Scalar>
void run_dimension( const FeatureOptions& o, std::vector<CaseResult>& results )
{
    const auto scene = resting_block<Dim, Scalar>( Dim == 2 ? o.size2 : o.size3, o.dx );
    for ( const Feature& f : features() )
    {
        std::cerr << "[feature_cost] " << Dim << "D " << f.label << " (fluid "
                  << scene.fluid_x.size() << ") ..." << std::flush;
        CaseResult r;
        switch ( f.model )
        {
            case Model::base:
                r = run_feature<SolverOf<Dim, Scalar, pfsph::NoForce, pfsph::NoFilter>>( scene, f,
                                                                                         o );
                break;
            case Model::cosine:
                r = run_feature<SolverOf<Dim, Scalar, pfsph::CosineForce, pfsph::NoFilter>>( scene,
                                                                                             f, o );
                break;
            case Model::full:
                r = run_feature<
                    SolverOf<Dim, Scalar, pfsph::CosineForce, pfsph::AnisotropicFilter>>( scene, f,
                                                                                          o );
                break;
        }
        std::cerr << " " << fixed( r.step_ms.median, 2 ) << " ms/step\n";
        results.push_back( r );
    }
}

void print( const std::vector<CaseResult>& results, std::ostream& os )
{
    Table t( { "dim", "feature", "scalar", "fluid", "median ms", "mean ms", "CPU ms", "x base",
               "iters", "ms/iteration", "visits/particle-step", "G pair visits/s",
               "M fluid-steps/s", "error (mean density err)", "Kokkos MB", "load 1m" } );
    for ( const auto& r : results )
    {
        double base = 0; // the "viscosity (base)" row of the same dimension
        for ( const auto& q : results )
            if ( q.dim == r.dim && q.label == "viscosity (base)" )
                base = q.step_ms.median;
        const double iter_ms =
            r.stages.iterations > 0
                ? 1e3 * ( r.stages.predict + r.stages.density + r.stages.pressure ) /
                      double( r.stages.iterations )
                : 0;
        t.add( { std::to_string( r.dim ) + "D", r.label, r.scalar, std::to_string( r.fluid ),
                 fixed( r.step_ms.median, 2 ), fixed( r.step_ms.mean, 2 ),
                 fixed( r.cpu_ms.median, 2 ), base > 0 ? fixed( r.step_ms.median / base, 2 ) : "-",
                 fixed( r.iterations, 2 ), iter_ms > 0 ? fixed( iter_ms, 2 ) : "-",
                 fixed( r.pair_visits_per_step / double( std::max( 1L, r.fluid ) ), 0 ),
                 fixed( 1e-9 * r.pair_visits_per_s, 3 ), fixed( 1e-6 * r.particle_steps_per_s, 3 ),
                 fmt( r.density_error, 3 ) + ( r.blown_up ? " BLOWN UP" : "" ),
                 fixed( r.kokkos_peak_mb, 1 ),
                 fixed( r.load_begin[0], 2 ) + "-" + fixed( r.load_end[0], 2 ) } );
    }
    t.print( os );
    os << "\nPer-stage time, ms/step (share of the timed steps' wall time):\n";
    std::vector<std::string> h = { "dim", "feature", "timers" };
    for ( const auto& s : stage_header() )
        h.push_back( s );
    Table st( h );
    for ( const auto& r : results )
    {
        std::vector<std::string> row = { std::to_string( r.dim ) + "D", r.label, r.stage_timing };
        add_stage_columns( r, row );
        st.add( row );
    }
    st.print( os );
}

template <class Scalar>
void run_scalar( const FeatureOptions& o, std::vector<CaseResult>& results )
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
        const Options opt( argc, argv, { "help", "kernels" } );
        if ( opt.has( "help" ) )
        {
            std::cout << usage;
            return 0;
        }
        FeatureOptions o;
        for ( char ch : opt.get( "dim", "2,3" ) )
            if ( ch == '2' || ch == '3' )
                o.dims.push_back( ch - '0' );
            else if ( ch != ',' )
                throw std::invalid_argument( "--dim must be 2, 3 or 2,3" );
        o.scalar = opt.get( "scalar", o.scalar );
        if ( o.scalar != "float" && o.scalar != "double" )
            throw std::invalid_argument( "--scalar must be float or double" );
        o.size2 = opt.get_counts( "size2", { o.size2 } ).at( 0 );
        o.size3 = opt.get_counts( "size3", { o.size3 } ).at( 0 );
        o.min_iterations = static_cast<int>( opt.get_int( "min-iterations", o.min_iterations ) );
        if ( o.min_iterations < 1 )
            throw std::invalid_argument( "--min-iterations must be >= 1" );
        o.timing.warmup = static_cast<int>( opt.get_int( "warmup", 10 ) );
        o.timing.steps = static_cast<int>( opt.get_int( "steps", 30 ) );
        o.timing.stage_timing = opt.get( "stage-timing", default_stage_timing() );
        o.timing.kernels = opt.has( "kernels" );
        if ( o.timing.stage_timing != "inline" && o.timing.stage_timing != "separate" &&
             o.timing.stage_timing != "off" )
            throw std::invalid_argument( "--stage-timing must be inline, separate or off" );
        if ( o.timing.steps < 1 || o.timing.warmup < 0 )
            throw std::invalid_argument( "need --steps >= 1 and --warmup >= 0" );
        o.strength = opt.get_double( "coefficient", o.strength );
        o.wall_ratio = opt.get_double( "wall-ratio", o.wall_ratio );
        o.viscosity = opt.get_double( "viscosity", o.viscosity );
        const std::string out = opt.get( "out", "" );
        opt.get( "threads", "" );
        opt.check_all_used();

        const Machine m = Machine::describe();
        m.print( std::cout );
        std::cout << "# resting block in an open tank, dx = " << o.dx
                  << " m, dt_max = 0.07 dx, cubic spline h = 2 dx, min_iterations "
                  << o.min_iterations << ", cosine strength " << fmt( o.strength ) << " (wall x"
                  << fmt( o.wall_ratio ) << ")\n\n";
        std::vector<CaseResult> results;
        if ( o.scalar == "float" )
            run_scalar<float>( o, results );
        else
            run_scalar<double>( o, results );
        std::cout << "Feature cost: " << o.timing.warmup << " warm-up + " << o.timing.steps
                  << " measured steps; x base = median / median of the viscosity (base) row; "
                     "error = mean density error (placeholder until the Laplace test)\n";
        print( results, std::cout );
        print_kernels( results, std::cout );
        if ( !out.empty() )
        {
            write_results( out, "feature_cost", m, command_line( argc, argv ), results );
            std::cout << "\nwrote " << out << "\n";
        }
    }
    catch ( const std::exception& e )
    {
        std::cerr << "feature_cost: " << e.what() << "\n";
        return 2;
    }
    return 0;
}
