//! 2D static shear modulus of a cohesive pair-force packing (docs/PAIRWISE_FORCE.md 6d).
//! The stress of a particle packing is the Irving-Kirkwood virial of the solver's pair
//! accelerations: the SPH pressure pairs (Eq. 4 with the solver's gradient normalisation gamma)
//! and the cohesion pairs (Eq. 3), P = (m / 2A) sum_j x_ij (x) a_ij per particle of area A.
//! A small affine strain F is applied to the positions with the pressures and densities held
//! (to first order in the strain they do not change on a Bravais lattice: theta is even in the
//! strain), and the shear modulus is the slope of the restoring stress:
//!   simple shear x += g y:             G_s = -d P_xy / d g,
//!   pure shear x (1 + e), y / (1 + e): G_p = -d (P_xx - P_yy) / d e / 4,
//! by central differences at +-strain. Reported in units of sigma / H, sigma the mean-field
//! tension of the cohesion c (sigma = lambda_mf rho^2 c), so G H / sigma is geometric.
//!
//! Lattice mode (default): an infinite square (or --hexagonal, same area per particle) lattice
//! of spacing dx, the pressure p0 chosen so that the isotropic stress vanishes (the bulk of a
//! large drop); the columns split G into its pressure and cohesion parts. The same sums with
//! the lattice replaced by a continuous uniform distribution (polar quadrature) give the
//! continuum value, which must be zero (a check of the method; column G_cont).
//! Drop mode (--drop R/H): a square block relaxes to a drop with the solver (3 t_c, Oh = 0.1,
//! as oscillating_drop), and the stress is summed over the particles within R - max(h, H) - dx
//! of the centre with the solver's own pressures and densities.
//!
//! Usage: shear_modulus [--supports 2,2.5,3,4] [--ks 0,2] [--kernel cubic|wendland]
//!                      [--strain 1e-4] [--hexagonal] [--drop R/H] [--tc 3]
//!                      [--force cosine|akinci] [--raw]
//! k = 0 is the default (80/30)^(1/2). Double precision. With --drop, --supports and --ks take
//! one value each.

#include "../surface_tension_common.hpp"

#include <pfsph/kernels/wendland.hpp>

#include <Kokkos_Core.hpp>

#include <cstdio>
#include <string>

namespace
{

using V = pfsph::Vec<2, double>;
using M = pfsph::Mat<2, double>;

struct Moduli
{
    double simple = 0, pure = 0;     //!< G_s, G_p (total)
    double simple_p = 0, pure_p = 0; //!< pressure-pair parts
    double simple_c = 0, pure_c = 0; //!< cohesion-pair parts
};

M strain_matrix( bool simple, double e )
{
    M f = M::zero();
    if ( simple )
    {
        f.a[0][0] = f.a[1][1] = 1;
        f.a[0][1] = e;
    }
    else
    {
        f.a[0][0] = 1 + e;
        f.a[1][1] = 1 / ( 1 + e );
    }
    return f;
}

V apply( const M& f, const V& x )
{
    return V{ { f.a[0][0] * x[0] + f.a[0][1] * x[1], f.a[1][0] * x[0] + f.a[1][1] * x[1] } };
}

//! Moduli from a stress function stress(F, part) (part 0 pressure pairs, 1 cohesion pairs).
template <class Stress>
Moduli moduli( Stress&& stress, double e )
{
    Moduli out;
    double s[2][2], p[2][2];
    for ( int part = 0; part < 2; ++part )
    {
        const M sp = stress( strain_matrix( true, e ), part ),
                sm = stress( strain_matrix( true, -e ), part );
        const M pp = stress( strain_matrix( false, e ), part ),
                pm = stress( strain_matrix( false, -e ), part );
        s[part][0] = -( sp.a[0][1] - sm.a[0][1] ) / ( 2 * e );
        p[part][0] = -( ( pp.a[0][0] - pp.a[1][1] ) - ( pm.a[0][0] - pm.a[1][1] ) ) / ( 8 * e );
    }
    out.simple_p = s[0][0];
    out.simple_c = s[1][0];
    out.pure_p = p[0][0];
    out.pure_c = p[1][0];
    out.simple = out.simple_p + out.simple_c;
    out.pure = out.pure_p + out.pure_c;
    return out;
}

template <template <int, class> class Kernel, class Force>
using SolverOf = pfsph::PcisphSolver<2, double, Kokkos::DefaultExecutionSpace, Kernel, Force>;

struct Setup
{
    double rho = 1000, dx = 1e-4, support = 2, k = 0, c = 0, sigma = 0, H = 0;
};

template <template <int, class> class Kernel, class Force>
pfsph::PcisphConfig<2, double> config_for( const Setup& u, double R, double oh )
{
    pfsph::PcisphConfig<2, double> cfg;
    cfg.spacing = u.dx;
    cfg.support_factor = u.support;
    if ( u.k > 0 )
        cfg.interaction_radius_factor = u.k;
    cfg.viscosity = oh * std::sqrt( u.sigma * R / u.rho );
    cfg.dt_max = 1e-2 * std::sqrt( u.rho * R * R * R / u.sigma );
    cfg.domain_lo = V{ { -3 * R, -3 * R } };
    cfg.domain_hi = V{ { 3 * R, 3 * R } };
    return cfg;
}

//! Lattice (or continuum) stress per unit area with p0 chosen for zero isotropic stress.
template <template <int, class> class Kernel, class Force>
struct LatticeStress
{
    std::vector<V> sites;       //!< lattice vectors x_ij (continuum: quadrature points)
    std::vector<double> weight; //!< area weight of each site / area per particle
    double h, H, v0, gamma, rho, c, p0 = 0, theta = 1;
    double area = 1; //!< area per particle, dx^2
    Kernel<2, double> w;

