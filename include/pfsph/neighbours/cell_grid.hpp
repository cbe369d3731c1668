#pragma once
//! \file cell_grid.hpp
//! Uniform grid with a counting sort by cell (count, scan, scatter), as in Cabana's
//! LinkedCellList. Cells are numbered lexicographically (x fastest), so the cells x-r .. x+r of
//! a row are one contiguous range of sorted particles: a neighbour query visits (2r+1)^(Dim-1)
//! ranges instead of (2r+1)^Dim cells.
//!
//! The reach r splits the search radius R into cells of R / r. A query inspects (2r+1)^Dim
//! cells for a ball of the radius: with r = 1, 27 R^3 for 4.19 R^3 in 3D (6.4 candidates per
//! neighbour) and 9 R^2 for 3.14 R^2 in 2D (2.9); with r = 2, 15.6 R^3 (3.7) over 25 ranges
//! and 6.25 R^2 (2.0) over 5 ranges.

#include <pfsph/core/vec.hpp>

#include <stdexcept>
#include <string>

namespace pfsph
{

//! Geometry of the grid: value type, copied into kernels.
template <int Dim, class Scalar>
struct GridGeometry
{
    using vec_type = Vec<Dim, Scalar>;
    vec_type lo;        //!< lower corner of the padded grid (one ghost cell below the region)
    vec_type region_lo; //!< particles outside [region_lo, region_hi] fall into the sentinel bin
    vec_type region_hi;
    Scalar inv_cell;
    int reach;  //!< cells per search radius: a query covers cells c-reach .. c+reach per axis
    int n[Dim]; //!< cells per axis including `reach` ghost layers on both sides
    int cells;  //!< total number of cells (the sentinel bin has index `cells`)

    //! A grid over `[region_lo, region_hi]` for queries of radius `radius`: cells of edge
    //! radius / reach, padded by `reach` cells.
    static GridGeometry make( const vec_type& rlo, const vec_type& rhi, Scalar radius,
                              int reach = 1 )
    {
        return make( rlo, rhi, radius, rlo, rhi, reach );
    }

    //! A grid over `[grid_lo, grid_hi]` that keeps only points inside `[keep_lo, keep_hi]`,
    //! which must lie within the grid's bounds.
    static GridGeometry make( const vec_type& rlo, const vec_type& rhi, Scalar radius,
                              const vec_type& keep_lo, const vec_type& keep_hi, int reach = 1 )
    {
        if ( !( radius > Scalar( 0 ) ) )
            throw std::invalid_argument( "pfsph::GridGeometry: search radius must be positive" );
        if ( reach < 1 || reach > 3 )
            throw std::invalid_argument( "pfsph::GridGeometry: reach must be 1, 2 or 3, got " +
                                         std::to_string( reach ) );
        // A cell edge a hair above radius / reach, so that round-off never lets a point at
        // distance < radius lie beyond `reach` cells.
        const Scalar cell = radius / Scalar( reach ) * ( Scalar( 1 ) + Scalar( 1e-5 ) );
        GridGeometry g{};
        g.reach = reach;
        g.region_lo = rlo;
        g.region_hi = rhi;
        g.inv_cell = Scalar( 1 ) / cell;
        long long total = 1;
        for ( int d = 0; d < Dim; ++d )
        {
            if ( !( rhi[d] >= rlo[d] ) )
                throw std::invalid_argument( "pfsph::GridGeometry: empty region" );
            g.lo[d] = rlo[d] - Scalar( reach ) * cell;
            const long long inner = static_cast<long long>( ( rhi[d] - rlo[d] ) * g.inv_cell ) + 1;
            g.n[d] = static_cast<int>( inner + 2 * reach );
            total *= g.n[d];
        }
        if ( total > ( 1LL << 30 ) )
            throw std::invalid_argument(
                "pfsph::GridGeometry: too many cells (" + std::to_string( total ) +
                "); enlarge the search radius, lower the reach or shrink the domain" );
        g.cells = static_cast<int>( total );
        for ( int d = 0; d < Dim; ++d )
        {
            if ( !( keep_lo[d] >= rlo[d] && keep_hi[d] <= rhi[d] && keep_hi[d] >= keep_lo[d] ) )
                throw std::invalid_argument(
                    "pfsph::GridGeometry: the kept region must lie inside the grid" );
            g.region_lo[d] = keep_lo[d];
            g.region_hi[d] = keep_hi[d];
        }
        return g;
    }

    KOKKOS_INLINE_FUNCTION bool inside( const vec_type& x ) const
    {
        for ( int d = 0; d < Dim; ++d )
            if ( !( x[d] >= region_lo[d] && x[d] <= region_hi[d] ) )
                return false;
        return true;
    }

    //! Integer cell coordinates of a point inside the region (in [reach, n-1-reach] per axis).
    KOKKOS_INLINE_FUNCTION void coords( const vec_type& x, int c[Dim] ) const
    {
        for ( int d = 0; d < Dim; ++d )
        {
            int k = static_cast<int>( ( x[d] - lo[d] ) * inv_cell );
            c[d] = k < reach ? reach : ( k > n[d] - 1 - reach ? n[d] - 1 - reach : k );
        }
    }

