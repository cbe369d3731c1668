#pragma once
//! \file neighbour_list.hpp
//! Per-particle neighbour lists for two radii, built from cell-sorted particles.
//! Each row holds the neighbours within the small radius (h, SPH sums) at its front and the
//! ones between h and the large radius (k*h, interaction force and covariance) at its back,
//! so one build serves both radii. Rows have a fixed capacity; a build that overflows
//! reports the size it needed and is repeated with that capacity.
//! Layout: the execution space's preferred layout (rows contiguous on the host, columns
//! contiguous on GPUs, so a warp reads one k-th neighbour of 32 particles at once).

#include <pfsph/neighbours/cell_grid.hpp>

namespace pfsph
{

//! Policy of loops over neighbour rows: their lengths vary (walls, free surfaces), so OpenMP
//! threads take chunks dynamically; GPU backends ignore the schedule. The results do not depend
//! on which thread takes which chunk (each particle writes only its own entries; reductions
//! over it are integer or max), so runs stay reproducible.
template <class ExecutionSpace>
using row_policy = Kokkos::RangePolicy<ExecutionSpace, Kokkos::Schedule<Kokkos::Dynamic>>;

//! Neighbour rows of one particle set against one other (fluid-fluid or fluid-solid).
template <class ExecutionSpace>
struct NeighbourRows
{
    using execution_space = ExecutionSpace;
    using memory_space = typename ExecutionSpace::memory_space;
    using layout = typename ExecutionSpace::array_layout;
    using table_view = Kokkos::View<int**, layout, memory_space>;
    using count_view = Kokkos::View<int*, Kokkos::LayoutRight, memory_space>;

    table_view table; //!< table(i, k): k-th neighbour of i
    count_view near;  //!< neighbours within h at table(i, 0 .. near-1)
    count_view far;   //!< neighbours in [h, k h) at table(i, capacity-far .. capacity-1)
    int capacity = 0;
    int longest_near = 0; //!< most neighbours within h in one row, from the last build

    //! f(j) for every neighbour closer than h (at the positions of the last build).
    template <class F>
    KOKKOS_INLINE_FUNCTION void for_near( const int i, F&& f ) const
    {
        const int n = near( i );
        for ( int k = 0; k < n; ++k )
            f( table( i, k ) );
    }

    //! f(k, j) for every neighbour j closer than h, k its column in the row (the index of a
    //! per-pair value stored beside the row, e.g. the solver's kernel gradients).
    template <class F>
    KOKKOS_INLINE_FUNCTION void for_near_slots( const int i, F&& f ) const
    {
        const int n = near( i );
        for ( int k = 0; k < n; ++k )
            f( k, table( i, k ) );
    }

    //! f(j) for every neighbour closer than the large radius. Both parts are walked from
    //! their own end of the row (near from column 0 up, far from the last column down), so
    //! the m-th step of every particle reads the same column: one coalesced access per warp
    //! on GPUs whatever the particles' row lengths.
    template <class F>
    KOKKOS_INLINE_FUNCTION void for_all( const int i, F&& f ) const
    {
        const int n = near( i );
        for ( int k = 0; k < n; ++k )
            f( table( i, k ) );
        const int last = static_cast<int>( table.extent( 1 ) ) - 1;
        const int stop = last - far( i );
        for ( int k = last; k > stop; --k )
            f( table( i, k ) );
    }