    //! part 0: pressure pairs per unit p0 / theta^2; part 1: cohesion pairs.
    M raw( const M& f, int part ) const
    {
        M s = M::zero();
        const double m = rho * v0;
        for ( std::size_t n = 0; n < sites.size(); ++n )
        {
            const V x = apply( f, sites[n] );
            const double r = std::sqrt( pfsph::squared_norm( x ) );
            if ( !( r > 0 ) )
                continue;
            V a = V::zero();
            if ( part == 0 && r < h )
                a = w.gradient( x, r ) * ( -v0 / ( gamma * rho ) * 2.0 );
            if ( part == 1 && r < H )
                a = x * ( c * rho * v0 * Force::shape( r, H ) / r );
            s.add_outer( x, a, 0.5 * m * weight[n] / area );
        }
        return s;
    }
    M operator()( const M& f, int part ) const
    {
        M s = raw( f, part );
        if ( part == 0 )
            s *= p0 / ( theta * theta );
        return s;
    }
    void balance()
    {
        double t = 0;
        for ( std::size_t n = 0; n < sites.size(); ++n )
            t += weight[n] * v0 * w.value( std::sqrt( pfsph::squared_norm( sites[n] ) ) );
        theta = t + ( continuum ? 0.0 : v0 * w.value( 0.0 ) );
        const M id = M::identity();
        const M a = raw( id, 0 ), b = raw( id, 1 );
        // trace(p0 / theta^2 a + b) = 0
        p0 = -( b.a[0][0] + b.a[1][1] ) / ( a.a[0][0] + a.a[1][1] ) * theta * theta;
    }
    bool continuum = false;
};

template <template <int, class> class Kernel, class Force>
LatticeStress<Kernel, Force> make_lattice( const Setup& u, bool hexagonal, bool continuum )
{
    SolverOf<Kernel, Force> solver( config_for<Kernel, Force>( u, 1e-3, 0.1 ),
                                    { { "liquid", true, u.rho } }, [&] {
                                        pfsph::CoefficientMatrix cm( 1 );
                                        cm.set( 0, 0, u.c );
                                        return cm;
                                    }() );
    LatticeStress<Kernel, Force> l;
    l.h = solver.support();
    l.H = solver.interaction_radius();
    l.v0 = solver.rest_volume();
    l.gamma = solver.gradient_normalisation();
    l.rho = u.rho;
    l.c = u.c;
    l.w = Kernel<2, double>::with_support( l.h );
    l.continuum = continuum;
    l.area = u.dx * u.dx;
    const double range = 1.1 * std::max( l.h, l.H );
    if ( continuum )
    {
        // polar midpoint quadrature of the uniform density 1 / dx^2
        const int nr = 4000, nt = 64;
        for ( int a = 0; a < nr; ++a )
            for ( int b = 0; b < nt; ++b )
            {
                const double r = ( a + 0.5 ) * range / nr;
                const double t = ( b + 0.5 ) * 2 * pfsph::pi<double> / nt;
                l.sites.push_back( V{ { r * std::cos( t ), r * std::sin( t ) } } );
                l.weight.push_back( r * ( range / nr ) * ( 2 * pfsph::pi<double> / nt ) /
                                    ( u.dx * u.dx ) );
            }
    }
    else
    {
        const double a = hexagonal ? u.dx * std::sqrt( 2.0 / std::sqrt( 3.0 ) ) : u.dx;
        const V e1{ { a, 0 } };
        const V e2 = hexagonal ? V{ { 0.5 * a, 0.5 * std::sqrt( 3.0 ) * a } } : V{ { 0, a } };
        const int nmax = static_cast<int>( range / ( hexagonal ? 0.8 * a : a ) ) + 2;
        for ( int i = -nmax; i <= nmax; ++i )
            for ( int j = -nmax; j <= nmax; ++j )
            {
                const V x = e1 * double( i ) + e2 * double( j );
                const double r = std::sqrt( pfsph::squared_norm( x ) );
                if ( ( i != 0 || j != 0 ) && r < range )
                {
                    l.sites.push_back( x );
                    l.weight.push_back( 1.0 );
                }
            }
    }
    l.balance();
    return l;
}

template <template <int, class> class Kernel, class Force>
void lattice_rows( const st::Options& o, const char* kname )
{
    const auto supports = o.numbers( "--supports", "2,2.5,3,4" );
    const auto ks = o.numbers( "--ks", "0,2" );
    const double e = o.number( "--strain", 1e-4 );
    const bool hex = o.has( "--hexagonal" );
    for ( double k : ks )
        for ( double sup : supports )
        {
            Setup u;
            u.support = sup;
            const pfsph::SurfaceTensionModel model( 2, pfsph::force_shape_of<Force>::value, u.dx, k,
                                                    sup, true );
            u.k = model.k();
            u.H = model.interaction_radius();
            u.sigma = 0.07;
            u.c = model.cohesion_for( u.sigma, u.rho ); // mean field: sigma = lambda_mf rho^2 c
            const auto lat = make_lattice<Kernel, Force>( u, hex, false );
            const auto con = make_lattice<Kernel, Force>( u, hex, true );
            const Moduli g = moduli( lat, e );
            const Moduli gc = moduli( con, e );
            const double unit = u.sigma / u.H;
            const M id = M::identity();
            const M sp = lat( id, 0 );
            const double p_bulk = 0.5 * ( sp.a[0][0] + sp.a[1][1] );
            std::printf( "%-9s %6.3f %5.2f %6.2f %5zu %9.4f %10.5f %10.5f %10.4f %10.4f %10.4f "
                         "%10.4f %11.2e %11.2e\n",
                         kname, u.k, sup, u.H / u.dx, lat.sites.size(), p_bulk / unit,
                         g.simple / unit, g.pure / unit, g.simple_p / unit, g.simple_c / unit,
                         g.pure_p / unit, g.pure_c / unit, gc.simple / unit, gc.pure / unit );
            std::fflush( stdout );
        }
}

template <template <int, class> class Kernel, class Force>
void drop_row( const st::Options& o, const char* kname )
{
    Setup u;
    u.support = o.number( "--supports", 2.0 );
    const double k = o.number( "--ks", 0.0 );
    const pfsph::SurfaceTensionModel model( 2, pfsph::force_shape_of<Force>::value, u.dx, k,
                                            u.support, true );
    u.k = model.k();
    u.H = model.interaction_radius();
    u.sigma = 0.07;
    u.c = model.cohesion_for( u.sigma, u.rho );
    const double rH = o.number( "--drop", 5.0 );
    const int n =
        static_cast<int>( std::lround( std::sqrt( pfsph::pi<double> ) * rH * u.H / u.dx ) );
    const double R = n * u.dx / std::sqrt( pfsph::pi<double> );
    const double tc = std::sqrt( u.rho * R * R * R / u.sigma );
    pfsph::CoefficientMatrix cm( 1 );
    cm.set( 0, 0, u.c );
    SolverOf<Kernel, Force> solver( config_for<Kernel, Force>( u, R, 0.1 ),
                                    { { "liquid", true, u.rho } }, cm );
    const int counts[3] = { n, n, 1 };
    const double centre[3] = { 0, 0, 0 };
    auto x = st::block<2, double>( counts, u.dx, centre );
    solver.set_particles( x, std::vector<V>( x.size(), V::zero() ),
                          std::vector<int>( x.size(), 0 ) );
    st::Clock clock;
    long long steps = 0;
    while ( solver.time() < o.number( "--tc", 3.0 ) * tc )
    {
        ++steps;
        if ( solver.step().status != pfsph::StepReport::Status::ok )
        {
            std::printf( "# BLOWN UP after %lld steps\n", steps );
            return;
        }
    }
    const double wall = clock.seconds();
    auto s = st::snapshot( solver );
    const auto m0 = st::measure_drop( s, R );
    const double h = solver.support(), H = solver.interaction_radius(), v0 = solver.rest_volume();
    const double r_in = R - std::max( h, H ) - u.dx;
    std::vector<int> inner;
    double area = 0;
    for ( std::size_t i = 0; i < s.x.size(); ++i )
    {
        const double dx0 = s.x[i][0] - m0.centre[0], dy0 = s.x[i][1] - m0.centre[1];
        if ( dx0 * dx0 + dy0 * dy0 < r_in * r_in )
        {
            inner.push_back( static_cast<int>( i ) );
            area += v0 / s.theta[i];
        }
    }
    for ( auto& v : s.v )
        v = V::zero();
    // The PCISPH pressure of one step cycles by up to 25 % (docs 6.3); scale it so that the
    // interior isotropic stress vanishes, as in the lattice mode (the Laplace pressure, 0.2
    // sigma / H at R/H = 5, is left out). --raw keeps the step's own pressures.
    double scale = 1;
    auto stress = [&]( const M& f, int part ) {
        auto t = s;
        for ( auto& p : t.x )
        {
            const V d = apply( f, V{ { p[0] - m0.centre[0], p[1] - m0.centre[1] } } );
            p = V{ { m0.centre[0] + d[0], m0.centre[1] + d[1] } };
        }
        // part 0: pressure pairs only (c = 0); part 1: cohesion only (pressures zero)
        for ( auto& p : t.p )
            p = part == 1 ? 0.0 : p * scale;
        const auto S = st::virial_tensors( solver, t, part == 0 ? 0.0 : u.c, u.rho );
        M sum = M::zero();
        for ( int i : inner )
            for ( int a = 0; a < 2; ++a )
                for ( int b = 0; b < 2; ++b )
                    sum.a[a][b] += S[i].a[a][b];
        sum *= 1.0 / area;
        return sum;
    };
    const M id = M::identity();
    const M p0 = stress( id, 0 ), p1 = stress( id, 1 );
    if ( !o.has( "--raw" ) )
        scale = -( p1.a[0][0] + p1.a[1][1] ) / ( p0.a[0][0] + p0.a[1][1] );
    const Moduli g = moduli( stress, o.number( "--strain", 1e-4 ) );
    const double unit = u.sigma / u.H;
    std::printf( "# drop R/H %.2f (R/dx %.1f, %zu particles, %zu inside r < %.1f dx), %lld steps, "
                 "%.1f s; interior P_pressure %.4f, P_total %.4f sigma/H, P_total R / sigma "
                 "%.4f, theta %.4f; pressures scaled by %.4f\n",
                 rH, R / u.dx, s.x.size(), inner.size(), r_in / u.dx, steps, wall,
                 0.5 * ( p0.a[0][0] + p0.a[1][1] ) / unit,
                 0.5 * ( p0.a[0][0] + p0.a[1][1] + p1.a[0][0] + p1.a[1][1] ) / unit,
                 0.5 * ( p0.a[0][0] + p0.a[1][1] + p1.a[0][0] + p1.a[1][1] ) * R / u.sigma,
                 inner.empty() ? 0.0 : inner.size() * v0 / area, scale );
    std::printf( "%-9s %6.3f %5.2f %6.2f %5s %9s %10.5f %10.5f %10.4f %10.4f %10.4f %10.4f "
                 "  G_p R/sigma %.4f\n",
                 kname, u.k, u.support, u.H / u.dx, "drop", "", g.simple / unit, g.pure / unit,
                 g.simple_p / unit, g.simple_c / unit, g.pure_p / unit, g.pure_c / unit,
                 g.pure * R / u.sigma );
}

} // namespace

