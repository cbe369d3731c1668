#pragma once
//! \file multiphase_common.hpp
//! Shared pieces of the multiphase programs and tests (examples/2d/two_layer.cpp,
//! tests/test_multiphase.cpp): the two-layer hydrostatic tank at a density ratio and its
//! measures (layer pressure against the piecewise-linear profile, density near the interface
//! with Eq. 23 and, for comparison, with the single-phase sum of Eq. 22, interface height
//! spread), and the scene-file runs of the three-fluid and bubble programs with their measures
//! (contact lengths between phases over time). Not part of the library. Host measures use
//! st::Snapshot and st::HostGrid.

#include "surface_tension_common.hpp"

#include <pfsph/io/diagnostics.hpp>
#include <pfsph/io/runner.hpp>
#include <pfsph/models/multiphase_design.hpp>
#include <pfsph/models/surface_detection.hpp>
#include <pfsph/scene/generate.hpp>
#include <pfsph/scene/scene_loader.hpp>
#include <pfsph/solvers/pcisph.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace mp
{

template <int Dim, class Scalar>
using Vec = pfsph::Vec<Dim, Scalar>;

//! Tank of `width` interior cells per horizontal axis, open top, walls of 3 layers on the
//! fluid lattice (phase 2, SolidVolume::rest); `heavy` layers of phase 0 at the bottom and
//! `light` layers of phase 1 on top (or the reverse order with `inverted`), 10 empty layers
//! above. Particle centres at (i + 0.5) dx.
template <int Dim, class Scalar>
struct LayeredTank
{
    std::vector<Vec<Dim, Scalar>> fluid_x, fluid_v, solid_x;
    std::vector<int> fluid_phase, solid_phase;
    int cells[3] = { 1, 1, 1 };

    LayeredTank( double dx, int width, int heavy, int light, bool inverted = false )
    {
        const int layers = 3;
        for ( int d = 0; d < Dim; ++d )
            cells[d] = width;
        cells[Dim - 1] = heavy + light + 10;
        int lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
        for ( int d = 0; d < Dim; ++d )
        {
            lo[d] = -layers;
            hi[d] = cells[d] + layers;
        }
        hi[Dim - 1] = cells[Dim - 1];
        for ( int c = lo[2]; c < hi[2]; ++c )
            for ( int b = lo[1]; b < hi[1]; ++b )
                for ( int a = lo[0]; a < hi[0]; ++a )
                {
                    const int idx[3] = { a, b, c };
                    Vec<Dim, Scalar> x{};
                    bool inside = true;
                    for ( int d = 0; d < Dim; ++d )
                    {
                        x[d] = Scalar( ( idx[d] + 0.5 ) * dx );
                        inside = inside && idx[d] >= 0 && idx[d] < cells[d];
                    }
                    const int up = idx[Dim - 1];
                    if ( !inside )
                    {
                        solid_x.push_back( x );
                        solid_phase.push_back( 2 );
                    }
                    else if ( up < heavy + light )
                    {
                        const bool lower = up < ( inverted ? light : heavy );
                        fluid_x.push_back( x );
                        fluid_v.push_back( Vec<Dim, Scalar>::zero() );
                        fluid_phase.push_back( lower != inverted ? 0 : 1 );
                    }
                }
    }
};

//! Parameters of a two-layer hydrostatic run.
struct TwoLayerParameters
{
    double dx = 0.01;
    int width = 20;             //!< interior cells per horizontal axis
    int heavy = 20, light = 20; //!< layers of each fluid
    double rho_heavy = 1000;    //!< phase 0
    double ratio = 10;          //!< rho_heavy / rho_light
    double nu = 1e-4;           //!< Morris viscosity (both phases and the wall)
    double tolerance = 0.001;   //!< PCISPH mean compression
    double dt_max = 1e-3;       //!< s
    double settle = 1.5;        //!< s; pressure averaged over the last 0.25 s
    int max_steps = 1 << 30;    //!< stop earlier (the run is then reported unfinished)
};

//! What a two-layer run measured. Pressures relative to the expected bottom pressure
//! p_b = g (rho_L H_L + rho_H H_H); heights in dx.
struct TwoLayerResult
{
    bool blown_up = false, finished = false;
    int steps = 0, unconverged = 0, removed = 0;
    double mean_iterations = 0, mean_dt = 0, min_dt = 0;
    double top = 0, interface = 0; //!< free surface, interface height (m)
    double l2 = 0, worst = 0;      //!< layer pressure error / p_b (L2, max)
    double gradient_heavy = 0;     //!< fitted dp/dy / (rho_H g) - 1 in the heavy layer
    double gradient_light = 0;     //!< same in the light layer
    double interface_spread = 0;   //!< (max - min) interface height over columns / dx
    double interface_sd = 0;       //!< standard deviation over columns / dx
    double theta_bulk_heavy = 0;   //!< mean V0 sum W of heavy particles > 2h below
    double theta_bulk_light = 0;   //!< of light particles > 2h above the interface
    double theta_near_heavy = 0;   //!< mean V0 sum W of heavy particles within h
    double theta_near_light = 0;   //!< of light particles within h of the interface
    double theta_max_dev = 0;      //!< max |theta - 1| within h of the interface
    double eq22_near_heavy = 0;    //!< mean (sum_j m_j W_ij) / rho0_i of heavy within h
    double eq22_near_light = 0;    //!< same for light: what Eq. 22 would have given
    double max_speed = 0;          //!< max |v| / sqrt(g H) at the end
    double wall_seconds = 0;
};

//! Expected hydrostatic pressure at height y: light above the interface yi, heavy below.
inline double two_layer_pressure( double y, double top, double yi, double rho_h, double rho_l,
                                  double g )
{
    if ( y >= yi )
        return rho_l * g * std::max( 0.0, top - y );
    return rho_l * g * ( top - yi ) + rho_h * g * ( yi - y );
}

namespace impl
{
//! Least-squares slope of y against x.
inline double slope( const std::vector<double>& x, const std::vector<double>& y )
{
    const auto f = st::fit_line( x, y );
    return f[1];
}
} // namespace impl

//! Runs the two-layer tank (phase 0 heavy below, phase 1 light above) to `settle` seconds.
template <int Dim, class Scalar = double>
TwoLayerResult run_two_layer( const TwoLayerParameters& par, bool verbose = false )
{
    using Solver = pfsph::PcisphSolver<Dim, Scalar, Kokkos::DefaultExecutionSpace>;
    st::Clock clock;
    TwoLayerResult res;
    const double dx = par.dx, g = 9.81;
    const double rho_h = par.rho_heavy, rho_l = par.rho_heavy / par.ratio;
    LayeredTank<Dim, Scalar> tank( dx, par.width, par.heavy, par.light );
    pfsph::PcisphConfig<Dim, Scalar> cfg;
    cfg.spacing = Scalar( dx );
    cfg.gravity[Dim - 1] = Scalar( -g );
    cfg.solid_volume = pfsph::SolidVolume::rest;
    cfg.viscosity = Scalar( par.nu );
    cfg.boundary_viscosity = Scalar( par.nu );
    cfg.density_tolerance = Scalar( par.tolerance );
    cfg.dt_max = Scalar( par.dt_max );
    for ( int d = 0; d < Dim; ++d )
    {
        cfg.domain_lo[d] = Scalar( -3 * dx );
        cfg.domain_hi[d] = Scalar( ( tank.cells[d] + ( d < Dim - 1 ? 3 : 0 ) ) * dx );
    }
    const std::vector<pfsph::Phase> phases = {
        { "heavy", true, rho_h }, { "light", true, rho_l }, { "wall", false, 0.0 } };
    Solver solver( cfg, phases );
    solver.set_particles( tank.fluid_x, tank.fluid_v, tank.fluid_phase, tank.solid_x,
                          tank.solid_phase );

    const int nlayers = tank.cells[Dim - 1];
    std::vector<double> layer_sum( nlayers, 0.0 ), layer_count( nlayers, 0.0 );
    const double average_from = par.settle - 0.25;
    long long iterations = 0;
    double dt_sum = 0;
    res.min_dt = 1e30;
    auto interior = [&]( const Vec<Dim, Scalar>& x ) {
        bool in = true;
        for ( int d = 0; d < Dim - 1; ++d )
            in = in && x[d] > 2 * dx && x[d] < ( par.width - 2 ) * dx;
        return in;
    };
    while ( solver.time() < par.settle && res.steps < par.max_steps )
    {
        const pfsph::StepReport r = solver.step();
        ++res.steps;
        if ( r.status != pfsph::StepReport::Status::ok )
        {
            res.blown_up = true;
            if ( verbose )
                std::printf( "  blew up at t = %.4f: %s\n", solver.time(), r.reason.c_str() );
            break;
        }
        iterations += r.iterations;
        dt_sum += r.dt;
        res.min_dt = std::min( res.min_dt, r.dt );
        res.unconverged += r.converged ? 0 : 1;
        if ( solver.time() < average_from || res.steps % 10 != 0 )
            continue;
        const auto s = st::snapshot( solver );
        for ( std::size_t i = 0; i < s.x.size(); ++i )
        {
            const int layer = static_cast<int>( double( s.x[i][Dim - 1] ) / dx );
            if ( interior( s.x[i] ) && layer >= 0 && layer < nlayers )
            {
                layer_sum[layer] += double( s.p[i] );
                layer_count[layer] += 1;
            }
        }
    }
    res.removed = solver.removed_total();
    res.mean_iterations = res.steps > 0 ? double( iterations ) / res.steps : 0;
    res.mean_dt = res.steps > 0 ? dt_sum / res.steps : 0;
    res.finished = !res.blown_up && solver.time() >= par.settle;
    res.wall_seconds = clock.seconds();
    if ( res.blown_up )
        return res;

    const auto s = st::snapshot( solver );
    auto ph_view = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), solver.fluid().phase );
    const int n = static_cast<int>( s.x.size() );
    std::vector<int> ph( n );
    for ( int i = 0; i < n; ++i )
        ph[i] = ph_view( i );

    // Columns: horizontal cells of size dx, interior only (two cells from the walls).
    int columns = 1;
    for ( int d = 0; d < Dim - 1; ++d )
        columns *= par.width;
    std::vector<double> heavy_top( columns, -1e30 ), light_bottom( columns, 1e30 );
    std::vector<double> light_top( columns, -1e30 );
    auto column_of = [&]( const Vec<Dim, Scalar>& x ) {
        int c = 0;
        for ( int d = Dim - 2; d >= 0; --d )
        {
            const int k = std::min( par.width - 1, std::max( 0, int( double( x[d] ) / dx ) ) );
            c = c * par.width + k;
        }
        return c;
    };
    double vmax = 0;
    for ( int i = 0; i < n; ++i )
    {
        vmax = std::max( vmax, double( pfsph::norm( s.v[i] ) ) );
        if ( !interior( s.x[i] ) )
            continue;
        const int c = column_of( s.x[i] );
        const double y = s.x[i][Dim - 1];
        if ( ph[i] == 0 )
            heavy_top[c] = std::max( heavy_top[c], y );
        else
        {
            light_bottom[c] = std::min( light_bottom[c], y );
            light_top[c] = std::max( light_top[c], y );
        }
    }
    std::vector<double> yi;
    double top_sum = 0;
    int top_n = 0;
    for ( int c = 0; c < columns; ++c )
        if ( heavy_top[c] > -1e29 && light_bottom[c] < 1e29 )
        {
            yi.push_back( 0.5 * ( heavy_top[c] + light_bottom[c] ) );
            top_sum += light_top[c];
            ++top_n;
        }
    if ( yi.empty() )
        return res;
    double mean = 0, lo = 1e30, hi = -1e30;
    for ( double y : yi )
    {
        mean += y;
        lo = std::min( lo, y );
        hi = std::max( hi, y );
    }
    mean /= yi.size();
    double var = 0;
    for ( double y : yi )
        var += ( y - mean ) * ( y - mean );
    res.interface = mean;
    res.interface_spread = ( hi - lo ) / dx;
    res.interface_sd = std::sqrt( var / yi.size() ) / dx;
    res.top = top_sum / top_n + 0.5 * dx; // the surface lies half a spacing above the last row
    res.max_speed = vmax / std::sqrt( g * ( par.heavy + par.light ) * dx );

    // Layer pressure against the piecewise-linear profile, top two layers excluded.
    const double pb = two_layer_pressure( 0.0, res.top, res.interface, rho_h, rho_l, g );
    double l2 = 0;
    int used = 0;
    std::vector<double> yh, phh, yl, pl;
    for ( int layer = 2; layer < nlayers; ++layer )
    {
        const double y = ( layer + 0.5 ) * dx;
        if ( layer_count[layer] < 1 || y > res.top - 2 * dx )
            continue;
        const double p = layer_sum[layer] / layer_count[layer];
        const double e =
            ( p - two_layer_pressure( y, res.top, res.interface, rho_h, rho_l, g ) ) / pb;
        l2 += e * e;
        res.worst = std::max( res.worst, std::fabs( e ) );
        ++used;
        // gradients from layers at least one spacing away from the interface
        if ( y < res.interface - dx )
        {
            yh.push_back( y );
            phh.push_back( p );
        }
        else if ( y > res.interface + dx )
        {
            yl.push_back( y );
            pl.push_back( p );
        }
    }
    res.l2 = used > 0 ? std::sqrt( l2 / used ) : 0;
    if ( yh.size() > 2 )
        res.gradient_heavy = -impl::slope( yh, phh ) / ( rho_h * g ) - 1;
    if ( yl.size() > 2 )
        res.gradient_light = -impl::slope( yl, pl ) / ( rho_l * g ) - 1;

    // Density near the interface (interior columns): Eq. 23 (the solver's theta) and what the
    // mass sum of Eq. 22 gives for the same positions, sum_j m_j W_ij / rho0_i.
    const auto w = solver.kernel();
    const double h = double( solver.support() ), v0 = double( solver.rest_volume() );
    st::HostGrid<Dim, Scalar> grid( s.x, h );
    double sums[8] = {};
    int counts[8] = {};
    for ( int i = 0; i < n; ++i )
    {
        if ( !interior( s.x[i] ) )
            continue;
        const double y = s.x[i][Dim - 1];
        const double dist = std::fabs( y - res.interface );
        const double rho_i = ph[i] == 0 ? rho_h : rho_l;
        const double theta = s.theta[i];
        if ( dist < h )
        {
            double mass_sum = rho_i * v0 * double( w.value( Scalar( 0 ) ) );
            double number_sum = v0 * double( w.value( Scalar( 0 ) ) );
            grid.for_neighbours( i, h, [&]( int j, const pfsph::Vec<Dim, double>&, double r ) {
                const double wij = double( w.value( Scalar( r ) ) );
                mass_sum += ( ph[j] == 0 ? rho_h : rho_l ) * v0 * wij;
                number_sum += v0 * wij;
            } );
            // Same neighbourhood, so walls (absent from this sum) cancel in the ratio.
            const double eq22 = mass_sum / ( rho_i * number_sum );
            sums[ph[i] == 0 ? 2 : 3] += theta;
            counts[ph[i] == 0 ? 2 : 3] += 1;
            sums[ph[i] == 0 ? 4 : 5] += eq22;
            counts[ph[i] == 0 ? 4 : 5] += 1;
            res.theta_max_dev = std::max( res.theta_max_dev, std::fabs( theta - 1 ) );
        }
        else if ( dist > 2 * h && y > 2 * dx && y < res.top - 2 * h )
        {
            sums[ph[i] == 0 ? 0 : 1] += theta;
            counts[ph[i] == 0 ? 0 : 1] += 1;
        }
    }
    auto mean_of = [&]( int k ) { return counts[k] > 0 ? sums[k] / counts[k] : 0.0; };
    res.theta_bulk_heavy = mean_of( 0 );
    res.theta_bulk_light = mean_of( 1 );
    res.theta_near_heavy = mean_of( 2 );
    res.theta_near_light = mean_of( 3 );
    res.eq22_near_heavy = mean_of( 4 );
    res.eq22_near_light = mean_of( 5 );
    return res;
}

