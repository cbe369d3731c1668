//! Hard cases of the PCISPH solver: particles leaving the domain, particles stacked on one
//! point, time-step requests far above the stability limit, an empty fluid, blow-up
//! detection, a compressed start, bit-identical repeated runs, and rejection of invalid
//! configurations (every message names the offending field). 2D and 3D, double and float.

#include "test_support.hpp"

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
#include <utility>
#include <vector>

namespace
{

using exec = Kokkos::DefaultExecutionSpace;

template <class T>
class HardCaseTest : public ::testing::Test
{};

using HardCases = ::testing::Types<pfsph_test::Case2d, pfsph_test::Case3d, pfsph_test::Case2f,
                                   pfsph_test::Case3f>;
TYPED_TEST_SUITE( HardCaseTest, HardCases, pfsph_test::CaseNames );

template <class Case>
using Solver = pfsph::PcisphSolver<Case::dim, typename Case::scalar_type, exec>;

//! dx = 0.01, domain [0, 1]^Dim, no gravity.
template <int Dim, class Scalar>
pfsph::PcisphConfig<Dim, Scalar> unit_config()
{
    pfsph::PcisphConfig<Dim, Scalar> config;
    config.spacing = Scalar( 0.01 );
    config.domain_lo = pfsph_test::constant_vec<Dim, Scalar>( 0.0 );
    config.domain_hi = pfsph_test::constant_vec<Dim, Scalar>( 1.0 );
    return config;
}

std::vector<pfsph::Phase> water_and_wall()
{
    return { pfsph::Phase{ "water", true, 1000.0 }, pfsph::Phase{ "wall", false, 0.0 } };
}

//! Every fluid position and velocity is finite.
template <class S>
bool state_finite( const S& solver )
{
    const auto x = pfsph_test::host_copy( solver.fluid().x );
    const auto v = pfsph_test::host_copy( solver.fluid().v );
    for ( int i = 0; i < solver.fluid().count; ++i )
        if ( !pfsph_test::finite( x( i ) ) || !pfsph_test::finite( v( i ) ) )
            return false;
    return true;
}

//! Steps `solver` `steps` times; returns the largest reported speed and the number of steps
//! whose status was not ok.
template <class S>
std::pair<double, int> step_and_watch( S& solver, int steps )
{
    double fastest = 0;
    int bad_steps = 0;
    for ( int s = 0; s < steps; ++s )
    {
        const pfsph::StepReport report = solver.step();
        fastest = std::max( fastest, report.max_speed );
        bad_steps += report.status == pfsph::StepReport::Status::ok ? 0 : 1;
    }
    return { fastest, bad_steps };
}

//! A lattice block of `n` particles per axis at `lo`, at rest, phase 0.
template <int Dim, class Scalar>
void add_block( std::vector<pfsph::Vec<Dim, Scalar>>& x, std::vector<pfsph::Vec<Dim, Scalar>>& v,
                std::vector<int>& phase, const pfsph::Vec<Dim, Scalar>& lo, const int ( &n )[3],
                double dx )
{
    const auto block = pfsph_test::lattice_block<Dim, Scalar>( lo, n, dx );
    x.insert( x.end(), block.begin(), block.end() );
    v.resize( x.size(), pfsph::Vec<Dim, Scalar>::zero() );
    phase.resize( x.size(), 0 );
}

//! A floor of three lattice layers of spacing `dx` with its top layer at height `top`, `wide`
//! particles along each horizontal axis from `x_lo`.
template <int Dim, class Scalar>
std::vector<pfsph::Vec<Dim, Scalar>> three_layer_floor( double x_lo, int wide, double top,
                                                        double dx )
{
    const int n[3] = { wide, Dim == 2 ? 3 : wide, 3 };
    auto lo = pfsph_test::constant_vec<Dim, Scalar>( x_lo );
    lo[Dim - 1] = Scalar( top - 2 * dx );
    return pfsph_test::lattice_block<Dim, Scalar>( lo, n, dx );
}

// (a) A particle that leaves the domain is removed at the start of the next step and counted
// in StepReport::removed and removed_total; one that starts outside is removed in the first
// step. The rest of the state stays finite and ok.
TYPED_TEST( HardCaseTest, LeavingParticleIsRemovedAndCounted )
{
    using Scalar = typename TypeParam::scalar_type;
    using vec_type = typename TypeParam::vec_type;
    constexpr int Dim = TypeParam::dim;
    std::vector<vec_type> x, v;
    std::vector<int> phase;
    const int n[3] = { 6, 6, 6 };
    add_block<Dim, Scalar>( x, v, phase, pfsph_test::constant_vec<Dim, Scalar>( 0.4 ), n, 0.01 );
    x.push_back( pfsph_test::constant_vec<Dim, Scalar>( 0.5 ) ); // leaves through x = 1
    x.back()[0] = Scalar( 0.995 );
    v.push_back( vec_type::zero() );
    v.back()[0] = Scalar( 2 );
    phase.push_back( 0 );
    x.push_back( pfsph_test::constant_vec<Dim, Scalar>( 0.5 ) ); // starts outside
    x.back()[Dim - 1] = Scalar( -0.05 );
    v.push_back( vec_type::zero() );
    phase.push_back( 0 );
    const int total = static_cast<int>( x.size() );

    Solver<TypeParam> solver( unit_config<Dim, Scalar>(), water_and_wall() );
    solver.set_particles( x, v, phase );
    int removed = 0;
    for ( int s = 0; s < 12; ++s )
    {
        const pfsph::StepReport report = solver.step();
        EXPECT_EQ( report.status, pfsph::StepReport::Status::ok ) << "step " << s;
        if ( s == 0 )
        {
            EXPECT_EQ( report.removed, 1 ) << "the particle outside from the start";
        }
        removed += report.removed;
        EXPECT_EQ( solver.removed_total(), removed );
        EXPECT_EQ( solver.fluid().count, total - removed );
        EXPECT_TRUE( state_finite( solver ) ) << "step " << s;
    }
    EXPECT_EQ( removed, 2 );
    // Nobody left in the fluid is outside the domain.
    const auto xh = pfsph_test::host_copy( solver.fluid().x );
    for ( int i = 0; i < solver.fluid().count; ++i )
        for ( int d = 0; d < Dim; ++d )
        {
            EXPECT_GE( xh( i )[d], Scalar( 0 ) );
            EXPECT_LE( xh( i )[d], Scalar( 1 ) );
        }
}

// (a') PcisphConfig: "fluid leaving [domain_lo, domain_hi] is removed" also where solid
// particles lie outside the domain (walls are often built outside it): the grid then grows to
// cover the solids, but the fluid domain must not.
TYPED_TEST( HardCaseTest, FluidOutsideTheDomainAmongSolidsIsRemoved )
{
    using Scalar = typename TypeParam::scalar_type;
    using vec_type = typename TypeParam::vec_type;
    constexpr int Dim = TypeParam::dim;
    // A floor one layer below the domain, wider than the domain.
    const int nf[3] = { 140, Dim == 2 ? 1 : 140, 1 };
    auto floor_lo = pfsph_test::constant_vec<Dim, Scalar>( -0.2 );
    floor_lo[Dim - 1] = Scalar( -0.02 );
    const auto floor = pfsph_test::lattice_block<Dim, Scalar>( floor_lo, nf, 0.01 );
    std::vector<vec_type> x{ pfsph_test::constant_vec<Dim, Scalar>( 0.5 ),
                             pfsph_test::constant_vec<Dim, Scalar>( 0.5 ) };
    x[1][0] = Scalar( -0.1 ); // outside the domain, inside the floor's extent
    Solver<TypeParam> solver( unit_config<Dim, Scalar>(), water_and_wall() );
    solver.set_particles( x, { vec_type::zero(), vec_type::zero() }, { 0, 0 }, floor,
                          std::vector<int>( floor.size(), 1 ) );
    const pfsph::StepReport report = solver.step();
    EXPECT_EQ( report.removed, 1 );
    EXPECT_EQ( solver.fluid().count, 1 );
}

// (b) 200 particles stacked on one point inside a block. Outcome (measured at core b2ba44b,
// 15 steps, max_iterations 10): the stacked particles never separate, because every pair
// force vanishes at r = 0 (kernel gradient and interaction direction are zero there) and all
// 200 receive the same acceleration from the block. Their density is 200 W(0) V0, about 90
// (2D) / 64 (3D) times the rest value, so PCISPH never converges (converged = false,
// iterations = max_iterations). 3D: the stack stays where it is, status ok. 2D: its pressure
// flings the neighbouring block particles out at ~1e4 m/s, blown_up from step 1, a few
// particles leave the domain and are removed (in float the stack itself is expelled: 206
// removed). What this test requires: every step returns, the state stays finite (no NaN, no
// infinity), and every particle is accounted for (in the fluid or in removed_total).
TYPED_TEST( HardCaseTest, StackedParticlesStayFinite )
{
    using Scalar = typename TypeParam::scalar_type;
    using vec_type = typename TypeParam::vec_type;
    constexpr int Dim = TypeParam::dim;
    std::vector<vec_type> x, v;
    std::vector<int> phase;
    const int m = Dim == 2 ? 16 : 8;
    const int n[3] = { m, m, m };
    add_block<Dim, Scalar>( x, v, phase, pfsph_test::constant_vec<Dim, Scalar>( 0.3 ), n, 0.01 );
    const vec_type point = pfsph_test::constant_vec<Dim, Scalar>( 0.3 + 0.01 * ( m / 2 - 0.5 ) );
    for ( int k = 0; k < 200; ++k )
    {
        x.push_back( point );
        v.push_back( vec_type::zero() );
        phase.push_back( 0 );
    }
    const int total = static_cast<int>( x.size() );
    auto config = unit_config<Dim, Scalar>();
    config.max_iterations = 10;
    Solver<TypeParam> solver( config, water_and_wall() );
    solver.set_particles( x, v, phase );
    int blown = -1;
    for ( int s = 0; s < 15; ++s )
    {
        const pfsph::StepReport report = solver.step();
        if ( report.status == pfsph::StepReport::Status::blown_up && blown < 0 )
            blown = s;
        EXPECT_TRUE( state_finite( solver ) ) << "step " << s;
        EXPECT_TRUE( std::isfinite( report.max_speed ) ) << "step " << s;
        EXPECT_EQ( solver.fluid().count + solver.removed_total(), total );
    }
    // Count the particles still sharing one position with at least 100 others.
    const auto xh = pfsph_test::host_copy( solver.fluid().x );
    int stacked = 0;
    for ( int i = 0; i < solver.fluid().count; ++i )
    {
        int same = 0;
        for ( int j = 0; j < solver.fluid().count; ++j )
            same += pfsph::squared_norm( xh( i ) - xh( j ) ) == Scalar( 0 ) ? 1 : 0;
        stacked += same > 100 ? 1 : 0;
    }
    std::printf( "    stacked: %d of 200 still coincident after 15 steps; first blown_up step %d; "
                 "removed %d\n",
                 stacked, blown, solver.removed_total() );
}

// (c) A request far above the stability limit is reduced to it: report.dt_limited, report.dt
// equal to stable_time_step() queried just before, and the run stays stable: a block resting
// on a floor under gravity for 40 steps keeps all its particles, status ok, speeds below
// 2 sqrt(2 g H) (H the block height: the speed of its collapse). With the default dt_max
// (1e-3 s) and with dt_max = 0.05 s, where the stability limit must come from the CFL and
// force bounds alone.
TYPED_TEST( HardCaseTest, DtRequestAboveTheLimitIsReduced )
{
    using Scalar = typename TypeParam::scalar_type;
    using vec_type = typename TypeParam::vec_type;
    constexpr int Dim = TypeParam::dim;
    const double dx = 0.01;
    for ( const double dt_max : { 1e-3, 0.05 } )
    {
        SCOPED_TRACE( "dt_max = " + std::to_string( dt_max ) );
        std::vector<vec_type> x, v;
        std::vector<int> phase;
        const int n[3] = { 16, 8, Dim == 3 ? 8 : 1 };
        const int height = n[Dim - 1];
        add_block<Dim, Scalar>( x, v, phase, pfsph_test::constant_vec<Dim, Scalar>( 0.3 ), n, dx );
        // A floor of three layers, wider than the block.
        auto floor_lo = pfsph_test::constant_vec<Dim, Scalar>( 0.3 - 6 * dx );
        floor_lo[Dim - 1] = Scalar( 0.3 - 3 * dx );
        const int nf[3] = { 28, Dim == 2 ? 3 : 20, 3 };
        const auto floor = pfsph_test::lattice_block<Dim, Scalar>( floor_lo, nf, dx );
        auto config = unit_config<Dim, Scalar>();
        config.gravity[Dim - 1] = Scalar( -9.81 );
        config.viscosity = Scalar( 1e-4 );
        config.dt_max = Scalar( dt_max );
        Solver<TypeParam> solver( config, water_and_wall() );
        solver.set_particles( x, v, phase, floor, std::vector<int>( floor.size(), 1 ) );
        const double bound = 2 * std::sqrt( 2 * 9.81 * height * dx );
        double time = 0, fastest = 0;
        int bad_steps = 0;
        for ( int s = 0; s < 40; ++s )
        {
            const double limit = double( solver.stable_time_step() );
            const pfsph::StepReport report = solver.step( Scalar( 1.0 ) );
            EXPECT_TRUE( report.dt_limited ) << "step " << s;
            EXPECT_LE( report.dt, limit ) << "step " << s;
            EXPECT_GT( report.dt, 0.0 );
            time += report.dt;
            fastest = std::max( fastest, report.max_speed );
            bad_steps += report.status == pfsph::StepReport::Status::ok ? 0 : 1;
        }
        EXPECT_EQ( bad_steps, 0 ) << "blown-up steps";
        EXPECT_EQ( solver.fluid().count, static_cast<int>( x.size() ) ) << "particles lost";
        EXPECT_LT( fastest, bound ) << "max speed over the run";
        EXPECT_NEAR( solver.time(), time, 1e-12 * time );
        EXPECT_TRUE( state_finite( solver ) );

        // A request below the limit is taken as it is.
        const Scalar small = Scalar( 0.5 ) * solver.stable_time_step();
        const pfsph::StepReport report = solver.step( small );
        EXPECT_FALSE( report.dt_limited );
        EXPECT_EQ( report.dt, double( small ) );
    }
    // Invalid requests.
    Solver<TypeParam> solver( unit_config<Dim, Scalar>(), water_and_wall() );
    solver.set_particles( {}, {}, {} );
    EXPECT_THROW( solver.step( Scalar( 0 ) ), std::invalid_argument );
    EXPECT_THROW( solver.step( Scalar( -1e-3 ) ), std::invalid_argument );
    EXPECT_THROW( solver.step( std::numeric_limits<Scalar>::quiet_NaN() ), std::invalid_argument );
}

// (d) An empty fluid (0 particles), with and without solids: steps run, status ok, nothing
// removed, time advances by each step's dt.
TYPED_TEST( HardCaseTest, EmptyFluidSteps )
{
    using Scalar = typename TypeParam::scalar_type;
    constexpr int Dim = TypeParam::dim;
    const int nf[3] = { 10, Dim == 2 ? 2 : 10, 2 };
    const auto floor = pfsph_test::lattice_block<Dim, Scalar>(
        pfsph_test::constant_vec<Dim, Scalar>( 0.2 ), nf, 0.01 );
    for ( const bool solids : { false, true } )
    {
        SCOPED_TRACE( solids ? "with solids" : "no solids" );
        auto config = unit_config<Dim, Scalar>();
        config.gravity[Dim - 1] = Scalar( -9.81 );
        Solver<TypeParam> solver( config, water_and_wall() );
        if ( solids )
            solver.set_particles( {}, {}, {}, floor, std::vector<int>( floor.size(), 1 ) );
        else
            solver.set_particles( {}, {}, {} );
        double time = 0;
        for ( int s = 0; s < 5; ++s )
        {
            const pfsph::StepReport report = solver.step();
            EXPECT_EQ( report.status, pfsph::StepReport::Status::ok )
                << "step " << s << ": max_speed " << report.max_speed << ", max_acceleration "
                << report.max_acceleration;
            EXPECT_EQ( report.removed, 0 );
            EXPECT_GT( report.dt, 0.0 );
            EXPECT_TRUE( std::isfinite( report.density_error ) );
            time += report.dt;
            EXPECT_DOUBLE_EQ( solver.time(), time );
        }
        EXPECT_EQ( solver.fluid().count, 0 );
    }
}

// (e) Blow-up detection: a NaN (or infinite) velocity, written into the device state between
// steps, is reported as blown_up by the next step.
TYPED_TEST( HardCaseTest, NonFiniteVelocityIsReportedAsBlownUp )
{
    using Scalar = typename TypeParam::scalar_type;
    using vec_type = typename TypeParam::vec_type;
    constexpr int Dim = TypeParam::dim;
    for ( const Scalar bad :
          { std::numeric_limits<Scalar>::quiet_NaN(), std::numeric_limits<Scalar>::infinity() } )
    {
        std::vector<vec_type> x, v;
        std::vector<int> phase;
        const int n[3] = { 6, 6, 6 };
        add_block<Dim, Scalar>( x, v, phase, pfsph_test::constant_vec<Dim, Scalar>( 0.4 ), n,
                                0.01 );
        Solver<TypeParam> solver( unit_config<Dim, Scalar>(), water_and_wall() );
        solver.set_particles( x, v, phase );
        ASSERT_EQ( solver.step().status, pfsph::StepReport::Status::ok );
        auto vh = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), solver.fluid().v );
        vh( 3 )[0] = bad;
        Kokkos::deep_copy( solver.fluid().v, vh );
        const pfsph::StepReport report = solver.step();
        EXPECT_EQ( report.status, pfsph::StepReport::Status::blown_up ) << "velocity " << bad;
    }
}