int main( int argc, char** argv )
{
    Kokkos::ScopeGuard guard( argc, argv );
    const st::Options o{ argc, argv };
    const bool wendland = o.text( "--kernel", "cubic" ) == "wendland";
    const char* kname = wendland ? "wendland" : "cubic";
    std::printf( "# 2D shear modulus, %s force, double, strain %g, %s; units sigma / H "
                 "(sigma the mean-field tension of c)\n",
                 o.text( "--force", "cosine" ).c_str(), o.number( "--strain", 1e-4 ),
                 o.has( "--drop" )
                     ? "relaxed drop"
                     : ( o.has( "--hexagonal" ) ? "hexagonal lattice" : "square lattice" ) );
    std::printf( "# kernel       k  h/dx   H/dx sites  P_bulk    G_s        G_p        G_s,p      "
                 "G_s,c      G_p,p      G_p,c      G_s,cont    G_p,cont\n" );
    const bool akinci = o.text( "--force", "cosine" ) == "akinci";
    if ( o.has( "--drop" ) )
    {
        if ( akinci )
            wendland ? drop_row<pfsph::WendlandC2, pfsph::AkinciForce>( o, kname )
                     : drop_row<pfsph::CubicSpline, pfsph::AkinciForce>( o, kname );
        else
            wendland ? drop_row<pfsph::WendlandC2, pfsph::CosineForce>( o, kname )
                     : drop_row<pfsph::CubicSpline, pfsph::CosineForce>( o, kname );
        return 0;
    }
    if ( akinci )
        wendland ? lattice_rows<pfsph::WendlandC2, pfsph::AkinciForce>( o, kname )
                 : lattice_rows<pfsph::CubicSpline, pfsph::AkinciForce>( o, kname );
    else
        wendland ? lattice_rows<pfsph::WendlandC2, pfsph::CosineForce>( o, kname )
                 : lattice_rows<pfsph::CubicSpline, pfsph::CosineForce>( o, kname );
    return 0;
}
