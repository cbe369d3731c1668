//! 2D oscillating drop, mode n = 2, in void (VALIDATION.md item 6): omega^2 = (n^3 - n) sigma /
//! (rho R^3). A square relaxes to a circle (Oh = 0.1), is stretched area-preservingly
//! (x (1 + eps), y / (1 + eps), r(theta) ~ R (1 + eps cos 2 theta)) and released at low
//! viscosity. The period comes from the kinetic energy (it oscillates at twice the shape
//! frequency: KE maxima are half a period apart) and, as a cross-check, from the zero crossings
//! of the deformation D = (Ixx - Iyy) / (Ixx + Iyy). Compared with the analytic period for the
//! designed sigma (c from the calibrated lambda) and for sigma_eff = ratio * sigma (--sigma-eff,
//! the Laplace fit of examples/2d/laplace.cpp at this R/H). Cosine force, default k, h = 2 dx,
//! double precision. The viscous shift of the frequency, 1 - sqrt(1 - (gamma/omega)^2) with
//! gamma = 4 nu / R^2 (2D, n = 2), is below 0.1 % at Oh = 0.01.
//!
//! Usage: oscillating_drop [--radii 5,7.07,10] [--eps 0.05] [--oh 0.01] [--periods 3]
//!                         [--sigma-eff 1.0] [--once] [--force cosine|akinci]
//!                         [--support 2] [--kernel cubic|wendland] [--trace]
//!                         [--shift D] [--shift-v] [--k K]
//!                         [--tolerance 0.01] [--min-iterations 2] (PCISPH, after the relaxation too)
//! --shift D turns on particle shifting (PcisphConfig::particle_shifting) in both phases,
//! --shift-v its velocity correction.
//! --k sets the interaction radius factor (0: the default (80/30)^(1/2)).
//! --support sets h / dx (lambda from measured_lambda_table where kernel, k and h / dx match an
//! entry, else the mean field times the default-setting ratio).

#include "../surface_tension_common.hpp"

#include <pfsph/kernels/wendland.hpp>

#include <Kokkos_Core.hpp>

#include <cstdio>
#include <string>

