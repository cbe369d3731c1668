//! The paper's Fig. 1 (VALIDATION.md item 5): a cube of liquid relaxes to a sphere without
//! gravity, then falls onto a plane (3 layers of solid particles on the fluid lattice,
//! SolidVolume::rest, adhesion for 90 degrees). The drop radius is the capillary length
//! (Bond number 1 on the plane); it falls 4 R (Weber number about 8 at impact). Six variants: the
//! cosine and the Akinci force, each "original" (k = 1.0001: the solver needs k > 1, so the
//! interaction radius is h plus 1e-4 h), "refined" (default k = (80/30)^(1/3) = 1.387) and refined
//! with the anisotropic filter (eta = 0.2, s_min = 0.5 relative to the largest eigenvalue). Every
//! variant gets the same designed sigma (c from calibration.hpp at its own k). Variant 6 is the
//! paper's (b): the original cosine model with a large neighbourhood (SPH support h = 2.77 dx,
//! force radius h). Variant 7 is the paper's (e): the original Akinci force plus Akinci's
//! curvature ("surface area minimisation") force with gamma = akinci_gamma( c_aa, H ), Akinci's
//! one gamma for both terms (models/surface_area_minimisation.hpp).
//!
//! Metrics. Relaxed shape: sphericity = smallest / largest principal radius of the position
//! covariance, and the outer-radius roughness (max - min) / mean over 48 solid-angle sectors.
//! After impact: the fraction of "filament" particles, those with fewer than N_H / 3
//! neighbours within H (N_H: neighbours of a lattice site), and the number of connected
//! components (links shorter than 1.5 dx) with the size of the largest.
//! float precision, per_iteration evaluation.
//!
//! Usage: cube_to_sphere [--n 14] [--relax 4] [--fall 4] [--after 1.5] [--oh 0.05]
//!                       [--variants 0,1,2,3,4,5,6,7]

#include "../surface_tension_common.hpp"

#include <Kokkos_Core.hpp>

#include <cstdio>
#include <numeric>
#include <string>