// (e') A NaN position given to set_particles is a broken state too: it must be rejected
// (std::invalid_argument) or reported (blown_up), never silently counted as a particle that
// left the domain.
TYPED_TEST( HardCaseTest, NonFinitePositionIsNotSilentlyDropped )
{
    using Scalar = typename TypeParam::scalar_type;
    using vec_type = typename TypeParam::vec_type;
    constexpr int Dim = TypeParam::dim;
    std::vector<vec_type> x, v;
    std::vector<int> phase;
    const int n[3] = { 6, 6, 6 };
    add_block<Dim, Scalar>( x, v, phase, pfsph_test::constant_vec<Dim, Scalar>( 0.4 ), n, 0.01 );
    x[5][0] = std::numeric_limits<Scalar>::quiet_NaN();
    Solver<TypeParam> solver( unit_config<Dim, Scalar>(), water_and_wall() );
    bool rejected = false;
    try
    {
        solver.set_particles( x, v, phase );
    }
    catch ( const std::invalid_argument& )
    {
        rejected = true;
    }
    if ( !rejected )
    {
        const pfsph::StepReport report = solver.step();
        EXPECT_EQ( report.status, pfsph::StepReport::Status::blown_up )
            << "a NaN position was accepted and then " << report.removed
            << " particle(s) silently removed";
    }
}

