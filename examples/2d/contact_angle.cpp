//! 2D static contact angle (VALIDATION.md item 7): a drop of fluid a in void on a flat wall,
//! no gravity. The adhesion c_wa comes from the setting's measured map or Eq. (21) (c_wa = c_aa
//! (1 + cos theta) / 2; see --eq21 below); the angle is measured from the cap,
//! tan(theta / 2) = height / base half-width, averaged over the last third of the run, and
//! (theta_fit) from a circle fitted to the outline above y = 2 dx (fitted_angle), and
//! (theta_fit_H) from the outline above y = H, the wall's force range: the macroscopic angle,
//! away from the layers the wall potential shapes (a foot or precursor film).
//!
//! Wall: a half-space of solid particles on the fluid's lattice (top layer dx below the first
//! fluid layer, wall surface y = 0 midway), max(3, ceil(H / dx)) layers, SolidVolume::rest
//! (V_b = V0): the wall calibration.hpp assumes (3 layers reach deeper than H = 3.27 dx below
//! the first fluid layer at the defaults). Cosine force (--force akinci), k and h = 2 dx by default
//! (--k,
//! --support), double precision, free slip at the wall.
//!
//! Usage: contact_angle [--angles 30,60,90,120,150] [--n 20,30] [--tc 12] [--oh 0.1] [--once]
//!                      [--kernel cubic|wendland] [--anneal 0] [--shift D] [--shift-v]
//!                      [--support 2] [--k K] [--force cosine|akinci] [--eq21] [--adhesion r,...]
//!                      [--start square|disc]
//! The adhesion: SurfaceTensionModel::adhesion_ratio_for (the setting's measured map where
//! calibration.hpp has one, else Eq. 21); --eq21 forces Eq. (21); --adhesion gives c_wa / c_aa
//! for each angle of --angles (same order): the runs that measure a setting's map.
//! --support sets h / dx (the wall gets max(3, ceil(H / dx)) layers).
//! --start disc starts from the lattice sites of a disc of the same area touching the wall
//! (every target reached by spreading) instead of the n x n square (cap angle 127 degrees:
//! targets above about 125 degrees are reached by receding): the hysteresis check.
//! --shift D: particle shifting (PcisphConfig::particle_shifting), --shift-v with its velocity
//! correction.

#include "../surface_tension_common.hpp"

#include <Kokkos_Core.hpp>

#include <cstdio>
#include <random>
#include <string>

namespace
{

template <template <int, class> class Kernel, class Force = pfsph::CosineForce>
using SolverWith = pfsph::PcisphSolver<2, double, Kokkos::DefaultExecutionSpace, Kernel, Force>;
using V = pfsph::Vec<2, double>;

struct Result
{
    double theta = 0, theta_sd = 0, height = 0, half_width = 0, wall = 0;
    double theta_fit = 0;      //!< from a circle fitted to the outline above y = 2 dx
    double theta_fit_H = 0;    //!< the same above y = H
    double adhesion_ratio = 0; //!< c_wa / c_aa used
    int particles = 0;
    long long steps = 0;
    double max_speed = 0;
    bool blown_up = false;
    double lifted = 0; //!< fraction of fluid particles more than H above the drop (detached)
};

//! height and base half-width of the cap (wall surface at y = 0), from the particles.
void cap( const std::vector<V>& x, double dx, double& height, double& half_width )
{
    double top = -1e300, lo = 1e300, hi = -1e300;
    for ( const V& p : x )
    {
        top = std::max( top, p[1] );
        if ( p[1] < 1.0 * dx ) // the first fluid layer (at 0.5 dx on the lattice)
        {
            lo = std::min( lo, p[0] );
            hi = std::max( hi, p[0] );
        }
    }
    height = top + 0.5 * dx;
    half_width = hi > lo ? 0.5 * ( hi - lo ) + 0.5 * dx : 0.0;
}

//! The outermost particle of each of 90 angular sectors around the centroid (empty sectors
//! left out): the drop's outline, fitted by fitted_angle.
std::vector<V> outline( const std::vector<V>& x )
{
    double cx = 0, cy = 0;
    for ( const V& p : x )
    {
        cx += p[0] / x.size();
        cy += p[1] / x.size();
    }
    const int sectors = 90;
    std::vector<double> best( sectors, -1 );
    std::vector<V> outer( sectors );
    for ( const V& p : x )
    {
        const double r = std::hypot( p[0] - cx, p[1] - cy );
        const double phi = std::atan2( p[1] - cy, p[0] - cx ) + pfsph::pi<double>;
        const int k =
            std::min( sectors - 1, static_cast<int>( phi / (2 * pfsph::pi<double>)*sectors ) );
        if ( r > best[k] )
        {
            best[k] = r;
            outer[k] = p;
        }
    }
    std::vector<V> points;
    for ( int k = 0; k < sectors; ++k )
        if ( best[k] >= 0 )
            points.push_back( outer[k] );
    return points;
}

//! Contact angle (degrees) of a circle fitted to the drop's outline (outline()) away from the
//! wall: the outline points above y_min (the first layers next to the wall excluded), fitted by
//! least squares to x^2 + y^2 + a x + b y + c = 0 (Kasa); with centre height y_c and radius R_c
//! the circle meets the wall (y = 0) at cos theta = -y_c / R_c. Returns 0 if the fit fails.
double fitted_angle( const std::vector<V>& outline, double y_min )
{
    // normal equations of the linear fit in (a, b, c)
    double m[3][4] = {};
    int used = 0;
    for ( const V& p : outline )
    {
        if ( p[1] < y_min )
            continue;
        const double px = p[0], py = p[1];
        const double row[4] = { px, py, 1.0, -( px * px + py * py ) };
        for ( int i = 0; i < 3; ++i )
            for ( int j = 0; j < 4; ++j )
                m[i][j] += row[i] * row[j];
        ++used;
    }
    if ( used < 5 )
        return 0;
    for ( int i = 0; i < 3; ++i ) // Gauss-Jordan
    {
        const double piv = m[i][i];
        if ( std::fabs( piv ) < 1e-300 )
            return 0;
        for ( int j = 0; j < 4; ++j )
            m[i][j] /= piv;
        for ( int r = 0; r < 3; ++r )
            if ( r != i )
            {
                const double f = m[r][i];
                for ( int j = 0; j < 4; ++j )
                    m[r][j] -= f * m[i][j];
            }
    }
    const double a = m[0][3], b = m[1][3], c = m[2][3];
    const double yc = -0.5 * b, rc2 = 0.25 * ( a * a + b * b ) - c;
    if ( !( rc2 > 0 ) )
        return 0;
    const double cosine = std::max( -1.0, std::min( 1.0, -yc / std::sqrt( rc2 ) ) );
    return std::acos( cosine ) * 180.0 / pfsph::pi<double>;
}

} // namespace