//! One line of the two-layer measures.
inline void print_two_layer( int dim, const TwoLayerParameters& par, const TwoLayerResult& r )
{
    std::printf(
        "[two-layer %dD ratio %g] %s steps %d (unconverged %d) iters %.1f dt mean %.2e "
        "min %.2e | pressure L2 %.4f max %.4f of p_bottom, gradient heavy %+.4f light "
        "%+.4f | interface spread %.3f dx sd %.3f dx | theta bulk H %.4f L %.4f, near "
        "H %.4f L %.4f, max |theta-1| near %.4f; Eq.22 would give near H %.3f L %.3f "
        "| max|u|/sqrt(gH) %.4f removed %d wall %.1f s\n",
        dim, par.ratio, r.blown_up ? "BLOWN UP" : ( r.finished ? "finished" : "unfinished" ),
        r.steps, r.unconverged, r.mean_iterations, r.mean_dt, r.min_dt, r.l2, r.worst,
        r.gradient_heavy, r.gradient_light, r.interface_spread, r.interface_sd, r.theta_bulk_heavy,
        r.theta_bulk_light, r.theta_near_heavy, r.theta_near_light, r.theta_max_dev,
        r.eq22_near_heavy, r.eq22_near_light, r.max_speed, r.removed, r.wall_seconds );
}

