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
//! The goal's period is T_fit: a damped cosine plus offset fitted to D(t) over the whole record
//! (peaks and crossings of a signal damped by half per period scatter by a few per cent). The
//! program also measures the relaxed drop's own tension sigma_own (the mechanical pressure of
//! r < R/2 over the last capillary time of the relaxation, times R: examples/2d/laplace's
//! measure) and prints the period against T(sigma_own) beside T(sigma_eff). KE/KE_mode: the
//! kinetic energy (rigid motion removed) over that of the mode-2 flows eps_dot (x, -y) and
//! (y, x) fitted to the velocities, at the zero crossings of D: 1 for the theory's potential
//! flow; above 1 the particles carry kinetic energy outside the mode (extra inertia: the period
//! grows as its square root). rest_ext/mode: the kinetic energy outside the mode at the extremes
//! of D over the mode's at the crossings (noise that does not follow the mode); sqrt(M_eff / M)
//! = sqrt(KE/KE_mode - rest_ext/mode), the period's factor from the part that does.
//!
//! Usage: oscillating_drop [--radii 5,7.07,10] [--eps 0.05] [--oh 0.01] [--periods 3]
//!                         [--sigma-eff 1.0] [--once] [--force cosine|akinci]
//!                         [--support 2] [--kernel cubic|wendland] [--trace]
//!                         [--shift D] [--shift-v] [--k K]
//!                         [--tolerance 0.01] [--min-iterations 2] (PCISPH, after the relaxation
//!                         too)
//!                         [--dt-max 0.01] (the step's upper bound in capillary times)
//!                         [--pair-safety 0.4] (PcisphConfig::pair_force_safety)
//!                         [--jitter a --seed n] (start: the square moved by up to a dx at random)
//!                         [--start stretch|velocity] (released stretched, or round with the
//!                         mode-2 strain rate eps omega (x, -y))
//!                         [--hexagonal] (relaxed from a hexagonal disc instead of the square)
//!                         [--energy-every 5] (steps between cohesion-energy samples; 0: none)
//! sigma_E / sigma, M / M_flow, T_osc / T_sigma: the mode as an oscillator in eps = D / 2. The
//! stiffness comes from the cohesion energy's swing (PcisphSolver::interaction_energy; the
//! pressure, a constraint on the density, does no work),
//! the mass from the kinetic energy and dD/dt at the crossings; T_osc = 2 pi sqrt(M / K) against
//! the theory's K = 3 pi sigma R, M = rho pi R^4 / 2 says whether a long period is a weak
//! restoring energy (sigma_E < sigma) or extra inertia (M > M_flow).
//! --shift D turns on particle shifting (PcisphConfig::particle_shifting) in both phases,
//! --shift-v its velocity correction.
//! --k sets the interaction radius factor (0: the default (80/30)^(1/2)).
//! --support sets h / dx (lambda from measured_lambda_table where kernel, k and h / dx match an
//! entry, else the mean field times the default-setting ratio).

#include "../surface_tension_common.hpp"

#include <pfsph/kernels/wendland.hpp>