    KOKKOS_INLINE_FUNCTION int linear( const int c[Dim] ) const
    {
        return Dim == 2 ? c[0] + n[0] * c[1] : c[0] + n[0] * ( c[1] + n[1] * c[2] );
    }

    //! Cell index, or `cells` (the sentinel bin) for points outside the region or not finite.
    KOKKOS_INLINE_FUNCTION int cell_of( const vec_type& x ) const
    {
        if ( !inside( x ) )
            return cells;
        int c[Dim];
        coords( x, c );
        return linear( c );
    }

    //! Calls `f(begin, end)` for each of the contiguous particle ranges of the (2 reach + 1)^Dim
    //! cells around the cell of `x`; `offsets` are the bin offsets of a sorted particle set.
    template <class Offsets, class F>
    KOKKOS_INLINE_FUNCTION void for_each_row( const vec_type& x, const Offsets& offsets,
                                              F&& f ) const
    {
        int c[Dim];
        coords( x, c );
        for_each_row_of_cell( c, offsets, f );
    }

    //! The same for the cell of coordinates `c` (each in [reach, n-1-reach]).
    template <class Offsets, class F>
    KOKKOS_INLINE_FUNCTION void for_each_row_of_cell( const int c[Dim], const Offsets& offsets,
                                                      F&& f ) const
    {
        const int r = reach;
        if ( Dim == 2 )
        {
            for ( int dy = -r; dy <= r; ++dy )
            {
                const int row = n[0] * ( c[1] + dy );
                f( offsets( row + c[0] - r ), offsets( row + c[0] + r + 1 ) );
            }
        }
        else
        {
            for ( int dz = -r; dz <= r; ++dz )
                for ( int dy = -r; dy <= r; ++dy )
                {
                    const int row = n[0] * ( c[1] + dy + n[1] * ( c[2] + dz ) );
                    f( offsets( row + c[0] - r ), offsets( row + c[0] + r + 1 ) );
                }
        }
    }
};

namespace detail
{
//! flags(k) of CellBinning::mark_occupied_stencils: 1 where the stencil of cell k holds a point
//! of the binned set, and for the cells no query starts from (never read). A functor at
//! namespace scope: nvcc rejects kernels of types nested private in a class.
template <int Dim, class Scalar, class Offsets, class Flags>
struct StencilMarker
{
    GridGeometry<Dim, Scalar> grid;
    Offsets offsets;
    Flags flags;

    KOKKOS_INLINE_FUNCTION void operator()( const int k ) const
    {
        int c[Dim];
        int rest = k;
        bool query_cell = true;
        for ( int d = 0; d < Dim; ++d )
        {
            c[d] = rest % grid.n[d];
            rest /= grid.n[d];
            query_cell = query_cell && c[d] >= grid.reach && c[d] <= grid.n[d] - 1 - grid.reach;
        }
        bool occupied = !query_cell;
        if ( query_cell )
            grid.for_each_row_of_cell( c, offsets, [&]( const int begin, const int end ) {
                occupied = occupied || end > begin;
            } );
        flags( k ) = occupied ? 1 : 0;
    }
};
} // namespace detail

//! Counting sort of a particle set by cell. After `bin`, `permutation(new) = old`,
//! `offsets(c) .. offsets(c+1)` is the range of cell c in the new order, and particles past
//! `inside_count()` lie outside the region (they are dropped by the caller).
template <int Dim, class Scalar, class ExecutionSpace>
class CellBinning
{
  public:
    using execution_space = ExecutionSpace;
    using memory_space = typename ExecutionSpace::memory_space;
    using geometry_type = GridGeometry<Dim, Scalar>;
    using index_view = Kokkos::View<int*, Kokkos::LayoutRight, memory_space>;

    CellBinning() = default;
    explicit CellBinning( const geometry_type& g )
        : _geometry( g ),
          _counts( "pfsph::CellBinning::counts", g.cells + 1 ),
          _offsets( "pfsph::CellBinning::offsets", g.cells + 2 )
    {}

    using flag_view = Kokkos::View<unsigned char*, Kokkos::LayoutRight, memory_space>;

    const geometry_type& geometry() const { return _geometry; }
    const index_view& offsets() const { return _offsets; }
    //! After mark_occupied_stencils: flag(c) = 0 where no binned point lies in the cells a query
    //! from cell c walks; empty (extent 0) before, and again after every bin().
    const flag_view& occupied_stencils() const { return _occupied; }
    const index_view& permutation() const { return _permutation; }
    int inside_count() const { return _inside; }