// ---- scene-file runs ---------------------------------------------------------------------

//! Loads `path` (a 2D or 3D scene with the cosine force, no filter) into a solver.
template <int Dim, class Solver>
Solver solver_from_scene( const pfsph::SceneSpec& spec )
{
    if ( spec.dim != Dim )
        throw std::invalid_argument( spec.source + ": expected a " + std::to_string( Dim ) +
                                     "D scene, got dim " + std::to_string( spec.dim ) );
    using Scalar = typename Solver::scalar_type;
    const int np = static_cast<int>( spec.phases.size() );
    Solver solver( pfsph::io::pcisph_config<Dim, Scalar>( spec ), pfsph::io::pcisph_phases( spec ),
                   pfsph::CoefficientMatrix( np, spec.interaction.coefficients ) );
    const pfsph::ParticleSet set = pfsph::generate_particles( spec );
    auto vectors = []( const std::vector<double>& flat ) {
        std::vector<Vec<Dim, Scalar>> out( flat.size() / Dim );
        for ( std::size_t i = 0; i < out.size(); ++i )
            for ( int d = 0; d < Dim; ++d )
                out[i][d] = Scalar( flat[i * Dim + d] );
        return out;
    };
    solver.set_particles( vectors( set.fluid_positions ), vectors( set.fluid_velocities ),
                          set.fluid_phase, vectors( set.solid_positions ), set.solid_phase );
    return solver;
}

