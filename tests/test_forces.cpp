//! Tests of the forces: the interaction shapes f(r) (paper Eq. 6 and Akinci et al. 2013), the
//! pairwise interaction force of the solver against a brute-force sum of Eq. (3), its pairwise
//! antisymmetry f_ij = -f_ji (total interaction force zero), antisymmetry of the pressure
//! force (and the same pressure from stored or evaluated kernel gradients), and total momentum over
//! 50 full PCISPH steps, without and with the anisotropic filter (which breaks exact antisymmetry
//! by design: its drift is measured), and the time-step bounds of the pair forces and the
//! viscosity. 2D and 3D, double and float (conservation bounds in float are round-off bounds,
//! stated per test).

#include "test_support.hpp"

#include <pfsph/kernels/cubic_spline.hpp>
#include <pfsph/models/anisotropic_filter.hpp>
#include <pfsph/models/calibration.hpp>
#include <pfsph/models/coefficients.hpp>
#include <pfsph/models/interaction_force.hpp>
#include <pfsph/solvers/pcisph.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace
{

using exec = Kokkos::DefaultExecutionSpace;
using pfsph_test::tolerance;

template <class T>
class ForceTest : public ::testing::Test
{};

using ForceCases = ::testing::Types<pfsph_test::Case2d, pfsph_test::Case3d, pfsph_test::Case2f,
                                    pfsph_test::Case3f>;
TYPED_TEST_SUITE( ForceTest, ForceCases, pfsph_test::CaseNames );

template <class Case, class Force, class Filter = pfsph::NoFilter>
using SolverOf = pfsph::PcisphSolver<Case::dim, typename Case::scalar_type, exec,
                                     pfsph::CubicSpline, Force, Filter>;

// ---------------------------------------------------------------------------------------------
// Shapes
// ---------------------------------------------------------------------------------------------

//! Lipschitz check: |f(r + d) - f(r)| <= L d (+ round-off) on a fine grid of [0, 1.2 H].
template <class Force, class Scalar>
void expect_continuous( Scalar H, double lipschitz )
{
    const double eps = std::numeric_limits<Scalar>::epsilon();
    const int n = 3000;
    for ( int k = 0; k < n; ++k )
    {
        const Scalar a = Scalar( 1.2 * double( H ) * k / n );
        const Scalar b = Scalar( 1.2 * double( H ) * ( k + 1 ) / n );
        const double jump =
            std::fabs( double( Force::shape( b, H ) ) - double( Force::shape( a, H ) ) );
        EXPECT_LE( jump, lipschitz / double( H ) * ( double( b ) - double( a ) ) + 8 * eps )
            << Force::name << " jumps between q = " << a / H << " and " << b / H;
    }
}

// Cosine (Eq. 6): f(0) = 1, repulsive (f > 0) below H/3, attractive (f < 0) between H/3 and H,
// zero at H/3 and for r >= H, continuous (also at H, where cos(3 pi / 2) = 0).
TYPED_TEST( ForceTest, CosineShape )
{
    using Scalar = typename TypeParam::scalar_type;
    using F = pfsph::CosineForce;
    const double eps = std::numeric_limits<Scalar>::epsilon();
    for ( const double h_large : { 0.05, 1.0, 7.0 } )
    {
        const Scalar H = Scalar( h_large );
        EXPECT_EQ( F::shape( Scalar( 0 ), H ), Scalar( 1 ) );
        EXPECT_NEAR( double( F::shape( H / Scalar( 3 ), H ) ), 0.0, 8 * eps );
        EXPECT_NEAR( double( F::shape( Scalar( 2 ) * H / Scalar( 3 ), H ) ), -1.0, 8 * eps );
        for ( const double q : { 1.0, 1.0 + 1e-6, 2.0, 1e6 } )
            EXPECT_EQ( F::shape( Scalar( q * h_large ), H ), Scalar( 0 ) ) << "q = " << q;
        EXPECT_NEAR( double( F::shape( Scalar( ( 1 - 1e-4 ) * h_large ), H ) ), 0.0, 1e-3 );
        for ( int k = 1; k < 100; ++k )
        {
            const double q = k / 100.0;
            const double f = double( F::shape( Scalar( q * h_large ), H ) );
            if ( q < 1.0 / 3 - 1e-3 )
            {
                EXPECT_GT( f, 0.0 ) << "q = " << q;
            }
            else if ( q > 1.0 / 3 + 1e-3 )
            {
                EXPECT_LT( f, 0.0 ) << "q = " << q;
            }
        }
        expect_continuous<F>( H, 1.5 * pfsph::pi<double> );
    }
}

// Akinci et al. 2013, scaled to f(0) = 1: f = -64 C(r) / H^6. The sign change is where
// 2 (H-r)^3 r^3 = H^6 / 64, i.e. q0 = (1 - sqrt(1 - 4 * 2^(-7/3))) / 2 = 0.27290 (not at H/2):
// repulsive below q0, attractive from q0 to H, strongest attraction f = -1 exactly at H/2,
// where the two branches of the spline meet continuously.
TYPED_TEST( ForceTest, AkinciShape )
{
    using Scalar = typename TypeParam::scalar_type;
    using F = pfsph::AkinciForce;
    const double eps = std::numeric_limits<Scalar>::epsilon();
    const double q0 = ( 1.0 - std::sqrt( 1.0 - 4.0 * std::pow( 2.0, -7.0 / 3.0 ) ) ) / 2.0;
    for ( const double h_large : { 0.05, 1.0, 7.0 } )
    {
        const Scalar H = Scalar( h_large );
        EXPECT_NEAR( double( F::shape( Scalar( 0 ), H ) ), 1.0, 8 * eps );
        EXPECT_NEAR( double( F::shape( Scalar( q0 * h_large ), H ) ), 0.0, 64 * eps );
        EXPECT_NEAR( double( F::shape( Scalar( 0.5 * h_large ), H ) ), -1.0, 64 * eps );
        for ( const double q : { 1.0, 1.0 + 1e-6, 2.0, 1e6 } )
            EXPECT_EQ( F::shape( Scalar( q * h_large ), H ), Scalar( 0 ) ) << "q = " << q;
        double lowest = 0;
        for ( int k = 1; k < 1000; ++k )
        {
            const double q = k / 1000.0;
            const double f = double( F::shape( Scalar( q * h_large ), H ) );
            lowest = std::min( lowest, f );
            if ( q < q0 - 1e-3 )
            {
                EXPECT_GT( f, 0.0 ) << "q = " << q;
            }
            else if ( q > q0 + 1e-3 )
            {
                EXPECT_LT( f, 0.0 ) << "q = " << q;
            }
        }
        EXPECT_NEAR( lowest, -1.0, 64 * eps ) << "the minimum is at H/2";
        // Both branches meet at H/2: values just below and just above agree.
        const double d = tolerance<Scalar>( 1e-9, 1e-4 );
        EXPECT_NEAR( double( F::shape( Scalar( ( 0.5 - d ) * h_large ), H ) ),
                     double( F::shape( Scalar( ( 0.5 + d ) * h_large ), H ) ), 1e-6 );
        expect_continuous<F>( H, 8.0 );
    }
}

TYPED_TEST( ForceTest, NoForceIsZero )
{
    using Scalar = typename TypeParam::scalar_type;
    EXPECT_FALSE( pfsph::NoForce::enabled );
    EXPECT_TRUE( pfsph::CosineForce::enabled );
    EXPECT_TRUE( pfsph::AkinciForce::enabled );
    for ( const double r : { 0.0, 0.1, 0.9, 2.0 } )
        EXPECT_EQ( pfsph::NoForce::shape( Scalar( r ), Scalar( 1 ) ), Scalar( 0 ) );
}

// ---------------------------------------------------------------------------------------------
// Solver: scenes and measurements
// ---------------------------------------------------------------------------------------------

//! Two fluids (rest densities 1000 and 400) and a solid phase; coefficients symmetric and
//! scaled by 1 / (rho0 dx^Dim) so accelerations are O(10 m/s^2) in both dimensions.
template <int Dim>
pfsph::CoefficientMatrix three_phase_coefficients( double dx )
{
    const double s = 1.0 / ( 1000.0 * std::pow( dx, Dim ) );
    return pfsph::CoefficientMatrix(
        3, { 2.0 * s, 0.7 * s, 1.3 * s, 0.7 * s, 3.0 * s, 0.4 * s, 1.3 * s, 0.4 * s, 1.1 * s } );
}

std::vector<pfsph::Phase> three_phases()
{
    std::vector<pfsph::Phase> phases( 3 );
    phases[0] = { "water", true, 1000.0 };
    phases[1] = { "light", true, 400.0 };
    phases[2] = { "wall", false, 0.0 };
    return phases;
}

template <int Dim, class Scalar>
pfsph::PcisphConfig<Dim, Scalar> base_config( double dx )
{
    pfsph::PcisphConfig<Dim, Scalar> config;
    config.spacing = Scalar( dx );
    // Small enough that the per-step cell scan stays cheap (it is O(cells) in 3D).
    config.domain_lo = pfsph_test::constant_vec<Dim, Scalar>( -0.1 );
    config.domain_hi = pfsph_test::constant_vec<Dim, Scalar>( 0.8 );
    return config;
}

//! Mass of each (sorted) fluid particle: rest_density(phase) * V0.
template <class Solver>
std::vector<double> masses( const Solver& solver )
{
    const auto ph = pfsph_test::host_copy( solver.fluid().phase );
    std::vector<double> m( solver.fluid().count );
    for ( int i = 0; i < solver.fluid().count; ++i )
        m[i] = solver.phases()[ph( i )].rest_density * double( solver.rest_volume() );
    return m;
}

//! |sum_i m_i a_i| / sum_i m_i |a_i| for a per-particle vector View.
template <int Dim, class Solver, class View>
double relative_net( const Solver& solver, const View& a )
{
    const auto ah = pfsph_test::host_copy( a );
    const auto m = masses( solver );
    double net[3] = { 0, 0, 0 }, total = 0;
    for ( int i = 0; i < solver.fluid().count; ++i )
    {
        for ( int d = 0; d < Dim; ++d )
            net[d] += m[i] * double( ah( i )[d] );
        total += m[i] * std::sqrt( double( pfsph::squared_norm( ah( i ) ) ) );
    }
    EXPECT_GT( total, 0.0 ) << "degenerate test: no force at all";
    return std::sqrt( net[0] * net[0] + net[1] * net[1] + net[2] * net[2] ) / total;
}

//! A random cloud in [0, extent]^Dim of n fluid particles (every third of the light fluid,
//! phase 1, the rest water) at rest, and n / 4 solid particles (phase 2) in the same box.
template <int Dim, class Scalar>
struct ThreePhaseCloud
{
    std::vector<pfsph::Vec<Dim, Scalar>> x;
    std::vector<int> phase;
    std::vector<pfsph::Vec<Dim, Scalar>> v;
    std::vector<pfsph::Vec<Dim, Scalar>> xs;
    std::vector<int> solid_phase;

    //! Gives `solver` the cloud with the fluid at `fluid_x` (the cloud's own x, or moved).
    template <class Solver>
    void place( Solver& solver, const std::vector<pfsph::Vec<Dim, Scalar>>& fluid_x ) const
    {
        solver.set_particles( fluid_x, v, phase, xs, solid_phase );
    }
};

template <int Dim, class Scalar>
ThreePhaseCloud<Dim, Scalar> three_phase_cloud( unsigned seed, double extent, int n )
{
    std::mt19937 rng( seed );
    const auto lo = pfsph_test::constant_vec<Dim, Scalar>( 0.0 );
    const auto hi = pfsph_test::constant_vec<Dim, Scalar>( extent );
    ThreePhaseCloud<Dim, Scalar> c;
    c.x = pfsph_test::random_cloud<Dim, Scalar>( rng, lo, hi, n );
    c.phase.resize( n );
    for ( int i = 0; i < n; ++i )
        c.phase[i] = i % 3 == 0 ? 1 : 0;
    c.v.assign( n, pfsph::Vec<Dim, Scalar>::zero() );
    c.xs = pfsph_test::random_cloud<Dim, Scalar>( rng, lo, hi, n / 4 );
    c.solid_phase.assign( c.xs.size(), 2 );
    return c;
}

// The solver's interaction acceleration equals the brute-force sum of Eq. (3),
// a_i = sum_j c_ij m_j f(r_ij) x_ij / r_ij over fluid and solid neighbours within k h
// (m_j = rho0_j V0 for fluid, rho0_i V_b for solid: Akinci's boundary mass), per particle.
template <class Case, class Force>
void check_interaction_against_brute_force()
{
    using Scalar = typename Case::scalar_type;
    using vec_type = typename Case::vec_type;
    constexpr int Dim = Case::dim;
    using Solver = SolverOf<Case, Force>;
    const double dx = 0.02;
    const auto cloud =
        three_phase_cloud<Dim, Scalar>( 21, Dim == 2 ? 0.4 : 0.2, Dim == 2 ? 400 : 1000 );
    Solver solver( base_config<Dim, Scalar>( dx ), three_phases(),
                   three_phase_coefficients<Dim>( dx ) );
    cloud.place( solver, cloud.x );
    solver.update_neighbours();
    solver.compute_non_pressure();

    const int nf = solver.fluid().count;
    const auto fx = pfsph_test::host_copy( solver.fluid().x );
    const auto fph = pfsph_test::host_copy( solver.fluid().phase );
    const auto sx = pfsph_test::host_copy( solver.solid().x );
    const auto vb = pfsph_test::host_copy( solver.solid().volume );
    const auto sph = pfsph_test::host_copy( solver.solid().phase );
    const auto a = pfsph_test::host_copy( solver.interaction_acceleration() );
    const auto& c = solver.coefficients();
    const auto& phases = solver.phases();
    const double H = double( solver.interaction_radius() );
    const double v0 = double( solver.rest_volume() );
    int bad = 0;
    for ( int i = 0; i < nf; ++i )
    {
        double want[3] = { 0, 0, 0 }, scale = 0;
        auto add = [&]( const vec_type& xj, double cm ) {
            double d[3] = { 0, 0, 0 }, r2 = 0;
            for ( int k = 0; k < Dim; ++k )
            {
                d[k] = double( fx( i )[k] ) - double( xj[k] );
                r2 += d[k] * d[k];
            }
            const double r = std::sqrt( r2 );
            if ( !( r > 0 ) || !( r < H ) )
                return;
            const double f = cm * double( Force::shape( Scalar( r ), Scalar( H ) ) ) / r;
            for ( int k = 0; k < Dim; ++k )
                want[k] += f * d[k];
            scale += std::fabs( f ) * r;
        };
        for ( int j = 0; j < nf; ++j )
            if ( j != i )
                add( fx( j ), c( fph( i ), fph( j ) ) * phases[fph( j )].rest_density * v0 );
        for ( int b = 0; b < solver.solid().count; ++b )
            add( sx( b ), c( fph( i ), sph( b ) ) * phases[fph( i )].rest_density * vb( b ) );
        for ( int k = 0; k < Dim; ++k )
            if ( !( std::fabs( double( a( i )[k] ) - want[k] ) <=
                    tolerance<Scalar>( 1e-11, 2e-5 ) * scale ) &&
                 bad++ < 5 )
                ADD_FAILURE() << Force::name << ": particle " << i << " component " << k
                              << ": solver " << a( i )[k] << ", brute force " << want[k]
                              << " (scale " << scale << ")";
    }
    EXPECT_EQ( bad, 0 );
}

TYPED_TEST( ForceTest, InteractionMatchesBruteForce )
{
    check_interaction_against_brute_force<TypeParam, pfsph::CosineForce>();
    check_interaction_against_brute_force<TypeParam, pfsph::AkinciForce>();
}

// The pair potential: Phi(H) = 0, -dPhi/dr = f (central differences) for both shapes; the
// solver's interaction energy equals the brute-force sum of c_ij m_i m_j Phi(r_ij) over the
// pairs of a random cloud of two fluids and a solid, and (double) its finite-difference
// gradient with respect to one particle's position is minus the force the solver applies.
template <class Case, class Force>
void check_interaction_energy()
{
    using Scalar = typename Case::scalar_type;
    using vec_type = typename Case::vec_type;
    constexpr int Dim = Case::dim;
    using Solver = SolverOf<Case, Force>;
    {
        const double H = 0.7, dr = 1e-6;
        EXPECT_EQ( double( Force::potential( Scalar( H ), Scalar( H ) ) ), 0.0 );
        for ( int k = 1; k < 200; ++k )
        {
            const double r = H * k / 200.0;
            const double slope = ( Force::template potential<double>( r + dr, H ) -
                                   Force::template potential<double>( r - dr, H ) ) /
                                 ( 2 * dr );
            EXPECT_NEAR( -slope, Force::template shape<double>( r, H ), 1e-7 )
                << Force::name << " at q = " << r / H;
        }
    }
    const double dx = 0.02;
    const double extent = Dim == 2 ? 0.3 : 0.16;
    const int n = Dim == 2 ? 300 : 600;
    const auto cloud = three_phase_cloud<Dim, Scalar>( 23, extent, n );
    const auto& x = cloud.x;
    const auto& phase = cloud.phase;
    Solver solver( base_config<Dim, Scalar>( dx ), three_phases(),
                   three_phase_coefficients<Dim>( dx ) );
    auto energy_at = [&]( const std::vector<vec_type>& positions ) {
        cloud.place( solver, positions );
        solver.update_neighbours();
        return solver.interaction_energy();
    };
    // before any neighbour build (the energy bins the particles itself) and after one
    cloud.place( solver, x );
    const double unsorted = solver.interaction_energy();
    const double energy = energy_at( x );
    const auto& c = solver.coefficients();
    const auto& phases = solver.phases();
    const double H = double( solver.interaction_radius() );
    const double v0 = double( solver.rest_volume() );
    const auto sx = pfsph_test::host_copy( solver.solid().x );
    const auto vb = pfsph_test::host_copy( solver.solid().volume );
    const auto sph = pfsph_test::host_copy( solver.solid().phase );
    auto pair = [&]( const vec_type& a, const vec_type& b, double cmm ) {
        double r2 = 0;
        for ( int k = 0; k < Dim; ++k )
            r2 += ( double( a[k] ) - double( b[k] ) ) * ( double( a[k] ) - double( b[k] ) );
        const double r = std::sqrt( r2 );
        return r < H ? cmm * double( Force::potential( Scalar( r ), Scalar( H ) ) ) : 0.0;
    };
    double want = 0, scale = 0;
    for ( int i = 0; i < n; ++i )
    {
        const double mi = phases[phase[i]].rest_density * v0;
        for ( int j = i + 1; j < n; ++j )
        {
            const double e = pair(
                x[i], x[j], c( phase[i], phase[j] ) * mi * phases[phase[j]].rest_density * v0 );
            want += e;
            scale += std::fabs( e );
        }
        for ( int b = 0; b < solver.solid().count; ++b )
        {
            // Akinci's boundary mass rho0_i V_b
            const double e = pair( x[i], sx( b ),
                                   c( phase[i], sph( b ) ) * mi * phases[phase[i]].rest_density *
                                       double( vb( b ) ) );
            want += e;
            scale += std::fabs( e );
        }
    }
    ASSERT_GT( scale, 0.0 ) << "degenerate test: no pairs";
    EXPECT_NEAR( energy, want, tolerance<Scalar>( 1e-12, 1e-5 ) * scale ) << Force::name;
    EXPECT_NEAR( unsorted, want, tolerance<Scalar>( 1e-12, 1e-5 ) * scale ) << Force::name;
    if constexpr ( std::is_same_v<Scalar, double> )
    {
        // the particle nearest the cloud's centre, found again after the cell sort by position
        int p = 0;
        double best = 1e300;
        for ( int i = 0; i < n; ++i )
        {
            double r2 = 0;
            for ( int k = 0; k < Dim; ++k )
                r2 += ( x[i][k] - 0.5 * extent ) * ( x[i][k] - 0.5 * extent );
            if ( r2 < best )
                best = r2, p = i;
        }
        energy_at( x );
        solver.compute_non_pressure();
        const auto fx = pfsph_test::host_copy( solver.fluid().x );
        const auto a = pfsph_test::host_copy( solver.interaction_acceleration() );
        int sorted = -1;
        for ( int i = 0; i < solver.fluid().count; ++i )
            if ( pfsph::squared_norm( fx( i ) - x[p] ) == 0 )
                sorted = i;
        ASSERT_GE( sorted, 0 );
        const double mp = phases[phase[p]].rest_density * v0;
        const double delta = 1e-4 * dx;
        for ( int k = 0; k < Dim; ++k )
        {
            auto moved = x;
            moved[p][k] += delta;
            const double up = energy_at( moved );
            moved[p][k] -= 2 * delta;
            const double down = energy_at( moved );
            const double force = mp * a( sorted )[k];
            EXPECT_NEAR( -( up - down ) / ( 2 * delta ), force, 1e-5 * std::fabs( force ) + 1e-9 )
                << Force::name << ": component " << k;
        }
    }
}

TYPED_TEST( ForceTest, InteractionEnergyIsThePotentialOfTheForce )
{
    check_interaction_energy<TypeParam, pfsph::CosineForce>();
    check_interaction_energy<TypeParam, pfsph::AkinciForce>();
    SolverOf<TypeParam, pfsph::NoForce> none(
        base_config<TypeParam::dim, typename TypeParam::scalar_type>( 0.02 ), three_phases(),
        three_phase_coefficients<TypeParam::dim>( 0.02 ) );
    EXPECT_EQ( none.interaction_energy(), 0.0 );
}

// f_ij = -f_ji: without solids the total interaction force sum_i m_i a_int_i of a random
// cloud of two fluid phases vanishes to round-off (relative to sum_i m_i |a_int_i|).
template <class Case, class Force>
double net_interaction_force()
{
    using Scalar = typename Case::scalar_type;
    using vec_type = typename Case::vec_type;
    constexpr int Dim = Case::dim;
    const double dx = 0.02;
    std::mt19937 rng( 22 );
    const int n = Dim == 2 ? 600 : 1200;
    const auto x = pfsph_test::random_cloud<Dim, Scalar>(
        rng, pfsph_test::constant_vec<Dim, Scalar>( 0.0 ),
        pfsph_test::constant_vec<Dim, Scalar>( Dim == 2 ? 0.5 : 0.22 ), n );
    std::vector<int> phase( n );
    for ( int i = 0; i < n; ++i )
        phase[i] = i % 3 == 0 ? 1 : 0;
    SolverOf<Case, Force> solver( base_config<Dim, Scalar>( dx ), three_phases(),
                                  three_phase_coefficients<Dim>( dx ) );
    solver.set_particles( x, std::vector<vec_type>( n, vec_type::zero() ), phase );
    solver.update_neighbours();
    solver.compute_non_pressure();
    return relative_net<Dim>( solver, solver.interaction_acceleration() );
}

TYPED_TEST( ForceTest, InteractionForceIsAntisymmetric )
{
    using Scalar = typename TypeParam::scalar_type;
    const double bound = tolerance<Scalar>( 1e-12, 1e-5 );
    EXPECT_LT( ( net_interaction_force<TypeParam, pfsph::CosineForce>() ), bound );
    EXPECT_LT( ( net_interaction_force<TypeParam, pfsph::AkinciForce>() ), bound );
}

// Pressure force antisymmetry: on a compressed random cloud of two fluids of different rest
// density, after one predict / correct_density / compute_pressure_acceleration pass, the total
// pressure force sum_i m_i a_p_i vanishes (m_i a_p_i = -V0^2 sum_j grad W_ij (p_i/th_i^2 +
// p_j/th_j^2) is antisymmetric in i, j for any mix of phases).
TYPED_TEST( ForceTest, PressureForceIsAntisymmetric )
{
    using Scalar = typename TypeParam::scalar_type;
    using vec_type = typename TypeParam::vec_type;
    constexpr int Dim = TypeParam::dim;
    const double dx = 0.02;
    std::mt19937 rng( 23 );
    const int n = Dim == 2 ? 500 : 900;
    // About 1.6 (2D) / 1.9 (3D) times the rest number density.
    const double side = Dim == 2 ? std::sqrt( n / 1.6 ) * dx : std::cbrt( n / 1.9 ) * dx;
    const auto x =
        pfsph_test::random_cloud<Dim, Scalar>( rng, pfsph_test::constant_vec<Dim, Scalar>( 0.0 ),
                                               pfsph_test::constant_vec<Dim, Scalar>( side ), n );
    std::vector<int> phase( n );
    for ( int i = 0; i < n; ++i )
        phase[i] = i % 2;
    SolverOf<TypeParam, pfsph::NoForce> solver( base_config<Dim, Scalar>( dx ), three_phases() );
    solver.set_particles( x, std::vector<vec_type>( n, vec_type::zero() ), phase );
    solver.update_neighbours();
    solver.compute_non_pressure();
    const Scalar dt = Scalar( 1e-3 );
    solver.predict( dt );
    const Scalar error = solver.correct_density( dt );
    EXPECT_GT( double( error ), 0.1 ) << "the cloud should be compressed";
    solver.compute_pressure_acceleration();
    const auto p = pfsph_test::host_copy( solver.fluid().p );
    int pressurised = 0;
    for ( int i = 0; i < n; ++i )
        pressurised += p( i ) > Scalar( 0 ) ? 1 : 0;
    EXPECT_GT( pressurised, n / 2 );
    EXPECT_LT( relative_net<Dim>( solver, solver.fluid().a_pressure ),
               tolerance<Scalar>( 1e-12, 1e-5 ) );
}

// PcisphConfig::cache_kernel_gradients changes where the pressure passes get grad W_ij (stored
// by compute_non_pressure, or evaluated again), never the result: a jittered block of two fluids
// on a wall of solid particles, compressed, with both wall-pressure models and the per-particle
// gradient normalisation; one correction pass gives the same pressure acceleration, and ten
// full steps the same positions. Particles are matched by position, so that the comparison
// does not rest on the cell sort's order.
template <int Dim>
struct PressureRun
{
    std::vector<pfsph::Vec<Dim, double>> x, value; //!< positions; a_pressure or positions
};

template <class Case>
PressureRun<Case::dim> pressure_run( bool cache, pfsph::BoundaryPressure wall, bool local_gamma,
                                     int steps )
{
    using Scalar = typename Case::scalar_type;
    using vec_type = typename Case::vec_type;
    constexpr int Dim = Case::dim;
    const double dx = 0.02;
    std::mt19937 rng( 27 );
    const int m = Dim == 2 ? 14 : 6;
    const int counts[3] = { m, m, m };
    // spacing 0.92 dx: compressed, so the first correction pressurises most particles
    auto x = pfsph_test::jittered_block<Dim, Scalar>(
        rng, pfsph_test::constant_vec<Dim, Scalar>( 0.1 ), counts, 0.92 * dx, 0.1 * dx );
    std::vector<int> phase( x.size() );
    for ( std::size_t i = 0; i < x.size(); ++i )
        phase[i] = i % 3 == 0 ? 1 : 0;
    std::vector<vec_type> v( x.size(), vec_type::zero() );
    // a floor three layers thick under the block, wider than it
    std::vector<vec_type> xs;
    const int wide = m + 6, deep = Dim == 3 ? m + 6 : 1;
    for ( int layer = 1; layer <= 3; ++layer )
        for ( int k = 0; k < deep; ++k )
            for ( int i = 0; i < wide; ++i )
            {
                vec_type p = pfsph_test::constant_vec<Dim, Scalar>( 0.0 );
                p[0] = Scalar( 0.1 + ( i - 3 ) * dx );
                if ( Dim == 3 )
                    p[1] = Scalar( 0.1 + ( k - 3 ) * dx );
                p[Dim - 1] = Scalar( 0.1 - layer * dx );
                xs.push_back( p );
            }
    auto config = base_config<Dim, Scalar>( dx );
    config.gravity[Dim - 1] = Scalar( -9.81 );
    config.viscosity = Scalar( 1e-4 );
    config.boundary_viscosity = Scalar( 1e-4 );
    config.solid_volume = pfsph::SolidVolume::rest;
    config.boundary_pressure = wall;
    config.local_gradient_normalisation = local_gamma;
    config.cache_kernel_gradients = cache;
    SolverOf<Case, pfsph::NoForce> solver( config, three_phases() );
    solver.set_particles( x, v, phase, xs, std::vector<int>( xs.size(), 2 ) );
    if ( steps == 0 )
    {
        solver.update_neighbours();
        solver.compute_non_pressure();
        const Scalar dt = Scalar( 1e-4 );
        solver.predict( dt );
        EXPECT_GT( double( solver.correct_density( dt ) ), 0.02 ) << "should be compressed";
        solver.compute_pressure_acceleration();
    }
    for ( int s = 0; s < steps; ++s )
        EXPECT_EQ( solver.step( Scalar( 1e-4 ) ).status, pfsph::StepReport::Status::ok );
    const auto xs_ = pfsph_test::host_copy( solver.fluid().x );
    const auto value = pfsph_test::host_copy( solver.fluid().a_pressure );
    PressureRun<Dim> r;
    r.x.resize( xs_.extent( 0 ) );
    r.value.resize( xs_.extent( 0 ) );
    for ( std::size_t i = 0; i < r.x.size(); ++i )
        for ( int d = 0; d < Dim; ++d )
        {
            r.x[i][d] = double( xs_( i )[d] );
            r.value[i][d] = steps == 0 ? double( value( i )[d] ) : r.x[i][d];
        }
    return r;
}

TYPED_TEST( ForceTest, StoredGradientsGiveTheSamePressure )
{
    using Scalar = typename TypeParam::scalar_type;
    for ( const auto wall :
          { pfsph::BoundaryPressure::akinci, pfsph::BoundaryPressure::extrapolated } )
        for ( const bool local_gamma : { false, true } )
            for ( const int steps : { 0, 10 } )
            {
                const auto stored = pressure_run<TypeParam>( true, wall, local_gamma, steps );
                const auto evaluated = pressure_run<TypeParam>( false, wall, local_gamma, steps );
                ASSERT_EQ( stored.x.size(), evaluated.x.size() );
                double scale = 0, diff = 0;
                for ( std::size_t i = 0; i < stored.x.size(); ++i )
                {
                    std::size_t match = 0;
                    double nearest = std::numeric_limits<double>::max();
                    for ( std::size_t j = 0; j < evaluated.x.size(); ++j )
                    {
                        const double d2 = pfsph::squared_norm( stored.x[i] - evaluated.x[j] );
                        if ( d2 < nearest )
                            nearest = d2, match = j;
                    }
                    for ( int d = 0; d < TypeParam::dim; ++d )
                    {
                        const double a = stored.value[i][d], b = evaluated.value[match][d];
                        scale = std::max( scale, std::fabs( b ) );
                        diff = std::max( diff, std::fabs( a - b ) );
                    }
                }
                const char* what =
                    steps == 0 ? "pressure acceleration" : "positions after 10 steps";
                EXPECT_GT( scale, 0.0 ) << what;
                EXPECT_LE( diff, tolerance<Scalar>( 1e-12, 1e-5 ) * scale )
                    << what << ", wall "
                    << ( wall == pfsph::BoundaryPressure::akinci ? "akinci" : "extrapolated" )
                    << ", local gamma " << local_gamma;
            }
}

// Left unset, the gradient cache follows the backend: on where the execution space's memory is
// host memory (it saves 11-27 % on the CPU), off on devices (it cost 1-4 % on H100 and H200).
TYPED_TEST( ForceTest, GradientCacheDefaultFollowsTheBackend )
{
    using Scalar = typename TypeParam::scalar_type;
    constexpr int Dim = TypeParam::dim;
    using Solver = SolverOf<TypeParam, pfsph::NoForce>;
    constexpr bool host =
        Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename Solver::memory_space>::accessible;
    auto config = base_config<Dim, Scalar>( 0.02 );
    EXPECT_EQ( Solver( config, three_phases() ).caches_kernel_gradients(), host );
    config.cache_kernel_gradients = !host;
    EXPECT_EQ( Solver( config, three_phases() ).caches_kernel_gradients(), !host );
}

// The viscous force (Morris) is antisymmetric too: gravity off, random velocities, the total
// sum_i m_i a_other_i after compute_non_pressure() vanishes, for one fluid and for two fluids
// of different rest density (Newton's third law does not depend on the phases).
template <class Case>
double net_viscous_force( bool two_phases )
{
    using Scalar = typename Case::scalar_type;
    using vec_type = typename Case::vec_type;
    constexpr int Dim = Case::dim;
    const double dx = 0.02;
    std::mt19937 rng( 25 );
    const int n = Dim == 2 ? 500 : 900;
    const auto x = pfsph_test::random_cloud<Dim, Scalar>(
        rng, pfsph_test::constant_vec<Dim, Scalar>( 0.0 ),
        pfsph_test::constant_vec<Dim, Scalar>( Dim == 2 ? 0.45 : 0.2 ), n );
    std::vector<vec_type> v( n );
    std::normal_distribution<double> g( 0.0, 0.1 );
    for ( auto& vi : v )
        for ( int d = 0; d < Dim; ++d )
            vi[d] = Scalar( g( rng ) );
    std::vector<int> phase( n );
    for ( int i = 0; i < n; ++i )
        phase[i] = two_phases ? i % 2 : 0;
    auto config = base_config<Dim, Scalar>( dx );
    config.viscosity = Scalar( 1e-3 );
    SolverOf<Case, pfsph::NoForce> solver( config, three_phases() );
    solver.set_particles( x, v, phase );
    solver.update_neighbours();
    solver.compute_non_pressure();
    return relative_net<Dim>( solver, solver.other_acceleration() );
}

TYPED_TEST( ForceTest, ViscousForceIsAntisymmetric )
{
    using Scalar = typename TypeParam::scalar_type;
    const double bound = tolerance<Scalar>( 1e-12, 1e-5 );
    EXPECT_LT( net_viscous_force<TypeParam>( false ), bound ) << "one fluid";
    EXPECT_LT( net_viscous_force<TypeParam>( true ), bound )
        << "two fluids, rest densities 1000 and 400";
}

//! A jittered block (lattice at the rest spacing dx, every point moved by up to 0.15 dx per
//! axis: locally compressed and expanded, so pressure acts from the first step) with random
//! velocities (sigma 0.05 m/s); phase of particle i is `phase_of(i)`. The cohesive cosine
//! force keeps it compressed. (A blob compressed as a whole, e.g. to 0.9 dx, explodes in
//! the first step: see test_hard_cases.cpp, CompressedStartRelaxes.)
template <int Dim, class Scalar, class PhaseOf>
void jittered_blob( std::mt19937& rng, double dx, std::vector<pfsph::Vec<Dim, Scalar>>& x,
                    std::vector<pfsph::Vec<Dim, Scalar>>& v, std::vector<int>& phase,
                    PhaseOf phase_of )
{
    const int m = Dim == 2 ? 16 : 7;
    const int n3[3] = { m, m, m };
    x = pfsph_test::jittered_block<Dim, Scalar>( rng, pfsph_test::constant_vec<Dim, Scalar>( 0.3 ),
                                                 n3, dx, 0.15 * dx );
    std::normal_distribution<double> g( 0.0, 0.05 );
    v.resize( x.size() );
    phase.resize( x.size() );
    for ( std::size_t i = 0; i < x.size(); ++i )
    {
        for ( int d = 0; d < Dim; ++d )
            v[i][d] = Scalar( g( rng ) );
        phase[i] = phase_of( static_cast<int>( i ) );
    }
}

struct Momentum
{
    double drift = 0;    //!< max over steps of |P(t) - P(0)| / sum m |v|(t)
    double pressure = 0; //!< max over steps of sum_i m_i |a_pressure_i|
    double max_speed = 0;
    int steps = 0;
    int iterations = 0; //!< PCISPH iterations over all steps
    bool finite = true;
};

//! Runs `steps` full PCISPH steps and measures the total momentum drift.
template <class Solver>
Momentum run_momentum( Solver& solver, int steps )
{
    constexpr int Dim = Solver::dim;
    auto momentum = [&]( double( &p )[3], double& mv ) {
        const auto vh = pfsph_test::host_copy( solver.fluid().v );
        const auto m = masses( solver );
        p[0] = p[1] = p[2] = 0;
        mv = 0;
        for ( int i = 0; i < solver.fluid().count; ++i )
        {
            for ( int d = 0; d < Dim; ++d )
                p[d] += m[i] * double( vh( i )[d] );
            mv += m[i] * std::sqrt( double( pfsph::squared_norm( vh( i ) ) ) );
        }
    };
    Momentum out;
    double p0[3], mv0;
    momentum( p0, mv0 );
    const int count = solver.fluid().count;
    for ( int s = 0; s < steps; ++s )
    {
        const pfsph::StepReport report = solver.step();
        EXPECT_EQ( report.status, pfsph::StepReport::Status::ok ) << "step " << s;
        EXPECT_EQ( solver.fluid().count, count ) << "a particle left the domain";
        double p[3], mv;
        momentum( p, mv );
        const double dp =
            std::sqrt( ( p[0] - p0[0] ) * ( p[0] - p0[0] ) + ( p[1] - p0[1] ) * ( p[1] - p0[1] ) +
                       ( p[2] - p0[2] ) * ( p[2] - p0[2] ) );
        out.drift = std::max( out.drift, dp / mv );
        out.finite = out.finite && std::isfinite( dp ) && std::isfinite( mv );
        out.max_speed = std::max( out.max_speed, report.max_speed );
        {
            const auto ap = pfsph_test::host_copy( solver.fluid().a_pressure );
            const auto mass = masses( solver );
            double sum = 0;
            for ( int i = 0; i < solver.fluid().count; ++i )
                sum += mass[i] * std::sqrt( double( pfsph::squared_norm( ap( i ) ) ) );
            out.pressure = std::max( out.pressure, sum );
        }
        ++out.steps;
        out.iterations += report.iterations;
    }
    return out;
}

//! 50 steps of a compressed blob with viscosity and the cosine interaction force, no gravity,
//! no solids. `two_phases`: alternate rest densities 1000 / 400.
template <class Case, class Filter>
Momentum momentum_drift( bool two_phases, double viscosity,
                         pfsph::InteractionEvaluation evaluation )
{
    using Scalar = typename Case::scalar_type;
    constexpr int Dim = Case::dim;
    const double dx = 0.01;
    std::mt19937 rng( 24 );
    std::vector<pfsph::Vec<Dim, Scalar>> x, v;
    std::vector<int> phase;
    jittered_blob<Dim, Scalar>( rng, dx, x, v, phase,
                                [&]( int i ) { return two_phases ? i % 2 : 0; } );
    auto config = base_config<Dim, Scalar>( dx );
    config.viscosity = Scalar( viscosity );
    config.evaluation = evaluation;
    config.max_iterations = 20;
    SolverOf<Case, pfsph::CosineForce, Filter> solver( config, three_phases(),
                                                       three_phase_coefficients<Dim>( dx ) );
    solver.set_particles( x, v, phase );
    return run_momentum( solver, 50 );
}

// Total momentum over 50 steps without the filter: every force is pairwise antisymmetric, so
// P(t) = P(0) to round-off. One fluid with viscosity (interaction force evaluated once per
// step), and two fluids of different rest density without viscosity (pressure and
// interaction forces, evaluated in every iteration).
// Float: bound 1e-5 (round-off of velocities stored in float, summed over ~300 particles).
TYPED_TEST( ForceTest, MomentumIsConservedWithoutFilter )
{
    using Scalar = typename TypeParam::scalar_type;
    const double bound = tolerance<Scalar>( 1e-10, 1e-5 );
    using pfsph::InteractionEvaluation;
    const Momentum one = momentum_drift<TypeParam, pfsph::NoFilter>(
        false, 1e-3, InteractionEvaluation::once_per_step );
    EXPECT_TRUE( one.finite );
    EXPECT_LT( one.drift, bound ) << "one phase, viscous";
    EXPECT_GT( one.max_speed, 0.05 ) << "degenerate test: nothing moves";
    EXPECT_GT( one.pressure, 0.0 ) << "degenerate test: no pressure force";
    const Momentum two = momentum_drift<TypeParam, pfsph::NoFilter>(
        true, 0.0, InteractionEvaluation::per_iteration );
    EXPECT_TRUE( two.finite );
    EXPECT_LT( two.drift, bound ) << "two phases, inviscid";
    EXPECT_GT( two.pressure, 0.0 ) << "degenerate test: no pressure force";
}

// Two fluids of different rest density WITH viscosity: the viscous force between phases must
// be antisymmetric too (Newton's third law does not depend on the phases).
TYPED_TEST( ForceTest, MomentumIsConservedWithViscosityBetweenPhases )
{
    using Scalar = typename TypeParam::scalar_type;
    const Momentum two = momentum_drift<TypeParam, pfsph::NoFilter>(
        true, 1e-3, pfsph::InteractionEvaluation::per_iteration );
    std::printf( "    two phases, viscous: momentum drift %.3e\n", two.drift );
    EXPECT_TRUE( two.finite );
    EXPECT_LT( two.drift, tolerance<Scalar>( 1e-10, 1e-5 ) );
}

// With the anisotropic filter, F_i := T_i F_i breaks f_ij = -f_ji (MODEL.md section 3): the
// drift is measured and printed, and only bounded loosely. Measured over 50 steps (one fluid,
// viscous, per-iteration evaluation, max |P(t) - P(0)| / sum m|v|), double and float alike:
// 2D 4.3e-3, 3D 2.0e-2 (core b2ba44b; 4.5e-3 / 1.7e-2 before its pressure-solver change).
// The bound 0.1 only catches a filter that goes wrong.
TYPED_TEST( ForceTest, MomentumDriftWithFilterIsMeasured )
{
    const Momentum m = momentum_drift<TypeParam, pfsph::AnisotropicFilter>(
        false, 1e-3, pfsph::InteractionEvaluation::per_iteration );
    std::printf( "    anisotropic filter: momentum drift %.3e over %d steps (%d iterations)\n",
                 m.drift, m.steps, m.iterations );
    EXPECT_TRUE( m.finite );
    EXPECT_TRUE( std::isfinite( m.drift ) );
    EXPECT_LT( m.drift, 0.1 );
}

// The solver's own time-step bounds: the pair-force bound 0.4 sqrt(dx / (N_H max c m)) of the
// three-phase coefficients (N_H counted here by brute force, c m over fluid partners c_ab
// rho_b V0 and solid partners c_aw rho_a V0), the same as calibration.hpp's
// interaction_time_step for one fluid (there m = rho dx^Dim; V0 differs from dx^Dim by the
// lattice sum of W, a few per cent: bound 5 %), none without a force; the viscous bound
// 0.03 h^2 / nu (h the support radius).
TYPED_TEST( ForceTest, TimeStepBoundsPairForcesAndViscosity )
{
    using Scalar = typename TypeParam::scalar_type;
    constexpr int Dim = TypeParam::dim;
    const double dx = 0.02;
    auto config = base_config<Dim, Scalar>( dx );
    config.dt_max = Scalar( 1.0 );
    SolverOf<TypeParam, pfsph::CosineForce> solver( config, three_phases(),
                                                    three_phase_coefficients<Dim>( dx ) );
    const double H = double( solver.interaction_radius() ) / dx;
    int sites = 0;
    const int reach = static_cast<int>( H ) + 1;
    for ( int a = -reach; a <= reach; ++a )
        for ( int b = -reach; b <= reach; ++b )
            for ( int e = ( Dim == 3 ? -reach : 0 ); e <= ( Dim == 3 ? reach : 0 ); ++e )
            {
                const double r2 = double( a * a + b * b + e * e );
                sites += r2 > 0 && r2 < H * H ? 1 : 0;
            }
    const auto& c = solver.coefficients();
    const auto phases = three_phases();
    const double v0 = double( solver.rest_volume() );
    double cm = 0;
    for ( int a = 0; a < 3; ++a )
        for ( int b = 0; b < 3; ++b )
            cm = std::max(
                cm, c( a, b ) *
                        ( phases[b].fluid ? phases[b].rest_density : phases[a].rest_density ) *
                        v0 );
    const double want = 0.4 * std::sqrt( dx / ( sites * cm ) );
    EXPECT_NEAR( double( solver.interaction_dt() ), want, tolerance<Scalar>( 1e-12, 1e-6 ) * want );
    EXPECT_LE( double( solver.stable_time_step() ), double( solver.interaction_dt() ) );

    // one fluid: against calibration.hpp
    const double rho = 1000.0, c_aa = 5.0 / ( rho * std::pow( dx, Dim ) );
    pfsph::CoefficientMatrix one( 1 );
    one.set( 0, 0, c_aa );
    SolverOf<TypeParam, pfsph::CosineForce> single( config, { { "water", true, rho } }, one );
    const double k = double( config.interaction_radius_factor );
    const double design = pfsph::interaction_time_step( c_aa, rho, dx, Dim, k );
    EXPECT_NEAR( double( single.interaction_dt() ), design, 0.05 * design );

    // the safety factor scales the bound; outside (0, 1] the configuration is refused
    auto safer = config;
    safer.pair_force_safety = Scalar( 0.2 );
    SolverOf<TypeParam, pfsph::CosineForce> half( safer, { { "water", true, rho } }, one );
    EXPECT_NEAR( double( half.interaction_dt() ), 0.5 * double( single.interaction_dt() ),
                 tolerance<Scalar>( 1e-12, 1e-6 ) * double( single.interaction_dt() ) );
    for ( const double bad : { 0.0, -0.1, 1.5, std::nan( "" ) } )
    {
        safer.pair_force_safety = Scalar( bad );
        EXPECT_THROW( safer.validate(), std::invalid_argument ) << "pair_force_safety " << bad;
    }

    // no force: no pair bound; viscosity: 0.03 h^2 / nu
    config.viscosity = Scalar( 1.0 );
    SolverOf<TypeParam, pfsph::NoForce> plain( config, { { "water", true, rho } } );
    EXPECT_EQ( double( plain.interaction_dt() ), 0.0 );
    const double h = double( plain.support() );
    EXPECT_NEAR( double( plain.stable_time_step() ), 0.03 * h * h / 1.0,
                 tolerance<Scalar>( 1e-12, 1e-6 ) * 0.03 * h * h );
}

} // namespace