// A blob compressed as a whole to 0.95 dx (density +11% in 2D, +16% in 3D; no gravity, no
// solids) relaxes without blowing up. Removing a 5% linear compression of a blob of radius
// R ~ 8 dx within one step dt = 1e-3 s needs surface speeds ~ 0.05 R / dt = 0.4 m/s at
// dx = 0.01; the bound 10 m/s leaves a factor 25.
TYPED_TEST( HardCaseTest, CompressedStartRelaxes )
{
    using Scalar = typename TypeParam::scalar_type;
    using vec_type = typename TypeParam::vec_type;
    constexpr int Dim = TypeParam::dim;
    std::vector<vec_type> x, v;
    std::vector<int> phase;
    const int m = Dim == 2 ? 16 : 8;
    const int n[3] = { m, m, m };
    add_block<Dim, Scalar>( x, v, phase, pfsph_test::constant_vec<Dim, Scalar>( 0.4 ), n,
                            0.95 * 0.01 );
    Solver<TypeParam> solver( unit_config<Dim, Scalar>(), water_and_wall() );
    solver.set_particles( x, v, phase );
    const auto [fastest, bad_steps] = step_and_watch( solver, 20 );
    std::printf( "    compressed start: max speed %.3g m/s\n", fastest );
    EXPECT_EQ( bad_steps, 0 ) << "blown-up steps";
    EXPECT_LT( fastest, 10.0 );
    EXPECT_EQ( solver.fluid().count, static_cast<int>( x.size() ) );
    EXPECT_TRUE( state_finite( solver ) );
}