namespace
{

using Scalar = float;
using V = pfsph::Vec<3, Scalar>;

struct Metrics
{
    double sphericity = 0, roughness = 0;
    double filament = 0; //!< fraction with fewer than N_H / 3 neighbours within H
    int components = 0, largest = 0;
    double wall = 0;
    long long steps = 0;
    bool blown_up = false;
    double spread = 0; //!< final horizontal extent / (2 R)
};

//! fraction with fewer than `few` neighbours within H, connected components at `link`.
void neighbour_metrics( const std::vector<V>& x, double H, int few, double link, Metrics& m )
{
    const st::HostGrid<3, Scalar> grid( x, H );
    const int n = static_cast<int>( x.size() );
    int lonely = 0;
    std::vector<int> parent( n );
    std::iota( parent.begin(), parent.end(), 0 );
    auto find = [&]( int a ) {
        while ( parent[a] != a )
            a = parent[a] = parent[parent[a]];
        return a;
    };
    for ( int i = 0; i < n; ++i )
    {
        int count = 0;
        grid.for_neighbours( i, H, [&]( int j, const pfsph::Vec<3, double>&, double r ) {
            ++count;
            if ( r < link )
                parent[find( i )] = find( j );
        } );
        lonely += count < few ? 1 : 0;
    }
    std::vector<int> size( n, 0 );
    for ( int i = 0; i < n; ++i )
        size[find( i )] += 1;
    m.components = 0;
    m.largest = 0;
    for ( int i = 0; i < n; ++i )
        if ( size[i] > 0 )
        {
            ++m.components;
            m.largest = std::max( m.largest, size[i] );
        }
    m.filament = n ? double( lonely ) / n : 0;
}

template <class Force, class Filter>
Metrics run( double k, double support, bool curvature, int n, const st::Options& o )
{
    using Solver = pfsph::PcisphSolver<3, Scalar, Kokkos::DefaultExecutionSpace, pfsph::CubicSpline,
                                       Force, Filter>;
    Metrics out;
    // R = capillary length sqrt(sigma / (rho g)) = 2.67 mm: Bond number 1 on the plane
    const double rho = 1000, sigma = 0.07, g = 9.81;
    const double dx = std::sqrt( sigma / ( rho * g ) ) / ( 0.62035 * n );
    const pfsph::SurfaceTensionModel model( 3, pfsph::force_shape_of<Force>::value, dx, k,
                                            support );
    const double c_aa = model.cohesion_for( sigma, rho );
    const double c_wa = pfsph::adhesion_for_contact_angle( 90.0, c_aa );
    const double R = 0.62035 * n * dx;
    const double tc = std::sqrt( rho * R * R * R / sigma );
    const double H = model.interaction_radius();
    pfsph::PcisphConfig<3, Scalar> cfg;
    cfg.spacing = Scalar( dx );
    cfg.support_factor = Scalar( support );
    cfg.interaction_radius_factor = Scalar( model.k() );
    cfg.viscosity = Scalar( o.number( "--oh", 0.05 ) * std::sqrt( sigma * R / rho ) );
    cfg.solid_volume = pfsph::SolidVolume::rest;
    if ( curvature )
        cfg.surface_area_minimisation = Scalar( pfsph::akinci_gamma( c_aa, H ) );
    // 1 % of t_c; the solver bounds dt by the pair forces and the viscosity itself
    cfg.dt_max = Scalar( 1e-2 * tc );
    const double gap = o.number( "--fall", 4.0 ) * R; // between the sphere's bottom and the plane
    const double floor_y = -R - gap;                  // wall surface
    for ( int d = 0; d < 3; ++d )
    {
        cfg.domain_lo[d] = Scalar( -8 * R );
        cfg.domain_hi[d] = Scalar( 8 * R );
    }
    cfg.domain_lo[1] = Scalar( floor_y - 4 * dx );
    std::vector<pfsph::Phase> phases{ { "liquid", true, rho }, { "plane", false, rho } };
    pfsph::CoefficientMatrix c( 2 );
    c.set( 0, 0, c_aa );
    c.set( 0, 1, c_wa );
    st::Clock clock;

    // 1. relaxation without gravity (the plane is absent: no solid particles)
    Solver relax( cfg, phases, c );
    {
        const int counts[3] = { n, n, n };
        const double centre[3] = { 0, 0, 0 };
        auto x = st::block<3, Scalar>( counts, dx, centre );
        relax.set_particles( x, std::vector<V>( x.size(), V::zero() ),
                             std::vector<int>( x.size(), 0 ) );
    }
    while ( relax.time() < o.number( "--relax", 4.0 ) * tc )
    {
        ++out.steps;
        if ( relax.step().status != pfsph::StepReport::Status::ok )
        {
            out.blown_up = true;
            return out;
        }
    }
    auto s = st::snapshot( relax );
    const auto m = st::measure_drop( s, R, 16 ); // 16 x 4 solid-angle sectors
    out.sphericity = m.principal_ratio;
    out.roughness = m.sector_mean > 0 ? ( m.sector_max - m.sector_min ) / m.sector_mean : 0;

    // 2. fall onto the plane under gravity
    cfg.gravity = V{ { 0, Scalar( -g ), 0 } };
    Solver drop( cfg, phases, c );
    std::vector<V> xs;
    const int half = static_cast<int>( 4 * R / dx );
    for ( int l = 0; l < 3; ++l )
        for ( int i = -half; i < half; ++i )
            for ( int j = -half; j < half; ++j )
                xs.push_back( V{ { Scalar( ( i + 0.5 ) * dx ), Scalar( floor_y - ( l + 0.5 ) * dx ),
                                   Scalar( ( j + 0.5 ) * dx ) } } );
    for ( auto& p : s.x )
        for ( int d = 0; d < 3; ++d )
            p[d] -= Scalar( m.centre[d] );
    drop.set_particles( s.x, std::vector<V>( s.x.size(), V::zero() ),
                        std::vector<int>( s.x.size(), 0 ), xs, std::vector<int>( xs.size(), 1 ) );
    // free fall over the gap, then `after` t_c on the plane
    const double fall = std::sqrt( 2.0 * gap / g );
    while ( drop.time() < fall + o.number( "--after", 1.5 ) * tc )
    {
        ++out.steps;
        if ( drop.step().status != pfsph::StepReport::Status::ok )
        {
            out.blown_up = true;
            return out;
        }
    }
    out.wall = clock.seconds();
    const auto f = st::snapshot( drop );
    const int n_h = pfsph::lattice_neighbours( 3, H / dx );
    neighbour_metrics( f.x, H, n_h / 3, 1.5 * dx, out );
    double lo = 1e300, hi = -1e300;
    for ( const auto& p : f.x )
    {
        lo = std::min( lo, double( p[0] ) );
        hi = std::max( hi, double( p[0] ) );
    }
    out.spread = ( hi - lo ) / ( 2 * R );
    return out;
}

} // namespace