//! Runs one drop of n x n particles with target angle theta_target.
template <template <int, class> class Kernel, class Force = pfsph::CosineForce>
Result run( double theta_target, double adhesion_ratio, int n, const st::Options& o )
{
    using Solver = SolverWith<Kernel, Force>;
    Result out;
    const double rho = 1000, sigma = 0.07;
    const double dx = 1e-4;
    const double support = o.number( "--support", 2.0 );
    const pfsph::SurfaceTensionModel model( 2, pfsph::force_shape_of<Force>::value, dx,
                                            o.number( "--k", 0.0 ), support, false,
                                            pfsph::kernel_shape_of<Kernel>::value );
    // at least 3 wall layers, and as many as the force radius H reaches
    const int layers =
        std::max( 3, static_cast<int>( std::ceil( model.interaction_radius() / dx - 1e-9 ) ) );
    const double c_aa = model.cohesion_for( sigma, rho );
    const double c_wa = adhesion_ratio > 0 ? adhesion_ratio * c_aa
                        : o.has( "--eq21" )
                            ? pfsph::adhesion_for_contact_angle( theta_target, c_aa )
                            : model.adhesion_ratio_for( theta_target ) * c_aa;
    out.adhesion_ratio = c_wa / c_aa;
    const double R0 = n * dx / std::sqrt( pfsph::pi<double> ); // radius of the free drop
    const double tc = std::sqrt( rho * R0 * R0 * R0 / sigma );

    pfsph::PcisphConfig<2, double> cfg;
    cfg.spacing = dx;
    cfg.support_factor = support;
    cfg.interaction_radius_factor = model.k();
    cfg.viscosity = o.number( "--oh", 0.1 ) * std::sqrt( sigma * R0 / rho );
    cfg.solid_volume = pfsph::SolidVolume::rest;
    cfg.dt_max = 1e-2 * tc; // the solver bounds dt by the pair forces and the viscosity
    if ( o.has( "--once" ) )
        cfg.evaluation = pfsph::InteractionEvaluation::once_per_step;
    cfg.particle_shifting = o.number( "--shift", 0.0 );
    cfg.shifting_velocity_correction = o.has( "--shift-v" );
    // the widest cap: 30 degrees spreads the area n^2 dx^2 over a half-width of 1.66 n dx
    const double half = 2.2 * n * dx + 4 * dx;
    cfg.domain_lo = V{ { -half - 4 * dx, -( layers + 1 ) * dx } };
    cfg.domain_hi = V{ { half + 4 * dx, 3.0 * n * dx } };
    std::vector<pfsph::Phase> phases{ { "liquid", true, rho }, { "wall", false, rho } };
    pfsph::CoefficientMatrix c( 2 );
    c.set( 0, 0, c_aa );
    c.set( 0, 1, c_wa );
    Solver solver( cfg, phases, c );

    std::vector<V> x, v, xs;
    std::vector<int> ph, phs;
    auto add_fluid = [&]( const V& p ) {
        x.push_back( p );
        v.push_back( V::zero() );
        ph.push_back( 0 );
    };
    if ( o.text( "--start", "square" ) == "disc" )
    {
        // the lattice sites within R0 of (0, R0): a disc touching the wall (contact angle near
        // 180 degrees), so that every target is reached by spreading
        const int m = static_cast<int>( std::ceil( R0 / dx ) ) + 1;
        for ( int j = 0; j <= 2 * m; ++j )
            for ( int i = -m; i <= m; ++i )
            {
                const V p{ { i * dx, ( j + 0.5 ) * dx } };
                if ( p[0] * p[0] + ( p[1] - R0 ) * ( p[1] - R0 ) < R0 * R0 )
                    add_fluid( p );
            }
    }
    else
        for ( int j = 0; j < n; ++j )
            for ( int i = 0; i < n; ++i )
                add_fluid( V{ { ( i - 0.5 * ( n - 1 ) ) * dx, ( j + 0.5 ) * dx } } );
    const int half_cells = static_cast<int>( half / dx );
    for ( int l = 0; l < layers; ++l )
        for ( int i = -half_cells; i < half_cells; ++i )
        {
            xs.push_back( V{ { ( i + 0.5 ) * dx, -( l + 0.5 ) * dx } } );
            phs.push_back( 1 );
        }
    solver.set_particles( x, v, ph, xs, phs );
    out.particles = static_cast<int>( x.size() );

    const double t_end = o.number( "--tc", 12.0 ) * tc;
    double sum = 0, sum2 = 0, weight = 0, hs = 0, ws = 0, fit_sum = 0, fit_weight = 0;
    double fit_h_sum = 0, fit_h_weight = 0;
    // --anneal A: random velocity kicks of A u_c (u_c = sqrt(sigma / (rho R0))), every 50 steps,
    // decaying linearly to zero at 0.6 t_end: a "temperature" that lets a drop held by the
    // particle packing (soft-solid yield) move on towards equilibrium.
    const double anneal = o.number( "--anneal", 0.0 );
    const double u_c = std::sqrt( sigma / ( rho * R0 ) );
    std::mt19937 rng( 4711 );
    std::uniform_real_distribution<double> kick( -1.0, 1.0 );
    double t_offset = 0;
    st::Clock clock;
    while ( solver.time() + t_offset < t_end )
    {
        const double t_now = solver.time() + t_offset;
        if ( anneal > 0 && out.steps > 0 && out.steps % 50 == 0 && t_now < 0.6 * t_end )
        {
            auto sn = st::snapshot( solver );
            const double a = anneal * u_c * ( 1.0 - t_now / ( 0.6 * t_end ) );
            for ( auto& vi : sn.v )
                for ( int d = 0; d < 2; ++d )
                    vi[d] += a * kick( rng );
            t_offset = t_now;
            solver.set_particles( sn.x, sn.v, std::vector<int>( sn.x.size(), 0 ), xs, phs );
        }
        const pfsph::StepReport r = solver.step();
        ++out.steps;
        if ( r.status != pfsph::StepReport::Status::ok )
        {
            out.blown_up = true;
            break;
        }
        if ( solver.time() + t_offset > 2.0 / 3.0 * t_end && out.steps % 5 == 0 )
        {
            const auto s = st::snapshot( solver );
            double hgt = 0, hw = 0;
            cap( s.x, dx, hgt, hw );
            const std::vector<V> edge = outline( s.x );
            const double fit = fitted_angle( edge, 2 * dx );
            if ( fit > 0 )
            {
                fit_sum += r.dt * fit;
                fit_weight += r.dt;
            }
            const double fit_h = fitted_angle( edge, model.interaction_radius() );
            if ( fit_h > 0 )
            {
                fit_h_sum += r.dt * fit_h;
                fit_h_weight += r.dt;
            }
            if ( hw > 0 )
            {
                const double th = 2.0 * std::atan( hgt / hw ) * 180.0 / pfsph::pi<double>;
                sum += r.dt * th;
                sum2 += r.dt * th * th;
                hs += r.dt * hgt;
                ws += r.dt * hw;
                weight += r.dt;
            }
        }
    }
    out.wall = clock.seconds();
    out.theta_fit = fit_weight > 0 ? fit_sum / fit_weight : 0;
    out.theta_fit_H = fit_h_weight > 0 ? fit_h_sum / fit_h_weight : 0;
    if ( weight > 0 )
    {
        out.theta = sum / weight;
        out.theta_sd = std::sqrt( std::max( 0.0, sum2 / weight - out.theta * out.theta ) );
        out.height = hs / weight;
        out.half_width = ws / weight;
    }
    const auto s = st::snapshot( solver );
    out.max_speed = st::measure_drop( s, R0 ).max_speed / std::sqrt( sigma / ( rho * R0 ) );
    return out;
}