// The per-particle gradient normalisation keeps the pressure force pairwise antisymmetric
// (pair factor (1/gamma_i + 1/gamma_j) / 2): a compressed, jittered free block (no walls, no
// gravity, no viscosity) started at rest keeps zero total momentum while its pressure pushes
// it apart, even at its surface, where gamma_i is far below the lattice value. (The jitter
// breaks the mirror symmetry that would cancel a per-particle factor 1/gamma_i too: with that
// factor this block measured |sum v| / (N max|v|) = 3.4e-3 in 2D, 3.1e-3 in 3D.)
TYPED_TEST( HardCaseTest, LocalGradientNormalisationConservesMomentum )
{
    using Scalar = typename TypeParam::scalar_type;
    using vec_type = typename TypeParam::vec_type;
    constexpr int Dim = TypeParam::dim;
    std::vector<int> phase;
    const int m = Dim == 2 ? 12 : 6;
    const int n[3] = { m, m, m };
    std::mt19937 rng( 7 );
    std::vector<vec_type> x = pfsph_test::jittered_block<Dim, Scalar>(
        rng, pfsph_test::constant_vec<Dim, Scalar>( 0.4 ), n, 0.97 * 0.01, 0.1 * 0.01 );
    std::vector<vec_type> v( x.size(), vec_type::zero() );
    phase.assign( x.size(), 0 );
    auto config = unit_config<Dim, Scalar>();
    config.local_gradient_normalisation = true;
    Solver<TypeParam> solver( config, water_and_wall() );
    solver.set_particles( x, v, phase );
    for ( int s = 0; s < 3; ++s )
        ASSERT_EQ( solver.step().status, pfsph::StepReport::Status::ok );
    const auto vel = pfsph_test::host_copy( solver.fluid().v );
    vec_type total = vec_type::zero();
    double fastest = 0;
    for ( int i = 0; i < solver.fluid().count; ++i )
    {
        total += vel( i );
        fastest = std::max( fastest, double( pfsph::norm( vel( i ) ) ) );
    }
    const double drift = double( pfsph::norm( total ) ) / ( fastest * solver.fluid().count );
    std::printf( "    local gamma: max speed %.3g m/s, |sum v| / (N max|v|) %.2e\n", fastest,
                 drift );
    EXPECT_GT( fastest, 1e-3 ); // the pressure did act
    EXPECT_LT( drift, pfsph_test::tolerance<Scalar>( 1e-12, 1e-5 ) );
}