//! Host positions (interleaved) and phases of a solver's fluid.
template <class Solver>
void fluid_arrays( const Solver& solver, std::vector<double>& x, std::vector<int>& phase )
{
    constexpr int Dim = Solver::dim;
    const auto s = st::snapshot( solver );
    auto ph = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), solver.fluid().phase );
    x.resize( s.x.size() * Dim );
    phase.resize( s.x.size() );
    for ( std::size_t i = 0; i < s.x.size(); ++i )
    {
        for ( int d = 0; d < Dim; ++d )
            x[i * Dim + d] = double( s.x[i][d] );
        phase[i] = ph( i );
    }
}

//! One sample of a three-fluid run: contact lengths (in dx) between the fluid pairs.
struct ContactSample
{
    double time = 0;
    double l01 = 0, l02 = 0, l12 = 0; //!< contact length / dx (2D) or area / dx^2 (3D)
    double max_speed = 0;
};

//! Runs a three-fluid scene to `end` (<= 0: the scene's end), sampling every `interval`.
template <int Dim>
std::vector<ContactSample> run_three_fluids( const std::string& path, double end, double interval,
                                             bool verbose, bool* blown_up = nullptr )
{
    using Solver = pfsph::PcisphSolver<Dim, double, Kokkos::DefaultExecutionSpace,
                                       pfsph::CubicSpline, pfsph::CosineForce>;
    const pfsph::SceneSpec spec = pfsph::load_scene( path );
    if ( spec.phases.size() < 3 )
        throw std::invalid_argument( path + ": expected three fluid phases" );
    Solver solver = solver_from_scene<Dim, Solver>( spec );
    const double t_end = end > 0 ? end : spec.time.end;
    const double dx = spec.particle_spacing;
    std::vector<ContactSample> out;
    double next = 0;
    if ( blown_up )
        *blown_up = false;
    std::vector<double> x;
    std::vector<int> ph;
    for ( ;; )
    {
        if ( solver.time() >= next - 1e-12 )
        {
            fluid_arrays( solver, x, ph );
            const auto L = pfsph::io::contact_lengths( Dim, ph.size(), x.data(), ph.data(),
                                                       spec.phases.size(), dx );
            const double unit = std::pow( dx, Dim - 1 );
            const std::size_t n = spec.phases.size();
            ContactSample c;
            c.time = solver.time();
            c.l01 = L[0 * n + 1] / unit;
            c.l02 = L[0 * n + 2] / unit;
            c.l12 = L[1 * n + 2] / unit;
            c.max_speed = double( solver.max_speed() );
            out.push_back( c );
            if ( verbose )
                std::printf( "  t %.4f  L12 %6.1f  L13 %6.1f  L23 %6.1f (dx)  max|v| %.4f m/s\n",
                             c.time, c.l01, c.l02, c.l12, c.max_speed );
            next += interval;
        }
        if ( solver.time() >= t_end - 1e-12 )
            break;
        const pfsph::StepReport r = solver.step();
        if ( r.status != pfsph::StepReport::Status::ok )
        {
            if ( blown_up )
                *blown_up = true;
            if ( verbose )
                std::printf( "  blew up at t = %.5f: %s\n", solver.time(), r.reason.c_str() );
            break;
        }
    }
    return out;
}