namespace
{

using V = pfsph::Vec<2, double>;

struct Result
{
    double R = 0, period_ke = 0, period_shape = 0, analytic = 0, amplitude_decay = 0;
    int particles = 0, ke_peaks = 0, crossings = 0;
    long long steps = 0;
    double wall = 0;
    bool blown_up = false;
};

template <class Force, template <int, class> class Kernel = pfsph::CubicSpline>
Result run( double r_over_H, const st::Options& o )
{
    using Solver = pfsph::PcisphSolver<2, double, Kokkos::DefaultExecutionSpace, Kernel, Force>;
    Result out;
    const double rho = 1000, sigma = 0.07, dx = 1e-4;
    const double support = o.number( "--support", 2.0 );
    const pfsph::SurfaceTensionModel model( 2, pfsph::force_shape_of<Force>::value, dx,
                                            o.number( "--k", 0.0 ), support, false,
                                            pfsph::kernel_shape_of<Kernel>::value );
    const double c_aa = model.cohesion_for( sigma, rho );
    const int n = static_cast<int>( std::lround( std::sqrt( pfsph::pi<double> ) * r_over_H *
                                                 model.interaction_radius() / dx ) );
    const double R = n * dx / std::sqrt( pfsph::pi<double> );
    out.R = R;
    const double tc = std::sqrt( rho * R * R * R / sigma );
    pfsph::CoefficientMatrix c( 1 );
    c.set( 0, 0, c_aa );
    std::vector<pfsph::Phase> phases{ { "liquid", true, rho } };
    auto config = [&]( double oh ) {
        pfsph::PcisphConfig<2, double> cfg;
        cfg.spacing = dx;
        cfg.support_factor = support;
        cfg.interaction_radius_factor = model.k();
        cfg.viscosity = oh * std::sqrt( sigma * R / rho );
        // the solver bounds dt by the pair forces and the viscosity itself
        cfg.dt_max = 1e-2 * tc;
        if ( o.has( "--once" ) )
            cfg.evaluation = pfsph::InteractionEvaluation::once_per_step;
        cfg.density_tolerance = o.number( "--tolerance", 0.01 );
        cfg.min_iterations = static_cast<int>( o.number( "--min-iterations", 2 ) );
        cfg.particle_shifting = o.number( "--shift", 0.0 );
        cfg.shifting_velocity_correction = o.has( "--shift-v" );
        cfg.domain_lo = V{ { -3 * R, -3 * R } };
        cfg.domain_hi = V{ { 3 * R, 3 * R } };
        return cfg;
    };
    st::Clock clock;
    // 1. relax a square to a circle
    Solver relax( config( 0.1 ), phases, c );
    {
        const int counts[3] = { n, n, 1 };
        const double centre[3] = { 0, 0, 0 };
        auto x = st::block<2, double>( counts, dx, centre );
        relax.set_particles( x, std::vector<V>( x.size(), V::zero() ),
                             std::vector<int>( x.size(), 0 ) );
        out.particles = static_cast<int>( x.size() );
    }
    while ( relax.time() < 3.0 * tc )
    {
        ++out.steps;
        if ( relax.step().status != pfsph::StepReport::Status::ok )
        {
            out.blown_up = true;
            return out;
        }
    }
    // 2. stretch (area-preserving), release at rest at low viscosity
    auto s = st::snapshot( relax );
    const auto m0 = st::measure_drop( s, R );
    const double eps = o.number( "--eps", 0.05 );
    for ( auto& p : s.x )
    {
        p[0] = m0.centre[0] + ( p[0] - m0.centre[0] ) * ( 1 + eps );
        p[1] = m0.centre[1] + ( p[1] - m0.centre[1] ) / ( 1 + eps );
    }
    Solver solver( config( o.number( "--oh", 0.01 ) ), phases, c );
    solver.set_particles( s.x, std::vector<V>( s.x.size(), V::zero() ),
                          std::vector<int>( s.x.size(), 0 ) );
    const double omega = std::sqrt( 6.0 * sigma / ( rho * R * R * R ) );
    out.analytic = 2 * pfsph::pi<double> / omega;
    const double t_end = o.number( "--periods", 3.0 ) * out.analytic;
    std::vector<double> t, ke, def;
    while ( solver.time() < t_end )
    {
        ++out.steps;
        if ( solver.step().status != pfsph::StepReport::Status::ok )
        {
            out.blown_up = true;
            return out;
        }
        const auto sn = st::snapshot( solver );
        const auto m = st::measure_drop( sn, R );
        double ixx = 0, iyy = 0;
        for ( const auto& p : sn.x )
        {
            ixx += ( p[0] - m.centre[0] ) * ( p[0] - m.centre[0] );
            iyy += ( p[1] - m.centre[1] ) * ( p[1] - m.centre[1] );
        }
        t.push_back( solver.time() );
        ke.push_back( m.kinetic );
        def.push_back( ( ixx - iyy ) / ( ixx + iyy ) );
        if ( o.has( "--trace" ) && out.steps % 50 == 0 )
            std::printf( "  trace t/T_sigma %.4f D %.5f KE %.4g\n", solver.time() / out.analytic,
                         def.back(), m.kinetic );
    }
    out.wall = clock.seconds();
    // KE maxima (parabolic refinement), skipping the first quarter period
    std::vector<double> peaks, cross;
    for ( std::size_t i = 1; i + 1 < t.size(); ++i )
        if ( ke[i] > ke[i - 1] && ke[i] >= ke[i + 1] && t[i] > 0.15 * out.analytic )
        {
            // ignore small wiggles: a peak must be the largest within an eighth of a period
            bool largest = true;
            for ( std::size_t j = 0; j < t.size(); ++j )
                if ( std::fabs( t[j] - t[i] ) < out.analytic / 8 && ke[j] > ke[i] )
                    largest = false;
            if ( !largest )
                continue;
            const double a = ke[i - 1], b = ke[i], cc = ke[i + 1];
            const double den = a - 2 * b + cc;
            const double shift = den != 0 ? 0.5 * ( a - cc ) / den : 0.0;
            peaks.push_back( t[i] + shift * ( t[i + 1] - t[i - 1] ) / 2 );
        }
    for ( std::size_t i = 1; i < t.size(); ++i )
        if ( ( def[i - 1] > 0 ) != ( def[i] > 0 ) )
            cross.push_back( t[i - 1] +
                             ( t[i] - t[i - 1] ) * def[i - 1] / ( def[i - 1] - def[i] ) );
    out.ke_peaks = static_cast<int>( peaks.size() );
    out.crossings = static_cast<int>( cross.size() );
    if ( peaks.size() >= 2 )
        out.period_ke = 2.0 * ( peaks.back() - peaks.front() ) / double( peaks.size() - 1 );
    if ( cross.size() >= 2 )
        out.period_shape = 2.0 * ( cross.back() - cross.front() ) / double( cross.size() - 1 );
    // decay of the deformation amplitude over the run (max |D| in the first and last period)
    double first = 0, last = 0;
    for ( std::size_t i = 0; i < t.size(); ++i )
    {
        if ( t[i] < out.analytic )
            first = std::max( first, std::fabs( def[i] ) );
        if ( t[i] > t_end - out.analytic )
            last = std::max( last, std::fabs( def[i] ) );
    }
    out.amplitude_decay = first > 0 ? last / first : 0;
    return out;
}

} // namespace