// Both accuracy options (extrapolated wall pressure, local gradient normalisation) on a
// compressed block resting on a floor under gravity: the correction stays stable, nothing
// leaks through the wall.
TYPED_TEST( HardCaseTest, ExtrapolatedWallPressureCompressedStartRelaxes )
{
    using Scalar = typename TypeParam::scalar_type;
    using vec_type = typename TypeParam::vec_type;
    constexpr int Dim = TypeParam::dim;
    const double dx = 0.01;
    std::vector<vec_type> x, v, xs;
    std::vector<int> phase, solid_phase;
    const int m = Dim == 2 ? 16 : 8;
    const int n[3] = { m, m, m };
    auto lo = pfsph_test::constant_vec<Dim, Scalar>( 0.4 );
    lo[Dim - 1] = Scalar( 0.1 + 0.5 * dx );
    add_block<Dim, Scalar>( x, v, phase, lo, n, 0.95 * dx );
    // A floor of three layers under the block, reaching one block width beyond it on each side.
    xs = three_layer_floor<Dim, Scalar>( 0.4 - m * dx, 3 * m, 0.1 - 0.5 * dx, dx );
    solid_phase.assign( xs.size(), 1 );
    auto config = unit_config<Dim, Scalar>();
    config.gravity[Dim - 1] = Scalar( -9.81 );
    config.solid_volume = pfsph::SolidVolume::rest;
    config.boundary_pressure = pfsph::BoundaryPressure::extrapolated;
    config.local_gradient_normalisation = true;
    Solver<TypeParam> solver( config, water_and_wall() );
    solver.set_particles( x, v, phase, xs, solid_phase );
    const auto [fastest, bad_steps] = step_and_watch( solver, 40 );
    const auto xf = pfsph_test::host_copy( solver.fluid().x );
    double lowest = 1;
    for ( int i = 0; i < solver.fluid().count; ++i )
        lowest = std::min( lowest, double( xf( i )[Dim - 1] ) );
    std::printf( "    extrapolated wall pressure: max speed %.3g m/s, lowest fluid %.4f m "
                 "(top wall layer at 0.095)\n",
                 fastest, lowest );
    // Measured: 2D max speed 6.2 m/s, lowest 0.0997; 3D 2.3 m/s, 0.1013 (with the default
    // Akinci term: 8.5 m/s, 0.1078; 3.1 m/s, 0.0964). No particle within 0.2 dx of the wall.
    EXPECT_EQ( bad_steps, 0 );
    EXPECT_LT( fastest, 10.0 );
    EXPECT_GT( lowest, 0.095 + 0.2 * dx );
    EXPECT_EQ( solver.fluid().count, static_cast<int>( x.size() ) );
    EXPECT_TRUE( state_finite( solver ) );
}