int main( int argc, char** argv )
{
    Kokkos::ScopeGuard guard( argc, argv );
    const st::Options o{ argc, argv };
    const auto angles = o.numbers( "--angles", "30,60,90,120,150" );
    const auto sizes = o.numbers( "--n", "20,30" );
    const auto adhesion = o.numbers( "--adhesion", "" );
    if ( !adhesion.empty() && adhesion.size() != angles.size() )
    {
        std::fprintf( stderr,
                      "contact_angle: --adhesion needs one ratio per angle (%zu), got %zu\n",
                      angles.size(), adhesion.size() );
        return 2;
    }
    std::printf(
        "# 2D contact angle, %s force, kernel %s, k = %g (0: default %.4f), h = %g dx, "
        "double, %s; "
        "wall: "
        "max(3, ceil(H / dx)) layers on the fluid lattice, SolidVolume::rest, free slip; no "
        "gravity; Oh = %g, "
        "%g t_c of the free drop, theta averaged over the last third; anneal %g u_c; shifting "
        "D = %g%s; start %s\n",
        o.text( "--force", "cosine" ).c_str(), o.text( "--kernel", "cubic" ).c_str(),
        o.number( "--k", 0.0 ), pfsph::default_interaction_radius_factor<2>(),
        o.number( "--support", 2.0 ), o.has( "--once" ) ? "once_per_step" : "per_iteration",
        o.number( "--oh", 0.1 ), o.number( "--tc", 12.0 ), o.number( "--anneal", 0.0 ),
        o.number( "--shift", 0.0 ), o.has( "--shift-v" ) ? " with velocity correction" : "",
        o.text( "--start", "square" ).c_str() );
    std::printf(
        "# target  n(drop n x n)  R0/dx  c_wa/c_aa  theta[deg]  sd[deg]  error[deg]  "
        "height/dx  halfwidth/dx  umax/uc  steps  wall[s]  theta_fit[deg]  fit_error[deg]  "
        "theta_fit_H[deg]  fit_H_error[deg]\n" );
    int met = 0, met_fit_h = 0, total = 0;
    double worst = 0, worst_fit_h = 0;
    for ( double n : sizes )
        for ( std::size_t a = 0; a < angles.size(); ++a )
        {
            const double th = angles[a];
            const double ratio = adhesion.empty() ? -1.0 : adhesion[a];
            const bool wendland = o.text( "--kernel", "cubic" ) == "wendland";
            const int nn = static_cast<int>( n );
            const Result r =
                o.text( "--force", "cosine" ) == "akinci"
                    ? ( wendland ? run<pfsph::WendlandC2, pfsph::AkinciForce>( th, ratio, nn, o )
                                 : run<pfsph::CubicSpline, pfsph::AkinciForce>( th, ratio, nn, o ) )
                    : ( wendland ? run<pfsph::WendlandC2>( th, ratio, nn, o )
                                 : run<pfsph::CubicSpline>( th, ratio, nn, o ) );
            const double err = r.theta - th;
            std::printf( "%8.1f %14d %6.1f %10.4f %11.2f %8.2f %11.2f %10.2f %13.2f %8.3f %6lld "
                         "%8.1f %14.2f %14.2f %16.2f %16.2f %s\n",
                         th, int( n ), n / std::sqrt( pfsph::pi<double> ), r.adhesion_ratio,
                         r.theta, r.theta_sd, err, r.height / 1e-4, r.half_width / 1e-4,
                         r.max_speed, r.steps, r.wall, r.theta_fit, r.theta_fit - th, r.theta_fit_H,
                         r.theta_fit_H - th, r.blown_up ? "BLOWN UP" : "" );
            std::fflush( stdout );
            ++total;
            met += ( !r.blown_up && std::fabs( err ) < 5.0 ) ? 1 : 0;
            worst = std::max( worst, std::fabs( err ) );
            const double err_h = r.theta_fit_H - th;
            met_fit_h += ( !r.blown_up && std::fabs( err_h ) < 5.0 ) ? 1 : 0;
            worst_fit_h = std::max( worst_fit_h, std::fabs( err_h ) );
        }
    std::printf( "# goal |error| < 5 deg: cap angle met for %d of %d, worst %.2f deg; circle fit "
                 "above H met for %d of %d, worst %.2f deg\n",
                 met, total, worst, met_fit_h, total, worst_fit_h );
    return 0;
}