#include <Kokkos_Core.hpp>

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace
{

using V = pfsph::Vec<2, double>;

constexpr double design_sigma = 0.07; //!< N/m

//! --pair-safety, defaulting to the solver's own default
double pair_safety( const st::Options& o )
{
    return o.number( "--pair-safety",
                     double( pfsph::PcisphConfig<2, double>{}.pair_force_safety ) );
}

//! Least-squares fit of D(t) = e^(-g t) (a cos(w t) + b sin(w t)) + c: for each (w, g) of a
//! grid the linear part (a, b, c) is exact (3 x 3 normal equations); the grid is refined three
//! times around its best point. Uses the whole record, so a frozen offset (c) and the damping
//! (g) do not bias the period the way single peaks or zero crossings do.
struct DampedFit
{
    double omega = 0, decay = 0;
};

DampedFit fit_damped_cosine( const std::vector<double>& t, const std::vector<double>& d,
                             double omega_guess )
{
    auto residual = [&]( double w, double g ) {
        double m[3][3] = {}, r[3] = {};
        for ( std::size_t i = 0; i < t.size(); ++i )
        {
            const double e = std::exp( -g * t[i] );
            const double f[3] = { e * std::cos( w * t[i] ), e * std::sin( w * t[i] ), 1.0 };
            for ( int p = 0; p < 3; ++p )
            {
                r[p] += f[p] * d[i];
                for ( int q = 0; q < 3; ++q )
                    m[p][q] += f[p] * f[q];
            }
        }
        // Cramer's rule on the symmetric 3 x 3 system
        auto det = []( const double a[3][3] ) {
            return a[0][0] * ( a[1][1] * a[2][2] - a[1][2] * a[2][1] ) -
                   a[0][1] * ( a[1][0] * a[2][2] - a[1][2] * a[2][0] ) +
                   a[0][2] * ( a[1][0] * a[2][1] - a[1][1] * a[2][0] );
        };
        const double dm = det( m );
        if ( !( std::fabs( dm ) > 0 ) )
            return 1e300;
        double x[3];
        for ( int k = 0; k < 3; ++k )
        {
            double a[3][3];
            for ( int p = 0; p < 3; ++p )
                for ( int q = 0; q < 3; ++q )
                    a[p][q] = q == k ? r[p] : m[p][q];
            x[k] = det( a ) / dm;
        }
        double sum = 0;
        for ( std::size_t i = 0; i < t.size(); ++i )
        {
            const double e = std::exp( -g * t[i] );
            const double model =
                e * ( x[0] * std::cos( w * t[i] ) + x[1] * std::sin( w * t[i] ) ) + x[2];
            sum += ( d[i] - model ) * ( d[i] - model );
        }
        return sum;
    };
    DampedFit best;
    double w_lo = 0.5 * omega_guess, w_hi = 1.6 * omega_guess;
    double g_lo = 0.0, g_hi = 0.6 * omega_guess;
    double best_sum = 1e300;
    for ( int round = 0; round < 4; ++round )
    {
        const int nw = 48, ng = 24;
        for ( int a = 0; a <= nw; ++a )
            for ( int b = 0; b <= ng; ++b )
            {
                const double w = w_lo + ( w_hi - w_lo ) * a / nw;
                const double g = g_lo + ( g_hi - g_lo ) * b / ng;
                const double sum = residual( w, g );
                if ( sum < best_sum )
                {
                    best_sum = sum;
                    best.omega = w;
                    best.decay = g;
                }
            }
        const double dw = 2 * ( w_hi - w_lo ) / nw, dg = 2 * ( g_hi - g_lo ) / ng;
        w_lo = best.omega - dw;
        w_hi = best.omega + dw;
        g_lo = std::max( 0.0, best.decay - dg );
        g_hi = best.decay + dg;
    }
    return best;
}

struct Result
{
    double R = 0, period_ke = 0, period_shape = 0, period_fit = 0, fit_decay = 0;
    double analytic = 0, amplitude_decay = 0;
    double sigma_own = 0; //!< the relaxed drop's Laplace tension (mechanical pressure x R)
    //! kinetic energy over that of the mode-2 flows eps_dot (x, -y) and (y, x) fitted to the
    //! velocities, at the zero crossings of D (mean): 1 for the potential flow of the theory
    double ke_over_mode = 0;
    //! kinetic energy outside the mode at the extremes of D (where the mode's is near zero),
    //! over the mode's at the crossings: the part of KE/KE_mode - 1 that does not follow the mode
    double rest_at_extremes = 0;
    //! the mode as an oscillator in eps = D / 2: stiffness K = 2 dU / eps^2 from the cohesion
    //! energy's swing between the crossings and the extremes of D, over the theory's
    //! 3 pi sigma R (surface energy 1.5 pi sigma R eps^2); mass M = 2 KE / eps_dot^2 at the
    //! crossings over the potential flow's rho pi R^4 / 2. T = 2 pi sqrt(M / K).
    double sigma_energy = 0, mass_ratio = 0;
    //! the relaxed drop's cohesion energy (mean over its last capillary time): over several
    //! radii U = u_bulk N + sigma_U 2 pi R gives the static energy-route tension
    double relaxed_energy = 0;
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
    const double rho = 1000, sigma = design_sigma, dx = 1e-4;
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
        cfg.dt_max = o.number( "--dt-max", 1e-2 ) * tc;
        cfg.pair_force_safety = pair_safety( o );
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
        if ( o.has( "--hexagonal" ) ) // a disc cut from a hexagonal lattice of the same density
            x = st::hexagonal_disc<double>( x.size(), dx );
        if ( const double a = o.number( "--jitter", 0.0 ); a > 0 )
            st::jitter( x, a * dx, static_cast<unsigned>( o.number( "--seed", 1 ) ) );
        relax.set_particles( x, std::vector<V>( x.size(), V::zero() ),
                             std::vector<int>( x.size(), 0 ) );
        out.particles = static_cast<int>( x.size() );
    }
    double own_sum = 0, own_weight = 0;
    const double mass = rho * double( relax.rest_volume() );
    const int energy_every = static_cast<int>( o.number( "--energy-every", 5 ) );
    double relaxed_sum = 0;
    int relaxed_count = 0;
    while ( relax.time() < 3.0 * tc )
    {
        ++out.steps;
        const pfsph::StepReport report = relax.step();
        if ( report.status != pfsph::StepReport::Status::ok )
        {
            out.blown_up = true;
            return out;
        }
        // the relaxed drop's own tension: the dt-weighted mean mechanical pressure of r < R/2
        // over the last capillary time, times R (the Laplace measure of examples/2d/laplace)
        if ( relax.time() > 2.0 * tc )
        {
            const auto sn = st::snapshot( relax );
            const auto m = st::measure_drop( sn, R );
            const auto mp = st::mechanical_pressure( relax, sn, m.centre, 0.5 * R, c_aa, rho );
            own_sum += report.dt * ( mp[0] + mp[1] );
            own_weight += report.dt;
            if ( energy_every > 0 && out.steps % energy_every == 0 )
            {
                relaxed_sum += relax.interaction_energy();
                ++relaxed_count;
            }
        }
    }
    out.sigma_own = own_weight > 0 ? own_sum / own_weight * R : 0.0;
    out.relaxed_energy = relaxed_count > 0 ? relaxed_sum / relaxed_count : 0.0;
    // 2. stretch (area-preserving) and release at rest, or (--start velocity) give the circle
    // the mode-2 strain rate eps omega (x, -y) (divergence-free; no initial lattice strain)
    auto s = st::snapshot( relax );
    const auto m0 = st::measure_drop( s, R );
    const double eps = o.number( "--eps", 0.05 );
    const double omega = std::sqrt( 6.0 * sigma / ( rho * R * R * R ) );
    const bool velocity_start = o.text( "--start", "stretch" ) == "velocity";
    std::vector<V> v0( s.x.size(), V::zero() );
    for ( std::size_t i = 0; i < s.x.size(); ++i )
    {
        auto& p = s.x[i];
        if ( velocity_start )
            v0[i] = V{
                { eps * omega * ( p[0] - m0.centre[0] ), -eps * omega * ( p[1] - m0.centre[1] ) } };
        else
        {
            p[0] = m0.centre[0] + ( p[0] - m0.centre[0] ) * ( 1 + eps );
            p[1] = m0.centre[1] + ( p[1] - m0.centre[1] ) / ( 1 + eps );
        }
    }
    Solver solver( config( o.number( "--oh", 0.01 ) ), phases, c );
    solver.set_particles( s.x, v0, std::vector<int>( s.x.size(), 0 ) );
    out.analytic = 2 * pfsph::pi<double> / omega;
    const double t_end = o.number( "--periods", 3.0 ) * out.analytic;
    std::vector<double> t, ke, def, ke_mode;
    std::vector<double> t_energy, u_energy;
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
        // the velocity field's mode-2 part: least squares of v - v_mean on a (x, -y) + b (y, x)
        // (orthogonal fields of equal norm sum r^2), and the kinetic energy without rigid motion
        double vx_mean = 0, vy_mean = 0;
        for ( const auto& v : sn.v )
        {
            vx_mean += v[0] / double( sn.v.size() );
            vy_mean += v[1] / double( sn.v.size() );
        }
        double proj_a = 0, proj_b = 0, r2 = 0, relative = 0;
        for ( std::size_t i = 0; i < sn.x.size(); ++i )
        {
            const double x = sn.x[i][0] - m.centre[0], y = sn.x[i][1] - m.centre[1];
            const double vx = sn.v[i][0] - vx_mean, vy = sn.v[i][1] - vy_mean;
            ixx += x * x;
            iyy += y * y;
            proj_a += vx * x - vy * y;
            proj_b += vx * y + vy * x;
            r2 += x * x + y * y;
            relative += 0.5 * ( vx * vx + vy * vy );
        }
        ke_mode.push_back( r2 > 0 ? 0.5 * ( proj_a * proj_a + proj_b * proj_b ) / r2 : 0.0 );
        if ( energy_every > 0 && out.steps % energy_every == 0 )
        {
            t_energy.push_back( solver.time() );
            u_energy.push_back( solver.interaction_energy() );
        }
        t.push_back( solver.time() );
        ke.push_back( relative );
        def.push_back( ( ixx - iyy ) / ( ixx + iyy ) );
        if ( o.has( "--trace" ) && out.steps % 50 == 0 )
            std::printf( "  trace t/T_sigma %.4f D %.5f KE %.6g KE_mode %.6g U %.8g\n",
                         solver.time() / out.analytic, def.back(), mass * ke.back(),
                         mass * ke_mode.back(), solver.interaction_energy() );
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
    // the first sample at or after each crossing (t.size() when there is none)
    std::vector<std::size_t> at_cross( cross.size() );
    for ( std::size_t c = 0; c < cross.size(); ++c )
        at_cross[c] = static_cast<std::size_t>( std::lower_bound( t.begin(), t.end(), cross[c] ) -
                                                t.begin() );
    // the sample of largest |D| between consecutive crossings (t.size() when there is none)
    std::vector<std::size_t> extreme( cross.empty() ? 0 : cross.size() - 1, t.size() );
    for ( std::size_t c = 0; c + 1 < cross.size(); ++c )
    {
        double most = -1;
        for ( std::size_t i = 0; i < t.size(); ++i )
            if ( t[i] > cross[c] && t[i] < cross[c + 1] && std::fabs( def[i] ) > most )
                most = std::fabs( def[i] ), extreme[c] = i;
    }
    {
        // KE / KE_mode at the sample nearest each zero crossing (where the mode's KE peaks)
        double sum = 0, mode = 0; // mode: the mean KE_mode at the crossings
        int used = 0;
        for ( const std::size_t i : at_cross )
        {
            if ( i >= t.size() )
                continue;
            mode += ke_mode[i] / double( cross.size() );
            if ( ke_mode[i] > 0 )
            {
                sum += ke[i] / ke_mode[i];
                ++used;
            }
        }
        out.ke_over_mode = used > 0 ? sum / used : 0.0;
        double rest = 0;
        int extremes = 0;
        for ( const std::size_t best : extreme )
            if ( best < t.size() )
            {
                rest += ke[best] - ke_mode[best];
                ++extremes;
            }
        out.rest_at_extremes = extremes > 0 && mode > 0 ? rest / extremes / mode : 0.0;
    }
    if ( t_energy.size() > 2 && cross.size() >= 2 )
    {
        // U at the sample nearest a time; eps and eps_dot from D (eps = D / 2)
        auto u_at = [&]( double time ) {
            const auto it = std::lower_bound( t_energy.begin(), t_energy.end(), time );
            std::size_t i = static_cast<std::size_t>( it - t_energy.begin() );
            if ( i >= t_energy.size() )
                i = t_energy.size() - 1;
            if ( i > 0 && time - t_energy[i - 1] < t_energy[i] - time )
                --i;
            return u_energy[i];
        };
        double stiffness = 0, inertia = 0;
        int ks = 0, ms = 0;
        for ( std::size_t c = 0; c < extreme.size(); ++c )
        {
            const std::size_t best = extreme[c];
            if ( best >= t.size() || def[best] == 0 )
                continue;
            const double most = std::fabs( def[best] );
            // the extreme's U against the mean of the two crossings around it (a linear drift of
            // the packing's energy cancels)
            const double du = u_at( t[best] ) - 0.5 * ( u_at( cross[c] ) + u_at( cross[c + 1] ) );
            const double e = 0.5 * most;
            stiffness += 2 * du / ( e * e );
            ++ks;
        }
        for ( const std::size_t i : at_cross )
        {
            if ( i < 1 || i + 1 >= t.size() )
                continue;
            const double rate = 0.5 * ( def[i + 1] - def[i - 1] ) / ( t[i + 1] - t[i - 1] );
            if ( rate != 0 )
            {
                inertia += 2 * mass * ke[i] / ( rate * rate );
                ++ms;
            }
        }
        if ( ks > 0 && ms > 0 )
        {
            // per unit length in 2D: rho is per area, sigma per length
            out.sigma_energy = stiffness / ks / ( 3 * pfsph::pi<double> * R );
            out.mass_ratio = inertia / ms / ( rho * pfsph::pi<double> * R * R * R * R / 2 );
        }
    }
    out.ke_peaks = static_cast<int>( peaks.size() );
    out.crossings = static_cast<int>( cross.size() );
    if ( peaks.size() >= 2 )
        out.period_ke = 2.0 * ( peaks.back() - peaks.front() ) / double( peaks.size() - 1 );
    if ( cross.size() >= 2 )
        out.period_shape = 2.0 * ( cross.back() - cross.front() ) / double( cross.size() - 1 );
    {
        // the fit over every 4th sample (thousands of steps per period)
        std::vector<double> ts, ds;
        for ( std::size_t i = 0; i < t.size(); i += 4 )
        {
            ts.push_back( t[i] - t.front() );
            ds.push_back( def[i] );
        }
        const DampedFit f = fit_damped_cosine( ts, ds, 2 * pfsph::pi<double> / out.analytic );
        out.period_fit = 2 * pfsph::pi<double> / f.omega;
        out.fit_decay = f.decay * out.analytic; // e-folds per analytic period
    }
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
    const std::string start = o.text( "--start", "stretch" );
    if ( start != "stretch" && start != "velocity" )
        throw std::invalid_argument( "--start must be stretch or velocity, got " + start );
    std::printf(
        "# 2D oscillating drop n = 2, force %s, kernel %s, k = %g (0: default), h = %g dx, double, "
        "%s, "
        "eps = %g, Oh = %g, sigma = 0.07, rho = 1000; sigma_eff / sigma = %g for the second "
        "analytic period; shifting D = %g%s; pair-force dt safety %g\n",
        force.c_str(), o.text( "--kernel", "cubic" ).c_str(), o.number( "--k", 0.0 ),
        o.number( "--support", 2.0 ), o.has( "--once" ) ? "once_per_step" : "per_iteration",
        o.number( "--eps", 0.05 ), o.number( "--oh", 0.01 ), ratio, o.number( "--shift", 0.0 ),
        o.has( "--shift-v" ) ? " with velocity correction" : "", pair_safety( o ) );
    std::printf( "# T_fit: damped cosine fitted to the deformation over the whole record (the "
                 "goal's measure); T_ke: KE peaks; T_shape: zero crossings of D\n" );
    std::printf(
        "#  R/H   R/dx      N  T_fit/T_sigma  T_fit/T_eff  err[%%]  decay/T  sigma_own/sigma  "
        "T_fit/T_own  KE/KE_mode  rest_ext/mode  sqrt(M_eff/M)  T_fit/T_sigma/sqrt(M_eff/M)  "
        "T_ke/T_sigma  T_shape/T_sigma  KE_peaks  D_last/D_first  steps  "
        "wall[s]  sigma_E/sigma  M/M_flow  T_osc/T_sigma\n" );
    int met = 0, total = 0;
    std::vector<double> fit_x, fit_y; // 2 pi R / N and U / N of the relaxed drops
    for ( double rH : radii )
    {
        const bool wendland = o.text( "--kernel", "cubic" ) == "wendland";
        const Result r = force == "akinci"
                             ? ( wendland ? run<pfsph::AkinciForce, pfsph::WendlandC2>( rH, o )
                                          : run<pfsph::AkinciForce>( rH, o ) )
                             : ( wendland ? run<pfsph::CosineForce, pfsph::WendlandC2>( rH, o )
                                          : run<pfsph::CosineForce>( rH, o ) );
        const double t_eff = r.analytic / std::sqrt( ratio );
        const double err = 100 * ( r.period_fit / t_eff - 1 );
        const double own = r.sigma_own / design_sigma;
        // the kinetic energy outside the mode that rises and falls with it is extra inertia:
        // M_eff / M = 1 + (KE / KE_mode - 1 at the crossings) - (the same at the extremes)
        const double inertia = std::sqrt( std::max( 1e-12, r.ke_over_mode - r.rest_at_extremes ) );
        std::printf(
            "%6.2f %6.1f %6d %14.4f %12.4f %7.2f %8.3f %16.4f %12.4f %11.4f %14.4f %14.4f "
            "%27.4f %13.4f "
            "%16.4f %9d %15.3f %6lld %8.1f %14.4f %9.4f %14.4f %s\n",
            rH, r.R / 1e-4, r.particles, r.period_fit / r.analytic, r.period_fit / t_eff, err,
            r.fit_decay, own, r.period_fit / r.analytic * std::sqrt( own ), r.ke_over_mode,
            r.rest_at_extremes, inertia, r.period_fit / r.analytic / inertia,
            r.period_ke / r.analytic, r.period_shape / r.analytic, r.ke_peaks, r.amplitude_decay,
            r.steps, r.wall, r.sigma_energy / design_sigma, r.mass_ratio,
            r.sigma_energy > 0 ? std::sqrt( r.mass_ratio / ( r.sigma_energy / design_sigma ) )
                               : 0.0,
            r.blown_up ? "BLOWN UP" : "" );
        std::fflush( stdout );
        if ( r.relaxed_energy != 0 && !r.blown_up )
        {
            fit_x.push_back( 2 * pfsph::pi<double> * r.R / r.particles );
            fit_y.push_back( r.relaxed_energy / r.particles );
        }
        ++total;
        met += ( !r.blown_up && std::fabs( err ) < 3.0 ) ? 1 : 0;
    }
    std::printf( "# goal |T_fit / T(sigma_eff) - 1| < 3 %%: met for %d of %d radii\n", met, total );
    if ( fit_x.size() >= 2 )
    {
        // least squares U / N = u_bulk + sigma_U (2 pi R / N) over the relaxed drops
        const auto line = st::fit_line( fit_x, fit_y );
        const double bulk = line[0], slope = line[1];
        std::printf( "# relaxed drops, U / N = u_bulk + sigma_U 2 pi R / N over %d radii: "
                     "sigma_U / sigma = %.4f, u_bulk = %.6g J/m per particle\n",
                     static_cast<int>( fit_x.size() ), slope / design_sigma, bulk );
        // per drop: sigma_U from this drop against the line's u_bulk
        for ( std::size_t i = 0; i < fit_x.size(); ++i )
            std::printf( "#   2 pi R / N = %.4e: U / N = %.8g, (U / N - u_bulk) / (2 pi R / N) / "
                         "sigma = %.4f\n",
                         fit_x[i], fit_y[i], ( fit_y[i] - bulk ) / fit_x[i] / design_sigma );
    }
    return 0;
}