// Two runs from the same particles are bit-identical: the cell sort orders each cell by index
// (its atomics alone would order by thread timing), the fluid loops' dynamic chunks write only
// their own particles, and floating-point sums split statically. A jittered block falls on a
// floor with gravity, viscosity and interaction forces, so the pressure iterations vary from
// step to step; once with Akinci's walls, once with the extrapolated wall pressure and wall
// velocity (sums over the fluid that each solid particle gathers; until session 18 they were
// scattered with atomic adds, and such runs differed).
TYPED_TEST( HardCaseTest, RepeatedRunIsBitIdentical )
{
    using Scalar = typename TypeParam::scalar_type;
    using vec_type = typename TypeParam::vec_type;
    constexpr int Dim = TypeParam::dim;
    const double dx = 0.01;
    const int m = Dim == 2 ? 64 : 16;
    const int n[3] = { m, m, m };
    std::mt19937 rng( 11 );
    auto lo = pfsph_test::constant_vec<Dim, Scalar>( 0.2 );
    lo[Dim - 1] = Scalar( 0.1 + 0.5 * dx );
    const auto x = pfsph_test::jittered_block<Dim, Scalar>( rng, lo, n, 0.97 * dx, 0.1 * dx );
    const std::vector<vec_type> v( x.size(), vec_type::zero() );
    const std::vector<int> phase( x.size(), 0 );
    const auto xs = three_layer_floor<Dim, Scalar>( 0.2 - 6 * dx, m + 12, 0.1 - 0.5 * dx, dx );
    const std::vector<int> solid_phase( xs.size(), 1 );
    auto config = unit_config<Dim, Scalar>();
    config.gravity[Dim - 1] = Scalar( -9.81 );
    config.viscosity = Scalar( 1e-5 );
    pfsph::CoefficientMatrix c( 2 );
    c.set( 0, 0,
           pfsph::coefficients_for_surface_tension( 0.0728, 1000.0, dx, Dim,
                                                    pfsph::ForceShape::cosine ) );
    c.set( 0, 1, 0.5 * c( 0, 0 ) );

    struct Run
    {
        std::vector<vec_type> x, v;
        std::vector<int> iterations;
    };
    auto run = [&]( const bool extrapolated ) {
        auto cfg = config;
        if ( extrapolated )
        {
            cfg.boundary_pressure = pfsph::BoundaryPressure::extrapolated;
            cfg.wall_velocity = pfsph::WallVelocity::extrapolated;
            cfg.boundary_viscosity = Scalar( 1e-5 );
        }
        pfsph::PcisphSolver<Dim, Scalar, exec, pfsph::CubicSpline, pfsph::CosineForce> solver(
            cfg, water_and_wall(), c );
        solver.set_particles( x, v, phase, xs, solid_phase );
        Run out;
        for ( int s = 0; s < 30; ++s )
        {
            const pfsph::StepReport report = solver.step();
            EXPECT_EQ( report.status, pfsph::StepReport::Status::ok ) << report.reason;
            out.iterations.push_back( report.iterations );
        }
        const auto xf = pfsph_test::host_copy( solver.fluid().x );
        const auto vf = pfsph_test::host_copy( solver.fluid().v );
        for ( int i = 0; i < solver.fluid().count; ++i )
        {
            out.x.push_back( xf( i ) );
            out.v.push_back( vf( i ) );
        }
        return out;
    };
    for ( const bool extrapolated : { false, true } )
    {
        const Run a = run( extrapolated ), b = run( extrapolated );
        EXPECT_EQ( a.iterations, b.iterations );
        ASSERT_EQ( a.x.size(), x.size() );
        ASSERT_EQ( b.x.size(), x.size() );
        int differ = 0, moved = 0;
        for ( std::size_t i = 0; i < a.x.size(); ++i )
        {
            for ( int d = 0; d < Dim; ++d )
                differ += a.x[i][d] == b.x[i][d] && a.v[i][d] == b.v[i][d] ? 0 : 1;
            moved += a.v[i][Dim - 1] < Scalar( 0 ) ? 1 : 0;
        }
        EXPECT_EQ( differ, 0 ) << "coordinates that differ between the two runs, with "
                               << Kokkos::DefaultExecutionSpace().concurrency() << " threads"
                               << ( extrapolated ? ", extrapolated walls" : "" );
        EXPECT_GT( moved, 0 ); // the runs did something
    }
}