// ---- bubbles -----------------------------------------------------------------------------

//! Measures of the gas phase (all particles share V0, so volume weights are equal weights).
struct BubbleMeasures
{
    double time = 0;
    double centre[3] = { 0, 0, 0 }; //!< mean position of the gas particles
    double rise_velocity = 0;       //!< mean vertical velocity of the gas particles
    int clusters = 0;               //!< connected gas groups (neighbours within 1.5 dx)
    double area = 0;                //!< inside the 0.5 iso-contour of the colour field (2D)
    double perimeter = 0;           //!< length of that contour (2D)
    double circularity = 0;         //!< 2 sqrt(pi area) / perimeter (2D; 1 for a circle)
    double gas_area = 0;            //!< N_gas V0 (2D: area, 3D: volume)
    double aspect = 0; //!< vertical / mean horizontal standard deviation of the gas positions
};

namespace impl
{
//! Connected components of the particles with `phase == gas` (links shorter than `radius`).
template <int Dim, class Scalar>
int clusters( const std::vector<Vec<Dim, Scalar>>& x, const std::vector<int>& phase, int gas,
              double radius )
{
    std::vector<Vec<Dim, Scalar>> g;
    for ( std::size_t i = 0; i < x.size(); ++i )
        if ( phase[i] == gas )
            g.push_back( x[i] );
    if ( g.empty() )
        return 0;
    st::HostGrid<Dim, Scalar> grid( g, radius );
    std::vector<int> label( g.size(), -1 );
    int count = 0;
    std::vector<int> stack;
    for ( std::size_t s = 0; s < g.size(); ++s )
    {
        if ( label[s] >= 0 )
            continue;
        label[s] = count;
        stack.assign( 1, int( s ) );
        while ( !stack.empty() )
        {
            const int i = stack.back();
            stack.pop_back();
            grid.for_neighbours( i, radius, [&]( int j, const pfsph::Vec<Dim, double>&, double ) {
                if ( label[j] < 0 )
                {
                    label[j] = count;
                    stack.push_back( j );
                }
            } );
        }
        ++count;
    }
    return count;
}

//! Area and perimeter of {c > 0.5} of a field sampled on an nx x ny grid of spacing `cell`
//! (marching squares: the library's contour of the runner's tracked bodies, shape_metrics.hpp).
inline void contour_area_perimeter( const std::vector<double>& c, int nx, int ny, double cell,
                                    double& area, double& perimeter )
{
    pfsph::io::impl::contour_2d( c, nx, ny, cell, area, perimeter );
}
} // namespace impl