int main( int argc, char** argv )
{
    Kokkos::ScopeGuard guard( argc, argv );
    const st::Options o{ argc, argv };
    const auto radii = o.numbers( "--radii", "5,7.07,10" );
    const double ratio = o.number( "--sigma-eff", 1.0 );
    const std::string force = o.text( "--force", "cosine" );
    std::printf(
        "# 2D oscillating drop n = 2, force %s, kernel %s, k = %g (0: default), h = %g dx, double, "
        "%s, "
        "eps = %g, Oh = %g, sigma = 0.07, rho = 1000; sigma_eff / sigma = %g for the second "
        "analytic period; shifting D = %g%s\n",
        force.c_str(), o.text( "--kernel", "cubic" ).c_str(), o.number( "--k", 0.0 ),
        o.number( "--support", 2.0 ), o.has( "--once" ) ? "once_per_step" : "per_iteration",
        o.number( "--eps", 0.05 ), o.number( "--oh", 0.01 ), ratio, o.number( "--shift", 0.0 ),
        o.has( "--shift-v" ) ? " with velocity correction" : "" );
    std::printf(
        "#  R/H   R/dx      N  T_ke/T_sigma  err[%%]  T_ke/T_eff  err[%%]  T_shape/T_sigma  "
        "KE_peaks  D_last/D_first  steps  wall[s]\n" );
    int met = 0, total = 0;
    for ( double rH : radii )
    {
        const bool wendland = o.text( "--kernel", "cubic" ) == "wendland";
        const Result r = force == "akinci"
                             ? ( wendland ? run<pfsph::AkinciForce, pfsph::WendlandC2>( rH, o )
                                          : run<pfsph::AkinciForce>( rH, o ) )
                             : ( wendland ? run<pfsph::CosineForce, pfsph::WendlandC2>( rH, o )
                                          : run<pfsph::CosineForce>( rH, o ) );
        const double t_eff = r.analytic / std::sqrt( ratio );
        const double e1 = 100 * ( r.period_ke / r.analytic - 1 );
        const double e2 = 100 * ( r.period_ke / t_eff - 1 );
        std::printf( "%6.2f %6.1f %6d %13.4f %7.2f %11.4f %7.2f %16.4f %9d %15.3f %6lld %8.1f %s\n",
                     rH, r.R / 1e-4, r.particles, r.period_ke / r.analytic, e1, r.period_ke / t_eff,
                     e2, r.period_shape / r.analytic, r.ke_peaks, r.amplitude_decay, r.steps,
                     r.wall, r.blown_up ? "BLOWN UP" : "" );
        std::fflush( stdout );
        ++total;
        met += ( !r.blown_up && std::fabs( e2 ) < 3.0 ) ? 1 : 0;
    }
    std::printf( "# goal |T_ke / T(sigma_eff) - 1| < 3 %%: met for %d of %d radii\n", met, total );
    return 0;
}