    //! Bins `x(0 .. n-1)`; returns the number of particles inside the region.
    template <class PositionView>
    int bin( const execution_space& space, const PositionView& x, int n )
    {
        Kokkos::Profiling::pushRegion( "pfsph::CellBinning::bin" );
        _occupied = flag_view(); // stale once the points move
        if ( static_cast<int>( _cell.extent( 0 ) ) < n )
        {
            _cell = index_view( "pfsph::CellBinning::cell", n );
            _rank = index_view( "pfsph::CellBinning::rank", n );
            _permutation = index_view( "pfsph::CellBinning::permutation", n );
        }
        const geometry_type g = _geometry;
        auto counts = _counts;
        auto offsets = _offsets;
        auto cell = _cell;
        auto rank = _rank;
        auto perm = _permutation;
        Kokkos::deep_copy( space, counts, 0 );
        Kokkos::parallel_for(
            "pfsph::CellBinning::count", Kokkos::RangePolicy<execution_space>( space, 0, n ),
            KOKKOS_LAMBDA( const int i ) {
                const int c = g.cell_of( x( i ) );
                cell( i ) = c;
                rank( i ) = pfsph::atomic_fetch_add( &counts( c ), 1 );
            } );
        const int bins = g.cells + 1;
        Kokkos::parallel_scan(
            "pfsph::CellBinning::scan", Kokkos::RangePolicy<execution_space>( space, 0, bins ),
            KOKKOS_LAMBDA( const int c, int& sum, const bool final ) {
                if ( final )
                    offsets( c ) = sum;
                sum += counts( c );
                if ( final && c == bins - 1 )
                    offsets( bins ) = sum;
            } );
        Kokkos::parallel_for(
            "pfsph::CellBinning::scatter", Kokkos::RangePolicy<execution_space>( space, 0, n ),
            KOKKOS_LAMBDA( const int i ) { perm( offsets( cell( i ) ) + rank( i ) ) = i; } );
        // The atomic ranks order a cell's particles by thread timing; ordering each cell by
        // index makes the permutation, and so every sum over neighbours, the same in every run.
        // The particle that took rank 0 sorts its cell: one pass over the particles, which in
        // a grid of cells of R / reach are several times fewer than the cells.
        Kokkos::parallel_for(
            "pfsph::CellBinning::order", Kokkos::RangePolicy<execution_space>( space, 0, n ),
            KOKKOS_LAMBDA( const int i ) {
                if ( rank( i ) == 0 )
                    sort_indices( perm, offsets( cell( i ) ), offsets( cell( i ) + 1 ) );
            } );
        int inside = 0;
        auto sentinel = Kokkos::subview( offsets, g.cells );
        Kokkos::deep_copy( inside, sentinel );
        _inside = inside;
        Kokkos::Profiling::popRegion();
        return inside;
    }

    //! Marks, for every cell a query can start from, whether its stencil holds a binned point
    //! (occupied_stencils()), so that a query against a set that is mostly far away (a fluid
    //! against static walls) skips the walk where it would find nothing. One pass over the cells,
    //! (2 reach + 1)^(Dim-1) row ranges each: worth it for a set binned once and queried every
    //! step; bin() drops the flags.
    void mark_occupied_stencils( const execution_space& space )
    {
        _occupied = flag_view(
            Kokkos::view_alloc( Kokkos::WithoutInitializing, "pfsph::CellBinning::occupied" ),
            _geometry.cells );
        Kokkos::parallel_for( "pfsph::CellBinning::mark_occupied_stencils",
                              Kokkos::RangePolicy<execution_space>( space, 0, _geometry.cells ),
                              detail::StencilMarker<Dim, Scalar, index_view, flag_view>{
                                  _geometry, _offsets, _occupied } );
    }

    //! Sorts `v(begin .. end-1)` ascending: insertion sort for the particles of a cell (nearly
    //! sorted after the previous step's reordering, so about one comparison each), heap sort
    //! beyond 256, so that a stack of many particles in one cell costs n log n.
    template <class View>
    KOKKOS_INLINE_FUNCTION static void sort_indices( const View& v, const int begin, const int end )
    {
        const int n = end - begin;
        if ( n <= 256 )
        {
            for ( int a = begin + 1; a < end; ++a )
            {
                const int key = v( a );
                int b = a - 1;
                for ( ; b >= begin && v( b ) > key; --b )
                    v( b + 1 ) = v( b );
                v( b + 1 ) = key;
            }
            return;
        }
        // Max-heap on v(begin + 0 .. n-1), then repeatedly move the maximum to the end.
        auto sift = [&]( int root, const int size ) {
            const int key = v( begin + root );
            for ( int child = 2 * root + 1; child < size; child = 2 * root + 1 )
            {
                if ( child + 1 < size && v( begin + child + 1 ) > v( begin + child ) )
                    ++child;
                if ( v( begin + child ) <= key )
                    break;
                v( begin + root ) = v( begin + child );
                root = child;
            }
            v( begin + root ) = key;
        };
        for ( int root = n / 2 - 1; root >= 0; --root )
            sift( root, n );
        for ( int size = n - 1; size > 0; --size )
        {
            const int top = v( begin );
            v( begin ) = v( begin + size );
            v( begin + size ) = top;
            sift( 0, size );
        }
    }

  private:
    geometry_type _geometry{};
    index_view _counts;
    index_view _offsets;
    index_view _cell;
    index_view _rank;
    index_view _permutation;
    flag_view _occupied;
    int _inside = 0;
};

} // namespace pfsph
