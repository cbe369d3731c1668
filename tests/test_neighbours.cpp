//! Tests of the neighbour search: CellBinning (counting sort by cell, sentinel bin for points
//! outside the region) and build_neighbour_rows(_grow) (two radii in one row) against brute
//! force O(n^2) search, on random, clustered, cell-boundary and domain-edge point sets, plus
//! capacity growth and the solver's own update_neighbours(). 2D and 3D, double and float.
//!
//! The brute force classifies pairs with the same arithmetic as the library
//! (r2 = squared_norm(x_i - x_j) in Scalar, compared with radius * radius), so a pair at a
//! distance that rounds to exactly a radius is classified identically by both: any mismatch
//! is a missed or spurious neighbour, never a rounding artefact of the test.

#include "test_support.hpp"

#include <pfsph/kernels/cubic_spline.hpp>
#include <pfsph/models/interaction_force.hpp>
#include <pfsph/neighbours/cell_grid.hpp>
#include <pfsph/neighbours/neighbour_list.hpp>
#include <pfsph/solvers/pcisph.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace
{

using exec = Kokkos::DefaultExecutionSpace;

template <class T>
class NeighbourTest : public ::testing::Test
{};

using NeighbourCases = ::testing::Types<pfsph_test::Case2d, pfsph_test::Case3d, pfsph_test::Case2f,
                                        pfsph_test::Case3f>;
TYPED_TEST_SUITE( NeighbourTest, NeighbourCases, pfsph_test::CaseNames );

//! Rows as sorted index lists: near (r < h) and all (r < R).
struct HostRows
{
    std::vector<std::vector<int>> near, all;
};

//! Reads NeighbourRows back; checks each row's length against the capacity.
HostRows read_rows( const pfsph::NeighbourRows<exec>& rows, int nq )
{
    HostRows out;
    out.near.resize( nq );
    out.all.resize( nq );
    if ( nq == 0 )
        return out;
    const auto table = pfsph_test::host_copy( rows.table );
    const auto near = pfsph_test::host_copy( rows.near );
    const auto far = pfsph_test::host_copy( rows.far );
    const int cap = static_cast<int>( table.extent( 1 ) );
    EXPECT_EQ( cap, rows.capacity );
    for ( int i = 0; i < nq; ++i )
    {
        EXPECT_LE( near( i ) + far( i ), cap ) << "row " << i << " overflows its capacity";
        if ( near( i ) + far( i ) > cap )
            continue;
        for ( int k = 0; k < near( i ); ++k )
            out.near[i].push_back( table( i, k ) );
        out.all[i] = out.near[i];
        for ( int k = cap - far( i ); k < cap; ++k )
            out.all[i].push_back( table( i, k ) );
        std::sort( out.near[i].begin(), out.near[i].end() );
        std::sort( out.all[i].begin(), out.all[i].end() );
    }
    return out;
}

template <int Dim, class Scalar>
HostRows brute_force( const std::vector<pfsph::Vec<Dim, Scalar>>& xq, int nq,
                      const std::vector<pfsph::Vec<Dim, Scalar>>& xs, int ns, Scalar h, Scalar R,
                      bool same_set )
{
    HostRows out;
    out.near.resize( nq );
    out.all.resize( nq );
    const Scalar h2 = h * h, R2 = R * R;
    for ( int i = 0; i < nq; ++i )
        for ( int j = 0; j < ns; ++j )
        {
            if ( same_set && i == j )
                continue;
            const pfsph::Vec<Dim, Scalar> d = xq[i] - xs[j];
            const Scalar r2 = pfsph::squared_norm( d );
            if ( r2 < R2 )
                out.all[i].push_back( j );
            if ( r2 < h2 )
                out.near[i].push_back( j );
        }
    return out;
}

//! EXPECTs row-by-row equality; prints the first few differing rows in full.
void expect_same_rows( const HostRows& got, const HostRows& want, const std::string& what )
{
    ASSERT_EQ( got.near.size(), want.near.size() ) << what;
    int bad = 0;
    auto show = []( const std::vector<int>& v ) {
        std::string s;
        for ( int j : v )
            s += std::to_string( j ) + " ";
        return s;
    };
    long long pairs = 0;
    for ( std::size_t i = 0; i < want.near.size(); ++i )
    {
        pairs += static_cast<long long>( want.all[i].size() );
        const bool ok = got.near[i] == want.near[i] && got.all[i] == want.all[i];
        if ( !ok && bad++ < 5 )
            ADD_FAILURE() << what << ": row " << i << "\n  near got  " << show( got.near[i] )
                          << "\n  near want " << show( want.near[i] ) << "\n  all got   "
                          << show( got.all[i] ) << "\n  all want  " << show( want.all[i] );
    }
    EXPECT_EQ( bad, 0 ) << what << ": rows differing from brute force";
    EXPECT_GT( pairs, 0 ) << what << ": degenerate test, no pairs at all";
}

//! j in row(i) iff i in row(j), for both radii.
void expect_symmetric( const HostRows& rows, const std::string& what )
{
    int bad = 0;
    for ( int pass = 0; pass < 2; ++pass )
    {
        const auto& r = pass == 0 ? rows.near : rows.all;
        std::set<std::pair<int, int>> pairs;
        for ( std::size_t i = 0; i < r.size(); ++i )
            for ( int j : r[i] )
                pairs.insert( { static_cast<int>( i ), j } );
        for ( const auto& p : pairs )
            if ( !pairs.count( { p.second, p.first } ) && bad++ < 5 )
                ADD_FAILURE() << what << ( pass == 0 ? " near" : " all" ) << ": " << p.second
                              << " is in row " << p.first << " but not the reverse";
    }
    EXPECT_EQ( bad, 0 ) << what;
}

//! The result of binning a point set and building its rows against itself.
template <int Dim, class Scalar>
struct Binned
{
    using vec_type = pfsph::Vec<Dim, Scalar>;
    pfsph::GridGeometry<Dim, Scalar> grid;
    pfsph::CellBinning<Dim, Scalar, exec> bins;
    Kokkos::View<vec_type*, Kokkos::LayoutRight, exec::memory_space> sorted;
    std::vector<vec_type> sorted_host; //!< all n points in binned order
    int inside = 0;
};

//! Bins `points` on a grid over [lo, hi] with cells of `cell`, and checks the binning:
//! permutation is a bijection, every point lies in its cell's range, the sentinel range holds
//! exactly the points outside the region (or not finite) and starts at inside_count().
template <int Dim, class Scalar>
Binned<Dim, Scalar> bin_points( const std::vector<pfsph::Vec<Dim, Scalar>>& points,
                                const pfsph::Vec<Dim, Scalar>& lo,
                                const pfsph::Vec<Dim, Scalar>& hi, Scalar cell, int reach = 1 )
{
    using vec_type = pfsph::Vec<Dim, Scalar>;
    Binned<Dim, Scalar> b;
    const int n = static_cast<int>( points.size() );
    b.grid = pfsph::GridGeometry<Dim, Scalar>::make( lo, hi, cell, reach );
    b.bins = pfsph::CellBinning<Dim, Scalar, exec>( b.grid );
    const auto x = pfsph_test::to_view<Dim, Scalar>( points, "test::points" );
    b.inside = b.bins.bin( exec(), x, n );
    EXPECT_EQ( b.inside, b.bins.inside_count() );

    int expected_inside = 0;
    for ( const vec_type& p : points )
        expected_inside += b.grid.inside( p ) ? 1 : 0;
    EXPECT_EQ( b.inside, expected_inside );

    const auto perm = pfsph_test::host_copy( b.bins.permutation() );
    const auto offsets = pfsph_test::host_copy( b.bins.offsets() );
    std::vector<int> seen( n, 0 );
    b.sorted_host.resize( n );
    for ( int k = 0; k < n; ++k )
    {
        EXPECT_TRUE( perm( k ) >= 0 && perm( k ) < n );
        if ( perm( k ) < 0 || perm( k ) >= n )
            return b;
        seen[perm( k )] += 1;
        b.sorted_host[k] = points[perm( k )];
    }
    for ( int i = 0; i < n; ++i )
        EXPECT_EQ( seen[i], 1 ) << "permutation is not a bijection at " << i;
    EXPECT_EQ( offsets( 0 ), 0 );
    EXPECT_EQ( offsets( b.grid.cells ), b.inside );
    EXPECT_EQ( offsets( b.grid.cells + 1 ), n );
    int misplaced = 0, unordered = 0;
    for ( int c = 0; c <= b.grid.cells; ++c )
    {
        EXPECT_LE( offsets( c ), offsets( c + 1 ) );
        for ( int k = offsets( c ); k < offsets( c + 1 ); ++k )
        {
            misplaced += b.grid.cell_of( b.sorted_host[k] ) == c ? 0 : 1;
            unordered += k > offsets( c ) && perm( k ) <= perm( k - 1 ) ? 1 : 0;
        }
    }
    EXPECT_EQ( misplaced, 0 ) << "points outside their cell's range";
    EXPECT_EQ( unordered, 0 ) << "a cell's points out of index order (the sort must not depend "
                                 "on thread timing)";
    for ( int k = 0; k < n; ++k )
        EXPECT_EQ( b.grid.inside( b.sorted_host[k] ), k < b.inside ) << "sorted point " << k;
    b.sorted = pfsph_test::to_view<Dim, Scalar>( b.sorted_host, "test::sorted" );
    return b;
}

//! Bins, builds rows (same set) starting from `capacity`, and compares with brute force, on
//! grids of reach 1 (cells of R) and 2 (cells of R / 2). Returns the rows of reach 1.
template <int Dim, class Scalar>
HostRows check_self_rows( const std::vector<pfsph::Vec<Dim, Scalar>>& points,
                          const pfsph::Vec<Dim, Scalar>& lo, const pfsph::Vec<Dim, Scalar>& hi,
                          Scalar h, Scalar R, const std::string& what, int capacity = 0 )
{
    HostRows first;
    for ( const int reach : { 1, 2 } )
    {
        const std::string label = what + " (reach " + std::to_string( reach ) + ")";
        const auto b = bin_points<Dim, Scalar>( points, lo, hi, R, reach );
        pfsph::NeighbourRows<exec> rows;
        if ( capacity > 0 )
            rows.allocate( b.inside, capacity );
        pfsph::build_neighbour_rows_grow( exec(), rows, b.sorted, b.inside, b.sorted, b.grid,
                                          b.bins.offsets(), h, R, true );
        const HostRows got = read_rows( rows, b.inside );
        const HostRows want = brute_force<Dim, Scalar>( b.sorted_host, b.inside, b.sorted_host,
                                                        b.inside, h, R, true );
        expect_same_rows( got, want, label );
        expect_symmetric( got, label );
        if ( reach == 1 )
            first = got;
    }
    return first;
}

TYPED_TEST( NeighbourTest, RandomPointsMatchBruteForce )
{
    using Scalar = typename TypeParam::scalar_type;
    constexpr int Dim = TypeParam::dim;
    std::mt19937 rng( 1 );
    const auto lo = pfsph_test::constant_vec<Dim, Scalar>( 0.0 );
    const auto hi = pfsph_test::constant_vec<Dim, Scalar>( 1.0 );
    const Scalar h = Scalar( Dim == 2 ? 0.04 : 0.08 );
    const Scalar R = Scalar( 1.633 ) * h;
    const auto points =
        pfsph_test::random_cloud<Dim, Scalar>( rng, lo, hi, Dim == 2 ? 2000 : 3000 );
    check_self_rows<Dim, Scalar>( points, lo, hi, h, R, "random" );
}

//! A stack of many points in one cell (the heap-sort path of the in-cell ordering) beside
//! sparse ones, in shuffled order: still a bijection, each cell's points in index order.
TYPED_TEST( NeighbourTest, StackInOneCellIsOrderedByIndex )
{
    using Scalar = typename TypeParam::scalar_type;
    constexpr int Dim = TypeParam::dim;
    const auto corner = []( double c ) { return pfsph_test::constant_vec<Dim, Scalar>( c ); };
    std::mt19937 rng( 7 );
    auto points = pfsph_test::random_cloud<Dim, Scalar>( rng, corner( 0 ), corner( 1 ), 300 );
    points.insert( points.end(), 1500, corner( 0.5 ) );
    std::shuffle( points.begin(), points.end(), rng );
    const auto binned = bin_points<Dim, Scalar>( points, corner( 0 ), corner( 1 ), Scalar( 0.1 ) );
    EXPECT_EQ( binned.inside, 1800 );
}

// A dense blob (rows of hundreds, far above the default capacity of 16) inside sparse points.
TYPED_TEST( NeighbourTest, ClusteredPointsMatchBruteForce )
{
    using Scalar = typename TypeParam::scalar_type;
    constexpr int Dim = TypeParam::dim;
    std::mt19937 rng( 2 );
    const auto lo = pfsph_test::constant_vec<Dim, Scalar>( -0.5 );
    const auto hi = pfsph_test::constant_vec<Dim, Scalar>( 0.5 );
    const Scalar h = Scalar( 0.05 ), R = Scalar( 0.07 );
    auto points = pfsph_test::random_cloud<Dim, Scalar>( rng, lo, hi, 600 );
    const auto blob =
        pfsph_test::random_cloud<Dim, Scalar>( rng, pfsph_test::constant_vec<Dim, Scalar>( 0.11 ),
                                               pfsph_test::constant_vec<Dim, Scalar>( 0.13 ), 400 );
    points.insert( points.end(), blob.begin(), blob.end() );
    const HostRows rows = check_self_rows<Dim, Scalar>( points, lo, hi, h, R, "clustered" );
    std::size_t longest = 0;
    for ( const auto& r : rows.all )
        longest = std::max( longest, r.size() );
    EXPECT_GE( longest, 399u ) << "the blob should give rows of the whole blob";
}

// Points exactly on cell faces: a lattice of spacing = cell size = R, offset so that positions
// are not exactly representable (pairs at distance R round either way), and the same lattice
// refined by 2 (every other point on a face, neighbours along faces and across them). Also
// points on the region's faces (lattice from region_lo to region_hi, both inclusive).
TYPED_TEST( NeighbourTest, PointsOnCellBoundariesMatchBruteForce )
{
    using Scalar = typename TypeParam::scalar_type;
    constexpr int Dim = TypeParam::dim;
    const double cell = 0.1;
    const double origin = 0.3;
    const int m = Dim == 2 ? 12 : 8;
    const auto lo = pfsph_test::constant_vec<Dim, Scalar>( origin );
    const auto hi = pfsph_test::constant_vec<Dim, Scalar>( origin + ( m - 1 ) * cell );
    const Scalar R = Scalar( cell );
    {
        const int n[3] = { m, m, m };
        const auto points = pfsph_test::lattice_block<Dim, Scalar>( lo, n, cell );
        // R = cell: the only candidates are the axis neighbours at distance ~R. With reach 2
        // every second cell face carries points.
        for ( const int reach : { 1, 2 } )
        {
            const auto b = bin_points<Dim, Scalar>( points, lo, hi, R, reach );
            EXPECT_EQ( b.inside, static_cast<int>( points.size() ) ) << "faces are inside";
            pfsph::NeighbourRows<exec> rows;
            pfsph::build_neighbour_rows_grow( exec(), rows, b.sorted, b.inside, b.sorted, b.grid,
                                              b.bins.offsets(), R, R, true );
            const HostRows got = read_rows( rows, b.inside );
            const HostRows want = brute_force<Dim, Scalar>( b.sorted_host, b.inside, b.sorted_host,
                                                            b.inside, R, R, true );
            int bad = 0;
            for ( int i = 0; i < b.inside; ++i )
                bad += got.all[i] == want.all[i] ? 0 : 1;
            EXPECT_EQ( bad, 0 ) << "lattice spacing = R, reach " << reach
                                << ": rows differing from brute force";
        }
    }
    {
        const int n[3] = { 2 * m - 1, 2 * m - 1, 2 * m - 1 };
        const auto points = pfsph_test::lattice_block<Dim, Scalar>( lo, n, 0.5 * cell );
        check_self_rows<Dim, Scalar>( points, lo, hi, Scalar( 0.75 * cell ), R,
                                      "half-cell lattice" );
    }
}

// Points near and over the region's edge: the ones outside (and NaN / infinite ones) go to the
// sentinel bin past inside_count() and never appear in a row; the ones on the faces stay.
TYPED_TEST( NeighbourTest, PointsAtTheDomainEdge )
{
    using Scalar = typename TypeParam::scalar_type;
    using vec_type = typename TypeParam::vec_type;
    constexpr int Dim = TypeParam::dim;
    std::mt19937 rng( 3 );
    const auto lo = pfsph_test::constant_vec<Dim, Scalar>( 0.0 );
    const auto hi = pfsph_test::constant_vec<Dim, Scalar>( 1.0 );
    const Scalar h = Scalar( 0.06 ), R = Scalar( 0.1 );
    auto points = pfsph_test::random_cloud<Dim, Scalar>(
        rng, pfsph_test::constant_vec<Dim, Scalar>( -0.15 ),
        pfsph_test::constant_vec<Dim, Scalar>( 1.15 ), Dim == 2 ? 1500 : 3000 );
    // Snap some points onto the faces and corners, and just outside them.
    std::uniform_int_distribution<int> axis( 0, Dim - 1 );
    const Scalar below = std::nextafter( Scalar( 0 ), Scalar( -1 ) );
    const Scalar above = std::nextafter( Scalar( 1 ), Scalar( 2 ) );
    for ( int k = 0; k < 200; ++k )
    {
        vec_type& p = points[k];
        const int d = axis( rng );
        const Scalar values[4] = { Scalar( 0 ), Scalar( 1 ), below, above };
        p[d] = values[k % 4];
        if ( k % 10 == 0 )
            p = k % 20 ? lo : hi; // corners
    }
    const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
    const Scalar inf = std::numeric_limits<Scalar>::infinity();
    points.push_back( pfsph_test::constant_vec<Dim, Scalar>( 0.5 ) );
    points.back()[0] = nan;
    points.push_back( pfsph_test::constant_vec<Dim, Scalar>( 0.5 ) );
    points.back()[Dim - 1] = inf;
    points.push_back( pfsph_test::constant_vec<Dim, Scalar>( 0.5 ) );
    points.back()[1] = -inf;

    const auto b = bin_points<Dim, Scalar>( points, lo, hi, R );
    EXPECT_LT( b.inside, static_cast<int>( points.size() ) - 3 );
    pfsph::NeighbourRows<exec> rows;
    pfsph::build_neighbour_rows_grow( exec(), rows, b.sorted, b.inside, b.sorted, b.grid,
                                      b.bins.offsets(), h, R, true );
    const HostRows got = read_rows( rows, b.inside );
    const HostRows want =
        brute_force<Dim, Scalar>( b.sorted_host, b.inside, b.sorted_host, b.inside, h, R, true );
    expect_same_rows( got, want, "domain edge" );
    expect_symmetric( got, "domain edge" );
}

// Rows start far too small: build_neighbour_rows reports the length it needed (counts stay
// exact even when the table overflows), build_neighbour_rows_grow enlarges the capacity until
// every row fits, and a later build with more query points reallocates.
TYPED_TEST( NeighbourTest, CapacityGrowsWhenARowOverflows )
{
    using Scalar = typename TypeParam::scalar_type;
    constexpr int Dim = TypeParam::dim;
    std::mt19937 rng( 4 );
    const auto lo = pfsph_test::constant_vec<Dim, Scalar>( 0.0 );
    const auto hi = pfsph_test::constant_vec<Dim, Scalar>( 1.0 );
    const Scalar h = Scalar( 0.1 ), R = Scalar( 0.15 );
    const auto points = pfsph_test::random_cloud<Dim, Scalar>( rng, lo, hi, 800 );
    const auto b = bin_points<Dim, Scalar>( points, lo, hi, R );
    const HostRows want =
        brute_force<Dim, Scalar>( b.sorted_host, b.inside, b.sorted_host, b.inside, h, R, true );
    std::size_t longest = 0;
    for ( const auto& r : want.all )
        longest = std::max( longest, r.size() );
    ASSERT_GT( longest, 2u );

    pfsph::NeighbourRows<exec> rows;
    rows.allocate( b.inside, 2 );
    const int reported = pfsph::build_neighbour_rows( exec(), rows, b.sorted, b.inside, b.sorted,
                                                      b.grid, b.bins.offsets(), h, R, true );
    EXPECT_EQ( reported, static_cast<int>( longest ) );
    EXPECT_EQ( rows.capacity, 2 ) << "build_neighbour_rows itself must not grow";
    {
        const auto near = pfsph_test::host_copy( rows.near );
        const auto far = pfsph_test::host_copy( rows.far );
        int bad = 0;
        for ( int i = 0; i < b.inside; ++i )
            bad += near( i ) == static_cast<int>( want.near[i].size() ) &&
                           near( i ) + far( i ) == static_cast<int>( want.all[i].size() )
                       ? 0
                       : 1;
        EXPECT_EQ( bad, 0 ) << "counts of an overflowing build must still be exact";
    }

    pfsph::build_neighbour_rows_grow( exec(), rows, b.sorted, b.inside, b.sorted, b.grid,
                                      b.bins.offsets(), h, R, true );
    EXPECT_GE( rows.capacity, static_cast<int>( longest ) );
    expect_same_rows( read_rows( rows, b.inside ), want, "after growth" );

    // More query points than the rows were allocated for.
    auto more = points;
    const auto extra = pfsph_test::random_cloud<Dim, Scalar>( rng, lo, hi, 700 );
    more.insert( more.end(), extra.begin(), extra.end() );
    const auto b2 = bin_points<Dim, Scalar>( more, lo, hi, R );
    pfsph::build_neighbour_rows_grow( exec(), rows, b2.sorted, b2.inside, b2.sorted, b2.grid,
                                      b2.bins.offsets(), h, R, true );
    expect_same_rows( read_rows( rows, b2.inside ),
                      brute_force<Dim, Scalar>( b2.sorted_host, b2.inside, b2.sorted_host,
                                                b2.inside, h, R, true ),
                      "more query points" );
}

// Rows of one set against another (fluid against solid): nothing is skipped, coincident
// points (r = 0) are neighbours.
TYPED_TEST( NeighbourTest, QueriesAgainstAnotherSet )
{
    using Scalar = typename TypeParam::scalar_type;
    constexpr int Dim = TypeParam::dim;
    std::mt19937 rng( 5 );
    const auto lo = pfsph_test::constant_vec<Dim, Scalar>( 0.0 );
    const auto hi = pfsph_test::constant_vec<Dim, Scalar>( 1.0 );
    const Scalar h = Scalar( 0.07 ), R = Scalar( 0.11 );
    const auto queries = pfsph_test::random_cloud<Dim, Scalar>( rng, lo, hi, 900 );
    auto sources = pfsph_test::random_cloud<Dim, Scalar>( rng, lo, hi, 700 );
    sources.insert( sources.end(), queries.begin(), queries.begin() + 50 );
    const auto bq = bin_points<Dim, Scalar>( queries, lo, hi, R );
    const auto bs = bin_points<Dim, Scalar>( sources, lo, hi, R );
    pfsph::NeighbourRows<exec> rows;
    pfsph::build_neighbour_rows_grow( exec(), rows, bq.sorted, bq.inside, bs.sorted, bs.grid,
                                      bs.bins.offsets(), h, R, false );
    expect_same_rows( read_rows( rows, bq.inside ),
                      brute_force<Dim, Scalar>( bq.sorted_host, bq.inside, bs.sorted_host,
                                                bs.inside, h, R, false ),
                      "two sets" );
}

// The one-pass build of a set's rows against itself and against a second set: both match
// brute force, at reach 1 and 2, also when both start far too small and have to grow; and with
// a second set confined to a corner and its occupied-stencil flags, which let most queries skip
// the walk over it (binning the set again drops the flags: they would be stale).
TYPED_TEST( NeighbourTest, PairBuildMatchesBruteForce )
{
    using Scalar = typename TypeParam::scalar_type;
    constexpr int Dim = TypeParam::dim;
    std::mt19937 rng( 6 );
    const auto lo = pfsph_test::constant_vec<Dim, Scalar>( 0.0 );
    const auto hi = pfsph_test::constant_vec<Dim, Scalar>( 1.0 );
    const Scalar h = Scalar( 0.07 ), R = Scalar( 0.11 );
    const auto queries = pfsph_test::random_cloud<Dim, Scalar>( rng, lo, hi, 900 );
    const auto spread = pfsph_test::random_cloud<Dim, Scalar>( rng, lo, hi, 700 );
    const auto corner = pfsph_test::random_cloud<Dim, Scalar>(
        rng, lo, pfsph_test::constant_vec<Dim, Scalar>( 0.3 ), 400 );
    for ( const int reach : { 1, 2 } )
        for ( const int capacity : { 0, 2 } )
            for ( const bool flags : { false, true } )
            {
                const auto& sources = flags ? corner : spread;
                const std::string what = "reach " + std::to_string( reach ) + ", capacity " +
                                         std::to_string( capacity ) + ( flags ? ", flags" : "" );
                const auto bq = bin_points<Dim, Scalar>( queries, lo, hi, R, reach );
                auto bs = bin_points<Dim, Scalar>( sources, lo, hi, R, reach );
                EXPECT_EQ( bs.bins.occupied_stencils().extent( 0 ), 0u );
                if ( flags )
                {
                    bs.bins.mark_occupied_stencils( exec() );
                    const auto marks = pfsph_test::host_copy( bs.bins.occupied_stencils() );
                    ASSERT_EQ( static_cast<int>( marks.extent( 0 ) ), bs.grid.cells );
                    int empty = 0;
                    for ( const auto& x : queries )
                    {
                        int c[Dim];
                        bq.grid.coords( x, c );
                        empty += marks( bq.grid.linear( c ) ) == 0 ? 1 : 0;
                    }
                    EXPECT_GT( empty, static_cast<int>( queries.size() ) / 2 ) << what;
                }
                pfsph::NeighbourRows<exec> self_rows, other_rows;
                if ( capacity > 0 )
                {
                    self_rows.allocate( bq.inside, capacity );
                    other_rows.allocate( bq.inside, capacity );
                }
                pfsph::build_neighbour_rows_pair(
                    exec(), self_rows, other_rows, bq.sorted, bq.inside, bq.bins.offsets(),
                    bs.sorted, bs.bins.offsets(), bq.grid, h, R, bs.bins.occupied_stencils() );
                expect_same_rows( read_rows( self_rows, bq.inside ),
                                  brute_force<Dim, Scalar>( bq.sorted_host, bq.inside,
                                                            bq.sorted_host, bq.inside, h, R, true ),
                                  "self, " + what );
                expect_same_rows( read_rows( other_rows, bq.inside ),
                                  brute_force<Dim, Scalar>( bq.sorted_host, bq.inside,
                                                            bs.sorted_host, bs.inside, h, R,
                                                            false ),
                                  "other, " + what );
                const auto x = pfsph_test::to_view<Dim, Scalar>( sources, "test::sources" );
                bs.bins.bin( exec(), x, static_cast<int>( sources.size() ) );
                EXPECT_EQ( bs.bins.occupied_stencils().extent( 0 ), 0u ) << what;
            }
}

// The solver's path: update_neighbours() drops particles outside the domain, sorts the rest
// (carrying velocity and phase along) and builds fluid and solid rows for h and k h.
TYPED_TEST( NeighbourTest, SolverUpdateNeighboursMatchesBruteForce )
{
    using Scalar = typename TypeParam::scalar_type;
    using vec_type = typename TypeParam::vec_type;
    constexpr int Dim = TypeParam::dim;
    using Solver = pfsph::PcisphSolver<Dim, Scalar, exec, pfsph::CubicSpline, pfsph::CosineForce>;
    std::mt19937 rng( 6 );
    pfsph::PcisphConfig<Dim, Scalar> config;
    config.spacing = Scalar( Dim == 2 ? 0.02 : 0.04 );
    config.domain_lo = pfsph_test::constant_vec<Dim, Scalar>( 0.0 );
    config.domain_hi = pfsph_test::constant_vec<Dim, Scalar>( 1.0 );
    std::vector<pfsph::Phase> phases( 3 );
    phases[0] = { "water", true, 1000.0 };
    phases[1] = { "oil", true, 800.0 };
    phases[2] = { "wall", false, 0.0 };
    Solver solver( config, phases );

    auto x = pfsph_test::random_cloud<Dim, Scalar>(
        rng, pfsph_test::constant_vec<Dim, Scalar>( -0.05 ),
        pfsph_test::constant_vec<Dim, Scalar>( 1.05 ), Dim == 2 ? 1500 : 2500 );
    // Velocity and phase are functions of the position, to check they travel with it.
    auto velocity_of = []( const vec_type& p ) {
        vec_type v = p * Scalar( 2 );
        v[0] += Scalar( 1 );
        return v;
    };
    auto phase_of = []( const vec_type& p ) { return p[0] < Scalar( 0.5 ) ? 0 : 1; };
    std::vector<vec_type> v;
    std::vector<int> ph;
    int outside = 0;
    for ( const vec_type& p : x )
    {
        v.push_back( velocity_of( p ) );
        ph.push_back( phase_of( p ) );
        bool in = true;
        for ( int d = 0; d < Dim; ++d )
            in = in && p[d] >= Scalar( 0 ) && p[d] <= Scalar( 1 );
        outside += in ? 0 : 1;
    }
    ASSERT_GT( outside, 0 );
    // Solids: a random cloud inside the domain (solids outside it widen the grid, and with
    // it the region where fluid is kept: test_hard_cases covers that).
    const auto xs = pfsph_test::random_cloud<Dim, Scalar>(
        rng, pfsph_test::constant_vec<Dim, Scalar>( 0.0 ),
        pfsph_test::constant_vec<Dim, Scalar>( 1.0 ), Dim == 2 ? 800 : 1500 );
    const std::vector<int> sph( xs.size(), 2 );
    solver.set_particles( x, v, ph, xs, sph );

    for ( int round = 0; round < 2; ++round ) // the second sort starts from sorted particles
    {
        SCOPED_TRACE( "update " + std::to_string( round ) );
        const int removed = solver.update_neighbours();
        EXPECT_EQ( removed, round == 0 ? outside : 0 );
        EXPECT_EQ( solver.removed_total(), outside );
        const int nf = solver.fluid().count;
        ASSERT_EQ( nf, static_cast<int>( x.size() ) - outside );
        const auto fx = pfsph_test::host_copy( solver.fluid().x );
        const auto fv = pfsph_test::host_copy( solver.fluid().v );
        const auto fph = pfsph_test::host_copy( solver.fluid().phase );
        const auto sx = pfsph_test::host_copy( solver.solid().x );
        std::vector<vec_type> fluid( nf ), solid( solver.solid().count );
        int carried = 0;
        for ( int i = 0; i < nf; ++i )
        {
            fluid[i] = fx( i );
            const vec_type want_v = velocity_of( fx( i ) );
            bool same = fph( i ) == phase_of( fx( i ) );
            for ( int d = 0; d < Dim; ++d )
                same = same && fv( i )[d] == want_v[d];
            carried += same ? 1 : 0;
        }
        EXPECT_EQ( carried, nf ) << "velocity / phase did not travel with the position";
        ASSERT_EQ( solid.size(), xs.size() );
        for ( std::size_t b = 0; b < solid.size(); ++b )
            solid[b] = sx( b );
        const Scalar h = solver.support(), H = solver.interaction_radius();
        EXPECT_GT( H, h );
        expect_same_rows( read_rows( solver.fluid_rows(), nf ),
                          brute_force<Dim, Scalar>( fluid, nf, fluid, nf, h, H, true ),
                          "solver fluid rows" );
        expect_symmetric( read_rows( solver.fluid_rows(), nf ), "solver fluid rows" );
        expect_same_rows( read_rows( solver.solid_rows(), nf ),
                          brute_force<Dim, Scalar>( fluid, nf, solid,
                                                    static_cast<int>( solid.size() ), h, H, false ),
                          "solver solid rows" );
    }
}

} // namespace