// ---------------------------------------------------------------------------------------------
// (f) Invalid configurations: std::invalid_argument naming the field
// ---------------------------------------------------------------------------------------------

template <class F>
void expect_invalid( F&& f, const std::string& fragment, const std::string& what )
{
    try
    {
        f();
        ADD_FAILURE() << what << ": no exception; expected std::invalid_argument naming \""
                      << fragment << "\"";
    }
    catch ( const std::invalid_argument& e )
    {
        EXPECT_NE( std::string( e.what() ).find( fragment ), std::string::npos )
            << what << ": the message \"" << e.what() << "\" does not name \"" << fragment << "\"";
    }
    catch ( const std::exception& e )
    {
        ADD_FAILURE() << what << ": wrong exception type: " << e.what();
    }
}

TYPED_TEST( HardCaseTest, InvalidConfigurationsThrowNamingTheField )
{
    using Scalar = typename TypeParam::scalar_type;
    constexpr int Dim = TypeParam::dim;
    using config_type = pfsph::PcisphConfig<Dim, Scalar>;
    struct Case
    {
        const char* what;
        void ( *edit )( config_type& );
        const char* field;
    };
    const Case cases[] = {
        { "negative spacing", []( config_type& c ) { c.spacing = Scalar( -0.01 ); }, "spacing" },
        { "zero spacing", []( config_type& c ) { c.spacing = Scalar( 0 ); }, "spacing" },
        { "NaN spacing",
          []( config_type& c ) { c.spacing = std::numeric_limits<Scalar>::quiet_NaN(); },
          "spacing" },
        { "support_factor = 1", []( config_type& c ) { c.support_factor = Scalar( 1 ); },
          "support_factor" },
        { "support_factor < 1", []( config_type& c ) { c.support_factor = Scalar( 0.5 ); },
          "support_factor" },
        { "k = 1", []( config_type& c ) { c.interaction_radius_factor = Scalar( 1 ); },
          "interaction_radius_factor" },
        { "k < 1", []( config_type& c ) { c.interaction_radius_factor = Scalar( 0.8 ); },
          "interaction_radius_factor" },
        { "eta < 0", []( config_type& c ) { c.filter_eta = Scalar( -0.1 ); }, "filter_eta" },
        { "eta > 1", []( config_type& c ) { c.filter_eta = Scalar( 1.5 ); }, "filter_eta" },
        { "s_min = 0", []( config_type& c ) { c.filter_s_min = Scalar( 0 ); }, "filter_s_min" },
        { "s_min < 0", []( config_type& c ) { c.filter_s_min = Scalar( -0.5 ); }, "filter_s_min" },
        { "s_min > 1", []( config_type& c ) { c.filter_s_min = Scalar( 1.2 ); }, "filter_s_min" },
        { "min_iterations > max_iterations",
          []( config_type& c ) {
              c.min_iterations = 5;
              c.max_iterations = 3;
          },
          "min_iterations" },
        { "min_iterations = 0", []( config_type& c ) { c.min_iterations = 0; }, "min_iterations" },
        { "negative viscosity", []( config_type& c ) { c.viscosity = Scalar( -1e-3 ); },
          "viscosity" },
        { "empty domain", []( config_type& c ) { c.domain_hi = c.domain_lo; }, "domain" },
        { "dt_max < dt_min", []( config_type& c ) { c.dt_max = c.dt_min / Scalar( 2 ); },
          "dt_min" },
    };
    for ( const Case& c : cases )
    {
        config_type config = unit_config<Dim, Scalar>();
        c.edit( config );
        expect_invalid( [&] { config.validate(); }, c.field, c.what );
        expect_invalid( [&] { Solver<TypeParam> solver( config, water_and_wall() ); }, c.field,
                        std::string( c.what ) + " (solver constructor)" );
    }
}