//! Gas-phase measures of a solver's state: centre, mean rise velocity, clusters and (2D) the
//! circularity of the 0.5 iso-contour of the Shepard-smoothed colour field
//! c(x) = sum_gas W(x - x_j) / sum_all W(x - x_j) (kernel of support h), sampled at dx / 2.
template <class Solver>
BubbleMeasures measure_bubbles( const Solver& solver, int gas )
{
    constexpr int Dim = Solver::dim;
    using Scalar = typename Solver::scalar_type;
    BubbleMeasures m;
    m.time = solver.time();
    const auto s = st::snapshot( solver );
    auto phv = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), solver.fluid().phase );
    std::vector<int> ph( s.x.size() );
    int n_gas = 0;
    double lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
    for ( std::size_t i = 0; i < s.x.size(); ++i )
    {
        ph[i] = phv( i );
        if ( ph[i] != gas )
            continue;
        ++n_gas;
        for ( int d = 0; d < Dim; ++d )
        {
            m.centre[d] += double( s.x[i][d] );
            lo[d] = std::min( lo[d], double( s.x[i][d] ) );
            hi[d] = std::max( hi[d], double( s.x[i][d] ) );
        }
        m.rise_velocity += double( s.v[i][Dim - 1] );
    }
    if ( n_gas == 0 )
        return m;
    for ( int d = 0; d < Dim; ++d )
        m.centre[d] /= n_gas;
    m.rise_velocity /= n_gas;
    const double dx = double( solver.config().spacing );
    m.clusters = impl::clusters<Dim, Scalar>( s.x, ph, gas, 1.5 * dx );
    double var[3] = { 0, 0, 0 };
    for ( std::size_t i = 0; i < s.x.size(); ++i )
        if ( ph[i] == gas )
            for ( int d = 0; d < Dim; ++d )
                var[d] +=
                    ( double( s.x[i][d] ) - m.centre[d] ) * ( double( s.x[i][d] ) - m.centre[d] );
    double horizontal = 0;
    for ( int d = 0; d < Dim - 1; ++d )
        horizontal += var[d] / ( Dim - 1 );
    m.aspect = horizontal > 0 ? std::sqrt( var[Dim - 1] / horizontal ) : 0;
    m.gas_area = n_gas * double( solver.rest_volume() );
    if ( Dim != 2 )
        return m;
    const double h = double( solver.support() );
    const double cell = 0.5 * dx;
    const double margin = 2 * h;
    const int nx = int( ( hi[0] - lo[0] + 2 * margin ) / cell ) + 1;
    const int ny = int( ( hi[1] - lo[1] + 2 * margin ) / cell ) + 1;
    std::vector<double> num( std::size_t( nx ) * ny, 0.0 ), den( num.size(), 0.0 );
    const auto w = solver.kernel();
    const int reach = int( h / cell ) + 1;
    for ( std::size_t i = 0; i < s.x.size(); ++i )
    {
        const double xi = double( s.x[i][0] ), yi = double( s.x[i][1] );
        const int ci = int( ( xi - ( lo[0] - margin ) ) / cell ),
                  cj = int( ( yi - ( lo[1] - margin ) ) / cell );
        for ( int b = cj - reach; b <= cj + reach; ++b )
            for ( int a = ci - reach; a <= ci + reach; ++a )
            {
                if ( a < 0 || b < 0 || a >= nx || b >= ny )
                    continue;
                const double gx = lo[0] - margin + a * cell, gy = lo[1] - margin + b * cell;
                const double r = std::hypot( gx - xi, gy - yi );
                if ( r >= h )
                    continue;
                const double wv = double( w.value( Scalar( r ) ) );
                den[std::size_t( b ) * nx + a] += wv;
                if ( ph[i] == gas )
                    num[std::size_t( b ) * nx + a] += wv;
            }
    }
    std::vector<double> c( num.size(), 0.0 );
    for ( std::size_t k = 0; k < c.size(); ++k )
        c[k] = den[k] > 0 ? num[k] / den[k] : 0.0;
    impl::contour_area_perimeter( c, nx, ny, cell, m.area, m.perimeter );
    m.circularity = m.perimeter > 0 ? 2 * std::sqrt( pfsph::pi<double> * m.area ) / m.perimeter : 0;
    return m;
}