    void allocate( int n, int cap )
    {
        capacity = cap;
        table = table_view(
            Kokkos::view_alloc( Kokkos::WithoutInitializing, "pfsph::NeighbourRows::table" ), n,
            cap );
        near = count_view( "pfsph::NeighbourRows::near", n );
        far = count_view( "pfsph::NeighbourRows::far", n );
    }
};

//! Fills row i of `table`/`near`/`far` (capacity `cap`) with the points of `xs` within
//! `r2_large` of `xi` (squared radii), closer than `r2_small` at the front; skips `self`.
//! `cell`: the grid coordinates of xi's cell (grid.coords), computed once for both sets.
//! Returns the row's full length, which may exceed the capacity (then the row is incomplete).
template <class Grid, class Vec, class SourceView, class Offsets, class Table, class Counts,
          class Scalar>
KOKKOS_INLINE_FUNCTION int fill_neighbour_row( const Grid& grid, const int* cell, const int i,
                                               const Vec& xi, const int self, const SourceView& xs,
                                               const Offsets& offsets, const Table& table,
                                               const Counts& near, const Counts& far, const int cap,
                                               const Scalar r2_small, const Scalar r2_large )
{
    int n_near = 0;
    int n_far = 0;
    grid.for_each_row_of_cell( cell, offsets, [&]( const int begin, const int end ) {
        for ( int j = begin; j < end; ++j )
        {
            if ( j == self )
                continue;
            const Scalar r2 = squared_norm( xi - xs( j ) );
            if ( !( r2 < r2_large ) )
                continue;
            const bool is_near = r2 < r2_small;
            if ( n_near + n_far < cap )
                table( i, is_near ? n_near : cap - 1 - n_far ) = j;
            n_near += is_near ? 1 : 0;
            n_far += is_near ? 0 : 1;
        }
    } );
    near( i ) = n_near;
    far( i ) = n_far;
    return n_near + n_far;
}

//! Builds `rows` of the query points `xq(0..nq-1)` against the binned points `xs`
//! (skipping j == i when `same_set`). Returns the largest row length found; if it exceeds
//! the capacity the rows are incomplete and the caller must rebuild with more capacity.
template <int Dim, class Scalar, class ExecutionSpace, class QueryView, class SourceView,
          class Offsets>
int build_neighbour_rows( const ExecutionSpace& space, NeighbourRows<ExecutionSpace>& rows,
                          const QueryView& xq, int nq, const SourceView& xs,
                          const GridGeometry<Dim, Scalar>& grid, const Offsets& offsets,
                          Scalar small_radius, Scalar large_radius, bool same_set )
{
    if ( static_cast<int>( rows.near.extent( 0 ) ) < nq || rows.capacity <= 0 )
        rows.allocate( nq, rows.capacity > 0 ? rows.capacity : 16 );
    const Scalar r2_small = small_radius * small_radius;
    const Scalar r2_large = large_radius * large_radius;
    auto table = rows.table;
    auto near = rows.near;
    auto far = rows.far;
    const int cap = rows.capacity;
    int longest = 0, longest_near = 0;
    Kokkos::parallel_reduce(
        "pfsph::build_neighbour_rows", row_policy<ExecutionSpace>( space, 0, nq ),
        KOKKOS_LAMBDA( const int i, int& most, int& most_near ) PFSPH_INLINE_CALLS {
            const auto xi = xq( i );
            int c[Dim];
            grid.coords( xi, c );
            const int length = fill_neighbour_row( grid, c, i, xi, same_set ? i : -1, xs, offsets,
                                                   table, near, far, cap, r2_small, r2_large );
            most = length > most ? length : most;
            most_near = near( i ) > most_near ? near( i ) : most_near;
        },
        Kokkos::Max<int>( longest ), Kokkos::Max<int>( longest_near ) );
    rows.longest_near = longest_near;
    return longest;
}

//! Builds rows, growing the capacity until every neighbour fits.
template <int Dim, class Scalar, class ExecutionSpace, class QueryView, class SourceView,
          class Offsets>
void build_neighbour_rows_grow( const ExecutionSpace& space, NeighbourRows<ExecutionSpace>& rows,
                                const QueryView& xq, int nq, const SourceView& xs,
                                const GridGeometry<Dim, Scalar>& grid, const Offsets& offsets,
                                Scalar small_radius, Scalar large_radius, bool same_set )
{
    for ( ;; )
    {
        const int longest = build_neighbour_rows( space, rows, xq, nq, xs, grid, offsets,
                                                  small_radius, large_radius, same_set );
        if ( longest <= rows.capacity )
            return;
        rows.allocate( static_cast<int>( rows.near.extent( 0 ) ), longest + longest / 4 + 4 );
    }
}

//! Builds the rows of `xq(0..nq-1)` against itself (`self_rows`) and against the binned points
//! `xs` of a second set (`other_rows`, on the same grid with its own `other_offsets`) in one
//! pass, growing either capacity until every neighbour fits. One kernel and one host
//! synchronisation instead of two when nothing overflows. `other_occupied`, when not empty,
//! is the second set's CellBinning::occupied_stencils(): queries from cells whose stencil holds
//! none of its points get empty rows without walking it (the same rows, faster).
template <
    int Dim, class Scalar, class ExecutionSpace, class QueryView, class SourceView, class Offsets,
    class Flags =
        Kokkos::View<unsigned char*, Kokkos::LayoutRight, typename ExecutionSpace::memory_space>>
void build_neighbour_rows_pair( const ExecutionSpace& space,
                                NeighbourRows<ExecutionSpace>& self_rows,
                                NeighbourRows<ExecutionSpace>& other_rows, const QueryView& xq,
                                int nq, const Offsets& self_offsets, const SourceView& xs,
                                const Offsets& other_offsets, const GridGeometry<Dim, Scalar>& grid,
                                Scalar small_radius, Scalar large_radius,
                                const Flags& other_occupied = Flags() )
{
    const bool use_flags = other_occupied.extent( 0 ) > 0;
    for ( NeighbourRows<ExecutionSpace>* rows : { &self_rows, &other_rows } )
        if ( static_cast<int>( rows->near.extent( 0 ) ) < nq || rows->capacity <= 0 )
            rows->allocate( nq, rows->capacity > 0 ? rows->capacity : 16 );
    const Scalar r2_small = small_radius * small_radius;
    const Scalar r2_large = large_radius * large_radius;
    const NeighbourRows<ExecutionSpace> a = self_rows, b = other_rows;
    const int cap_a = a.capacity, cap_b = b.capacity;
    int longest_a = 0, longest_b = 0, near_a = 0, near_b = 0;
    Kokkos::parallel_reduce(
        "pfsph::build_neighbour_rows_pair", row_policy<ExecutionSpace>( space, 0, nq ),
        KOKKOS_LAMBDA( const int i, int& most_a, int& most_b, int& most_near_a, int& most_near_b )
            PFSPH_INLINE_CALLS {
                const auto xi = xq( i );
                int c[Dim];
                grid.coords( xi, c );
                const int la = fill_neighbour_row( grid, c, i, xi, i, xq, self_offsets, a.table,
                                                   a.near, a.far, cap_a, r2_small, r2_large );
                int lb = 0;
                if ( !use_flags || other_occupied( grid.linear( c ) ) )
                    lb = fill_neighbour_row( grid, c, i, xi, -1, xs, other_offsets, b.table, b.near,
                                             b.far, cap_b, r2_small, r2_large );
                else
                    b.near( i ) = b.far( i ) = 0;
                most_a = la > most_a ? la : most_a;
                most_b = lb > most_b ? lb : most_b;
                most_near_a = a.near( i ) > most_near_a ? a.near( i ) : most_near_a;
                most_near_b = b.near( i ) > most_near_b ? b.near( i ) : most_near_b;
            },
        Kokkos::Max<int>( longest_a ), Kokkos::Max<int>( longest_b ), Kokkos::Max<int>( near_a ),
        Kokkos::Max<int>( near_b ) );
    self_rows.longest_near = near_a;
    other_rows.longest_near = near_b;
    if ( longest_a > cap_a )
        build_neighbour_rows_grow( space, self_rows, xq, nq, xq, grid, self_offsets, small_radius,
                                   large_radius, true );
    if ( longest_b > cap_b )
        build_neighbour_rows_grow( space, other_rows, xq, nq, xs, grid, other_offsets, small_radius,
                                   large_radius, false );
}

} // namespace pfsph
