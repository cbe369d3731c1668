//! Particle shifting (include/pfsph/models/particle_shifting.hpp, PcisphConfig::particle_shifting):
//! a fluid layer at rest in a box of solid walls (flat free surface on top) does not move; a
//! particle pushed off its lattice site is moved back towards it while number and momentum are
//! kept; the option's range is checked.

#include <pfsph/solvers/pcisph.hpp>

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace
{

using exec = Kokkos::DefaultExecutionSpace;
using pfsph_test::Case2d;
using pfsph_test::Case2f;
using pfsph_test::Case3d;
using pfsph_test::Case3f;

template <class T>
class Shifting : public ::testing::Test
{};
using Cases = ::testing::Types<Case2d, Case3d, Case2f, Case3f>;
TYPED_TEST_SUITE( Shifting, Cases, pfsph_test::CaseNames );

constexpr double kDx = 0.01;

//! A host copy that never aliases the View (host_copy returns the View itself on host spaces).
template <class View>
auto frozen_copy( const View& v )
{
    auto h = Kokkos::create_mirror( Kokkos::HostSpace(), v );
    Kokkos::deep_copy( h, v );
    return h;
}

//! Fluid on the lattice sites 0 <= i < n (per axis), solids on the sites of 3 layers below
//! and beside it, up to the fluid's top row (so the top is the only free surface).
template <int Dim, class Scalar>
void layer_in_box( int n, int height, std::vector<pfsph::Vec<Dim, Scalar>>& fluid,
                   std::vector<pfsph::Vec<Dim, Scalar>>& solid )
{
    const int nz = Dim == 3 ? n + 6 : 1;
    for ( int k = 0; k < nz; ++k )
        for ( int j = -3; j < height; ++j )
            for ( int i = -3; i < n + 3; ++i )
            {
                const int kk = Dim == 3 ? k - 3 : 0;
                const bool inside =
                    i >= 0 && i < n && j >= 0 && ( Dim == 2 || ( kk >= 0 && kk < n ) );
                const auto p = pfsph_test::make_vec<Dim, Scalar>( ( i + 0.5 ) * kDx,
                                                                  ( j + 0.5 ) * kDx, kk * kDx );
                ( inside ? fluid : solid ).push_back( p );
            }
}

template <int Dim, class Scalar>
pfsph::PcisphConfig<Dim, Scalar> shifting_config( double D, double lo, double hi )
{
    pfsph::PcisphConfig<Dim, Scalar> c;
    c.spacing = Scalar( kDx );
    c.solid_volume = pfsph::SolidVolume::rest;
    c.particle_shifting = Scalar( D );
    for ( int d = 0; d < Dim; ++d )
    {
        c.domain_lo[d] = Scalar( lo );
        c.domain_hi[d] = Scalar( hi );
    }
    return c;
}

TYPED_TEST( Shifting, FlatFreeSurfaceAtRestStays )
{
    constexpr int Dim = TypeParam::dim;
    using Scalar = typename TypeParam::scalar_type;
    using Solver = pfsph::PcisphSolver<Dim, Scalar, exec>;
    const int n = Dim == 2 ? 16 : 8, height = 6;
    std::vector<pfsph::Vec<Dim, Scalar>> fluid, solid;
    layer_in_box<Dim, Scalar>( n, height, fluid, solid );
    const std::vector<pfsph::Phase> phases = { { "water", true, 1000.0 }, { "wall", false, 0.0 } };
    Solver solver( shifting_config<Dim, Scalar>( 0.1, -5 * kDx, ( n + 5 ) * kDx ), phases );
    solver.set_particles(
        fluid,
        std::vector<pfsph::Vec<Dim, Scalar>>( fluid.size(), pfsph::Vec<Dim, Scalar>::zero() ),
        std::vector<int>( fluid.size(), 0 ), solid, std::vector<int>( solid.size(), 1 ) );
    solver.update_neighbours();
    const auto before = frozen_copy( solver.fluid().x );
    // the pass alone: on the lattice grad C is zero below the top row and normal in it
    solver.shift();
    auto after = frozen_copy( solver.fluid().x );
    const double tol = pfsph_test::tolerance<Scalar>( 1e-9, 1e-4 ) * kDx;
    double largest = 0;
    for ( int i = 0; i < solver.fluid().count; ++i )
        largest = std::max( largest, double( norm( after( i ) - before( i ) ) ) );
    EXPECT_LT( largest, tol );
    // and 20 full steps: the top row stays at its height
    for ( int s = 0; s < 20; ++s )
        ASSERT_EQ( solver.step( Scalar( 1e-3 ) ).status, pfsph::StepReport::Status::ok );
    after = frozen_copy( solver.fluid().x );
    double top = -1e30, bottom = 1e30;
    for ( int i = 0; i < solver.fluid().count; ++i )
    {
        top = std::max( top, double( after( i )[1] ) );
        bottom = std::min( bottom, double( after( i )[1] ) );
    }
    EXPECT_NEAR( top, ( height - 0.5 ) * kDx, 100 * tol );
    EXPECT_NEAR( bottom, 0.5 * kDx, 100 * tol );
    EXPECT_EQ( solver.fluid().count, static_cast<int>( fluid.size() ) );
}

TYPED_TEST( Shifting, DisplacedParticleMovesBackMomentumKept )
{
    constexpr int Dim = TypeParam::dim;
    using Scalar = typename TypeParam::scalar_type;
    using V = pfsph::Vec<Dim, Scalar>;
    using Solver = pfsph::PcisphSolver<Dim, Scalar, exec>;
    const int n = Dim == 2 ? 12 : 7;
    std::vector<V> fluid, solid;
    layer_in_box<Dim, Scalar>( n, n, fluid, solid );
    // the particle nearest the middle, pushed 0.2 dx along x (and 0.1 dx along y); every
    // particle gets a velocity, so that the momentum check sees something
    const V centre = pfsph_test::constant_vec<Dim, Scalar>( 0.5 * n * kDx );
    std::size_t mid = 0;
    for ( std::size_t i = 0; i < fluid.size(); ++i )
        if ( norm( fluid[i] - centre ) < norm( fluid[mid] - centre ) )
            mid = i;
    const V site = fluid[mid];
    fluid[mid][0] += Scalar( 0.2 * kDx );
    fluid[mid][1] += Scalar( 0.1 * kDx );
    std::vector<V> v( fluid.size() );
    for ( std::size_t i = 0; i < v.size(); ++i )
        v[i] = pfsph_test::make_vec<Dim, Scalar>( 0.01 * std::sin( double( i ) ),
                                                  0.01 * std::cos( 3.0 * i ), 0.005 );
    const std::vector<pfsph::Phase> phases = { { "water", true, 1000.0 }, { "wall", false, 0.0 } };
    Solver solver( shifting_config<Dim, Scalar>( 0.05, -5 * kDx, ( n + 5 ) * kDx ), phases );
    solver.set_particles( fluid, v, std::vector<int>( fluid.size(), 0 ), solid,
                          std::vector<int>( solid.size(), 1 ) );
    solver.update_neighbours();
    const auto x0 = frozen_copy( solver.fluid().x );
    const auto v0 = frozen_copy( solver.fluid().v );
    int k = -1;
    for ( int i = 0; i < solver.fluid().count; ++i )
        if ( norm( x0( i ) - fluid[mid] ) < Scalar( 1e-3 * kDx ) )
            k = i;
    ASSERT_GE( k, 0 );
    solver.shift();
    const auto x1 = frozen_copy( solver.fluid().x );
    const auto v1 = frozen_copy( solver.fluid().v );
    const double off_before = double( norm( x0( k ) - site ) );
    const double off_after = double( norm( x1( k ) - site ) );
    EXPECT_LT( off_after, 0.95 * off_before )
        << "moved from " << off_before / kDx << " dx to " << off_after / kDx << " dx off its site";
    // the shift of the displaced particle is capped at 0.1 dx
    EXPECT_LE( double( norm( x1( k ) - x0( k ) ) ), 0.1 * kDx * ( 1 + 1e-5 ) );
    // no velocity correction: velocities, hence the momentum, are untouched; count kept
    double moved = 0;
    for ( int i = 0; i < solver.fluid().count; ++i )
    {
        EXPECT_EQ( double( norm( v1( i ) - v0( i ) ) ), 0.0 );
        moved = std::max( moved, double( norm( x1( i ) - x0( i ) ) ) );
    }
    EXPECT_GT( moved, 1e-3 * kDx ); // something moved at all
    EXPECT_EQ( solver.fluid().count, static_cast<int>( fluid.size() ) );
}

// Documents why shifting cannot fluidise the soft-solid drops (docs/PAIRWISE_FORCE.md 6c): an
// area-preserving stretch x (1 + e), y / (1 + e) of a lattice (the deformation of the mode-2
// drop) leaves every particle's neighbourhood inversion-symmetric, so grad C = 0 and the
// interior keeps its strain; only the particles within h of the block's edges move.
TYPED_TEST( Shifting, AffineStrainIsNotRelaxed )
{
    constexpr int Dim = TypeParam::dim;
    using Scalar = typename TypeParam::scalar_type;
    using V = pfsph::Vec<Dim, Scalar>;
    using Solver = pfsph::PcisphSolver<Dim, Scalar, exec>;
    const int n = Dim == 2 ? 14 : 8;
    const double e = 0.05;
    int counts[3] = { n, n, n };
    auto x = pfsph_test::lattice_block<Dim, Scalar>( V::zero(), counts, kDx );
    for ( auto& p : x )
    {
        p[0] = Scalar( double( p[0] ) * ( 1 + e ) );
        p[1] = Scalar( double( p[1] ) / ( 1 + e ) );
    }
    const std::vector<pfsph::Phase> phases = { { "water", true, 1000.0 } };
    Solver solver( shifting_config<Dim, Scalar>( 0.05, -5 * kDx, ( n + 5 ) * kDx ), phases );
    solver.set_particles( x, std::vector<V>( x.size(), V::zero() ),
                          std::vector<int>( x.size(), 0 ) );
    solver.update_neighbours();
    const auto x0 = frozen_copy( solver.fluid().x );
    solver.shift();
    const auto x1 = frozen_copy( solver.fluid().x );
    const double h = 2 * kDx, margin = h * ( 1 + e ) + 1e-6 * kDx;
    double interior = 0, edge = 0;
    for ( int i = 0; i < solver.fluid().count; ++i )
    {
        bool inside = true;
        for ( int d = 0; d < Dim; ++d )
        {
            const double extent = double( ( n - 1 ) * kDx ) * ( d == 0   ? 1 + e
                                                                : d == 1 ? 1 / ( 1 + e )
                                                                         : 1 );
            inside =
                inside && double( x0( i )[d] ) > margin && double( x0( i )[d] ) < extent - margin;
        }
        const double moved = double( norm( x1( i ) - x0( i ) ) );
        ( inside ? interior : edge ) = std::max( inside ? interior : edge, moved );
    }
    EXPECT_LT( interior, pfsph_test::tolerance<Scalar>( 1e-9, 1e-4 ) * kDx );
    EXPECT_GT( edge, 1e-3 * kDx ); // the edges do move: the pass is active
}

TYPED_TEST( Shifting, CoefficientIsValidated )
{
    constexpr int Dim = TypeParam::dim;
    using Scalar = typename TypeParam::scalar_type;
    auto c = shifting_config<Dim, Scalar>( 0.0, 0.0, 1.0 );
    EXPECT_NO_THROW( c.validate() );
    c.particle_shifting = Scalar( -0.01 );
    EXPECT_THROW( c.validate(), std::invalid_argument );
    c.particle_shifting = Scalar( 1.5 );
    EXPECT_THROW( c.validate(), std::invalid_argument );
}

} // namespace