//! Runs a bubble scene (gas = the fluid phase named "gas") to `end` (<= 0: the scene's end),
//! measuring every `interval`; prints a line per sample when `verbose`.
template <int Dim>
std::vector<BubbleMeasures> run_bubbles( const std::string& path, double end, double interval,
                                         bool verbose, bool* blown_up = nullptr,
                                         double* wall = nullptr )
{
    using Solver = pfsph::PcisphSolver<Dim, double, Kokkos::DefaultExecutionSpace,
                                       pfsph::CubicSpline, pfsph::CosineForce>;
    st::Clock clock;
    const pfsph::SceneSpec spec = pfsph::load_scene( path );
    const int gas = spec.phase_index( "gas" );
    if ( gas < 0 || !spec.phases[gas].is_fluid() )
        throw std::invalid_argument( path + ": expected a fluid phase named \"gas\"" );
    Solver solver = solver_from_scene<Dim, Solver>( spec );
    const double t_end = end > 0 ? end : spec.time.end;
    std::vector<BubbleMeasures> out;
    double next = 0;
    long long steps = 0, iterations = 0;
    if ( blown_up )
        *blown_up = false;
    for ( ;; )
    {
        if ( solver.time() >= next - 1e-12 )
        {
            const BubbleMeasures m = measure_bubbles( solver, gas );
            out.push_back( m );
            if ( verbose )
                std::printf(
                    "  t %.3f  centre (%.4f, %.4f)  rise velocity %+.4f  circularity %.4f  "
                    "contour area %.4f (gas %.4f)  aspect %.3f  clusters %d  steps %lld  iters "
                    "%.1f\n",
                    m.time, m.centre[0], m.centre[Dim - 1], m.rise_velocity, m.circularity, m.area,
                    m.gas_area, m.aspect, m.clusters, steps,
                    steps > 0 ? double( iterations ) / steps : 0.0 );
            next += interval;
        }
        if ( solver.time() >= t_end - 1e-12 )
            break;
        const pfsph::StepReport r = solver.step();
        ++steps;
        iterations += r.iterations;
        if ( r.status != pfsph::StepReport::Status::ok )
        {
            if ( blown_up )
                *blown_up = true;
            if ( verbose )
                std::printf( "  blew up at t = %.4f: %s\n", solver.time(), r.reason.c_str() );
            break;
        }
    }
    if ( wall )
        *wall = clock.seconds();
    return out;
}

// ---- bubbles in air with a film (Section 4.2.2, Eq. 24) -----------------------------------

//! The command line of the bubble_rise programs: `bubble_rise SCENE.json [--end T] [--every T]`.
//! Runs the scene (printing the samples) and returns them; false after printing the usage.
template <int Dim>
bool bubble_rise_command( int argc, char* argv[], std::vector<BubbleMeasures>& samples, bool& blown,
                          double& wall )
{
    const st::Options opt{ argc, argv };
    if ( argc < 2 || argv[1][0] == '-' )
    {
        std::fprintf( stderr, "usage: bubble_rise SCENE.json [--end T] [--every T]\n" );
        return false;
    }
    samples = run_bubbles<Dim>( argv[1], opt.number( "--end", 0.0 ), opt.number( "--every", 0.1 ),
                                true, &blown, &wall );
    return true;
}