int main( int argc, char** argv )
{
    Kokkos::ScopeGuard guard( argc, argv );
    const st::Options o{ argc, argv };
    const int n = static_cast<int>( o.number( "--n", 14 ) );
    const double k_default = pfsph::default_interaction_radius_factor<3>();
    std::printf(
        "# 3D cube to sphere, then onto a plane (paper Fig. 1): cube %d^3 = %d particles, "
        "R = capillary length 2.67 mm (Bond 1), sigma = 0.07, rho = 1000, Oh = %g, relax %g "
        "t_c without gravity, fall %g R, then %g t_c on the plane (g = 9.81, adhesion for "
        "90 deg); float, per_iteration\n",
        n, n * n * n, o.number( "--oh", 0.05 ), o.number( "--relax", 4.0 ),
        o.number( "--fall", 4.0 ), o.number( "--after", 1.5 ) );
    std::printf( "# variant                    force   k      h/dx filter  sphericity  roughness  "
                 "filament_frac  components  largest  spread/2R  steps  wall[s]\n" );
    const std::string list = o.text( "--variants", "0,1,2,3,4,5,6,7" );
    struct Variant
    {
        const char* name;
        int force; // 0 cosine, 1 akinci
        bool refined, filter, large_support, curvature;
    };
    // (b) is the original model with a large neighbourhood: the SPH support h itself enlarged to
    // k h (h = 2.77 dx, about 88 neighbours), force radius = h. (e) is Akinci's force with
    // their surface-area minimisation (curvature force) at H = h.
    const Variant variants[8] = {
        { "(a) original cosine", 0, false, false, false, false },
        { "    refined cosine, no filter", 0, true, false, false, false },
        { "(c) refined cosine + filter", 0, true, true, false, false },
        { "(d) original Akinci", 1, false, false, false, false },
        { "    refined Akinci, no filter", 1, true, false, false, false },
        { "(f) refined Akinci + filter", 1, true, true, false, false },
        { "(b) cosine, large SPH support", 0, false, false, true, false },
        { "(e) original Akinci + curvature", 1, false, false, false, true } };
    for ( int v = 0; v < 8; ++v )
    {
        if ( list.find( char( '0' + v ) ) == std::string::npos )
            continue;
        const Variant& var = variants[v];
        const double k = var.refined ? k_default : 1.0001;
        const double support = var.large_support ? 2.0 * k_default : 2.0;
        Metrics m;
        const bool curv = var.curvature;
        if ( var.force == 0 )
            m = var.filter
                    ? run<pfsph::CosineForce, pfsph::AnisotropicFilter>( k, support, curv, n, o )
                    : run<pfsph::CosineForce, pfsph::NoFilter>( k, support, curv, n, o );
        else
            m = var.filter
                    ? run<pfsph::AkinciForce, pfsph::AnisotropicFilter>( k, support, curv, n, o )
                    : run<pfsph::AkinciForce, pfsph::NoFilter>( k, support, curv, n, o );
        std::printf(
            "%-30s %-7s %6.4f %4.2f %-7s %10.4f %10.4f %14.4f %11d %8d %10.3f %6lld %8.1f %s\n",
            var.name, var.force == 0 ? "cosine" : "akinci", k, support, var.filter ? "on" : "off",
            m.sphericity, m.roughness, m.filament, m.components, m.largest, m.spread, m.steps,
            m.wall, m.blown_up ? "BLOWN UP" : "" );
        std::fflush( stdout );
    }
    return 0;
}