TYPED_TEST( HardCaseTest, InvalidCoefficientsAndPhasesThrow )
{
    using Scalar = typename TypeParam::scalar_type;
    using vec_type = typename TypeParam::vec_type;
    constexpr int Dim = TypeParam::dim;
    const auto config = unit_config<Dim, Scalar>();
    // Coefficient matrices (CoefficientMatrix constructor).
    expect_invalid(
        [] {
            (void)pfsph::CoefficientMatrix( 2, { 1.0, 2.0, 3.0 } );
        },
        "coefficients", "3 values for a 2x2 matrix" );
    expect_invalid(
        [] {
            (void)pfsph::CoefficientMatrix( 2, { 1.0, -1.0, -1.0, 1.0 } );
        },
        "c(0,1)", "negative coefficient" );
    expect_invalid(
        [] {
            (void)pfsph::CoefficientMatrix( 2, { 1.0, -1.0, -1.0, 1.0 } );
        },
        ">= 0", "negative coefficient" );
    expect_invalid(
        [] {
            (void)pfsph::CoefficientMatrix( 2, { 1.0, 2.0, 3.0, 1.0 } );
        },
        "symmetric", "asymmetric coefficients" );
    expect_invalid(
        [] {
            (void)pfsph::CoefficientMatrix( 2, { 1.0, 2.0, 3.0, 1.0 } );
        },
        "c(0,1)", "asymmetric coefficients" );
    expect_invalid(
        [] {
            (void)pfsph::CoefficientMatrix( 2, { 1.0, std::numeric_limits<double>::quiet_NaN(),
                                                 std::numeric_limits<double>::quiet_NaN(), 1.0 } );
        },
        "finite", "NaN coefficient" );
    expect_invalid( [] { (void)pfsph::CoefficientMatrix( 0 ); }, "phase", "zero phases" );
    pfsph::CoefficientMatrix c2( 2 );
    EXPECT_THROW( c2.set( 0, 2, 1.0 ), std::out_of_range );
    expect_invalid( [&] { c2.set( 0, 1, -2.0 ); }, "c(0,1)", "set a negative coefficient" );
    // The solver: matrix of the wrong size, phases.
    const std::vector<pfsph::Phase> three{ pfsph::Phase{ "water", true, 1000.0 },
                                           pfsph::Phase{ "oil", true, 800.0 },
                                           pfsph::Phase{ "wall", false, 0.0 } };
    expect_invalid( [&] { Solver<TypeParam> s( config, three, pfsph::CoefficientMatrix( 2 ) ); },
                    "coefficient matrix", "2x2 coefficients for 3 phases" );
    expect_invalid( [&] { Solver<TypeParam> s( config, {} ); }, "phase", "no phases" );
    expect_invalid(
        [&] {
            Solver<TypeParam> s( config, { pfsph::Phase{ "water", true, -1000.0 } } );
        },
        "rest density", "negative rest density" );
    // set_particles: phase ids out of range or of the wrong kind, lengths.
    Solver<TypeParam> solver( config, three );
    const std::vector<vec_type> one{ pfsph_test::constant_vec<Dim, Scalar>( 0.5 ) };
    const std::vector<vec_type> zero_v{ vec_type::zero() };
    expect_invalid( [&] { solver.set_particles( one, zero_v, { 3 } ); }, "phase id 3",
                    "fluid phase id past the table" );
    expect_invalid( [&] { solver.set_particles( one, zero_v, { -1 } ); }, "phase id -1",
                    "negative fluid phase id" );
    expect_invalid( [&] { solver.set_particles( one, zero_v, { 2 } ); }, "not a fluid phase",
                    "fluid particle with a solid phase" );
    expect_invalid( [&] { solver.set_particles( one, zero_v, { 0 }, one, { 7 } ); }, "phase id 7",
                    "solid phase id past the table" );
    expect_invalid( [&] { solver.set_particles( one, zero_v, { 0 }, one, { 1 } ); },
                    "not a solid phase", "solid particle with a fluid phase" );
    expect_invalid( [&] { solver.set_particles( one, {}, { 0 } ); }, "differ in length",
                    "velocity array too short" );
    expect_invalid( [&] { solver.set_particles( one, zero_v, { 0 }, one, {} ); },
                    "differ in length", "solid phase array too short" );
}

} // namespace