namespace film
{
using exec = Kokkos::DefaultExecutionSpace;
using Solver = pfsph::PcisphSolver<2, double, exec, pfsph::CubicSpline, pfsph::CosineForce>;
using V2 = pfsph::Vec<2, double>;

//! Aspect ratio (x over y standard deviation) and film fraction after every step.
struct FilmResult
{
    std::vector<double> t, aspect, film;
    int surface_min = 1 << 30, surface_max = 0;
    double volume_error = 0; //!< max |a N_s V0 - V_liquid| / V_liquid over unclamped steps
    bool blown_up = false;
};

//! Mean time between successive upward crossings of aspect = 1 (one oscillation period).
inline double film_period( const FilmResult& r )
{
    std::vector<double> up;
    for ( std::size_t k = 1; k < r.t.size(); ++k )
        if ( r.aspect[k - 1] < 1.0 && r.aspect[k] >= 1.0 )
            up.push_back( r.t[k - 1] + ( 1.0 - r.aspect[k - 1] ) /
                                           ( r.aspect[k] - r.aspect[k - 1] ) *
                                           ( r.t[k] - r.t[k - 1] ) );
    if ( up.size() < 2 )
        return 0;
    return ( up.back() - up.front() ) / double( up.size() - 1 );
}

//! Surface layer of the solver's fluid -> phase 0 ("film"), the rest -> phase 1 ("gas"), in
//! place (the phase View is shared with the solver); returns the number of surface particles.
//! A free function: a device lambda may not live inside a host lambda under CUDA.
template <class Labels>
int relabel_film( const Solver& solver, const Labels& layer, const Labels& scratch,
                  const pfsph::SurfaceDetectionConfig<double>& detect )
{
    pfsph::detect_surface_layers( solver, layer, scratch, detect );
    auto ph = solver.fluid().phase;
    const Labels lay = layer;
    int surface = 0;
    Kokkos::parallel_reduce(
        "mp::film::relabel_film", Kokkos::RangePolicy<exec>( 0, solver.fluid().count ),
        KOKKOS_LAMBDA( const int i, int& s ) {
            const bool outer = lay( i ) == 1;
            ph( i ) = outer ? 0 : 1;
            s += outer ? 1 : 0;
        },
        surface );
    return surface;
}

//! A 2D ellipse (area pi R^2, R = radius_dx dx, aspect 1.5, dx = 1e-4, sigma = 0.05 for c_ll,
//! Oh = 0.05, no gravity, void) as a bubble with a uniform film (`film`: surface particles
//! relabelled every step, initial liquid fraction a0 of the first surface layer, c_gg and c_lg
//! relative to c_ll, Eq. 24 coefficients through set_coefficients) or as a plain droplet.
inline FilmResult run_film_bubble( bool film, double a0, double cgg_rel, double clg_rel, double end,
                                   double radius_dx )
{
    const double dx = 1e-4, rho = 1000, sigma = 0.05;
    const double R = radius_dx * dx;
    const double c_ll =
        pfsph::coefficients_for_surface_tension( sigma, rho, dx, 2, pfsph::ForceShape::cosine );
    const double c_gg = cgg_rel * c_ll, c_lg = clg_rel * c_ll;
    pfsph::PcisphConfig<2, double> cfg;
    cfg.spacing = dx;
    cfg.viscosity = 0.05 * std::sqrt( sigma * R / rho );
    cfg.dt_max = std::min( pfsph::interaction_time_step( c_ll, rho, dx, 2 ),
                           0.03 * 4 * dx * dx / cfg.viscosity );
    cfg.domain_lo = V2{ { -5 * R, -5 * R } };
    cfg.domain_hi = V2{ { 5 * R, 5 * R } };
    const std::vector<pfsph::Phase> phases = { { "film", true, rho }, { "gas", true, rho } };
    pfsph::CoefficientMatrix c( 2 );
    c.set( 0, 0, c_ll );
    c.set( 0, 1, c_ll );
    c.set( 1, 1, c_ll );
    Solver solver( cfg, phases, c );
    // ellipse of semi-axes 1.5^(1/2) R and R / 1.5^(1/2) (area pi R^2), lattice points
    std::vector<V2> x;
    const double ax = R * std::sqrt( 1.5 ), ay = R / std::sqrt( 1.5 );
    const int reach = int( ax / dx ) + 2;
    for ( int j = -reach; j <= reach; ++j )
        for ( int i = -reach; i <= reach; ++i )
        {
            const double px = ( i + 0.5 ) * dx, py = ( j + 0.5 ) * dx;
            if ( px * px / ( ax * ax ) + py * py / ( ay * ay ) <= 1.0 )
                x.push_back( V2{ { px, py } } );
        }
    solver.set_particles( x, std::vector<V2>( x.size(), V2::zero() ),
                          std::vector<int>( x.size(), 1 ) );
    const int n = int( x.size() );
    Kokkos::View<int*, exec::memory_space> layer( "layer", n ), scratch( "scratch", n );
    pfsph::SurfaceDetectionConfig<double> detect;
    double liquid = -1;
    FilmResult res;
    auto relabel = [&]() {
        const int surface = relabel_film( solver, layer, scratch, detect );
        const double v0 = double( solver.rest_volume() );
        if ( liquid < 0 )
            liquid = a0 * surface * v0; // the film's liquid volume, fixed from now on
        const double a = std::min( 1.0, liquid / ( std::max( surface, 1 ) * v0 ) );
        if ( a < 1.0 )
            res.volume_error =
                std::max( res.volume_error, std::fabs( a * surface * v0 - liquid ) / liquid );
        const auto f = pfsph::film_coefficients( a, c_ll, c_lg, c_gg );
        pfsph::CoefficientMatrix m( 2 );
        m.set( 0, 0, f.surface_surface );
        m.set( 0, 1, f.surface_interior );
        m.set( 1, 1, f.interior_interior );
        solver.set_coefficients( m );
        res.surface_min = std::min( res.surface_min, surface );
        res.surface_max = std::max( res.surface_max, surface );
        return a;
    };
    double a = 1.0;
    while ( solver.time() < end )
    {
        solver.update_neighbours();
        if ( film )
            a = relabel();
        const pfsph::StepReport r = solver.step();
        if ( r.status != pfsph::StepReport::Status::ok )
        {
            res.blown_up = true;
            break;
        }
        const auto s = st::snapshot( solver );
        double mx = 0, my = 0, vx = 0, vy = 0;
        for ( const auto& p : s.x )
        {
            mx += p[0];
            my += p[1];
        }
        mx /= s.x.size();
        my /= s.x.size();
        for ( const auto& p : s.x )
        {
            vx += ( p[0] - mx ) * ( p[0] - mx );
            vy += ( p[1] - my ) * ( p[1] - my );
        }
        res.t.push_back( solver.time() );
        res.aspect.push_back( std::sqrt( vx / vy ) );
        res.film.push_back( a );
    }
    return res;
}

} // namespace film

} // namespace mp
