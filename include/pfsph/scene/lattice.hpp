#pragma once

//! \file lattice.hpp
//! Cubic (square in 2D) particle lattices for scene generation.
//!
//! A lattice has an origin and a spacing `dx`; lattice point `i` (a 3-index, the third index
//! always 0 in 2D) sits at the centre of its cell, `origin + (i + 0.5) * dx`. Fluid blocks share
//! one lattice anchored at `domain.min`, so overlapping blocks can be deduplicated by index.

#include "pfsph/scene/scene_spec.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace pfsph
{
namespace scene
{

//! Tolerance, in cells, for deciding whether a cell fits a box (absorbs rounding of `ext / dx`).
constexpr double lattice_tolerance = 1e-6;

//! A half-open range of lattice indices `[lo, hi)` per axis.
struct IndexRange
{
    std::array<std::int64_t, 3> lo{ 0, 0, 0 };
    std::array<std::int64_t, 3> hi{ 1, 1, 1 };

    std::int64_t extent( int axis ) const { return hi[axis] > lo[axis] ? hi[axis] - lo[axis] : 0; }
    std::int64_t count() const { return extent( 0 ) * extent( 1 ) * extent( 2 ); }
};

//! A lattice of spacing `dx` anchored at `origin`.
struct Lattice
{
    int dim = 2;
    std::array<double, 3> origin{ 0.0, 0.0, 0.0 };
    double dx = 1.0;

    //! Centre of lattice point `index`, written to `x[0 .. dim)`.
    void position( const std::array<std::int64_t, 3>& index, double* x ) const
    {
        for ( int d = 0; d < dim; ++d )
            x[d] = origin[d] + ( static_cast<double>( index[d] ) + 0.5 ) * dx;
    }
};

//! A lattice anchored at `origin` (a point of `dim` components).
inline Lattice make_lattice( int dim, const std::vector<double>& origin, double dx )
{
    Lattice lattice;
    lattice.dim = dim;
    lattice.dx = dx;
    for ( int d = 0; d < dim; ++d )
        lattice.origin[d] = origin[d];
    return lattice;
}

//! Number of whole cells of size `dx` in the length `extent`.
inline std::int64_t whole_cells( double extent, double dx )
{
    return static_cast<std::int64_t>( std::floor( extent / dx + lattice_tolerance ) );
}

//! Indices of the cells lying entirely inside `box`.
inline IndexRange cells_inside_box( const Lattice& lattice, const BoxSpec& box )
{
    IndexRange range;
    for ( int d = 0; d < lattice.dim; ++d )
    {
        double lo = ( box.min[d] - lattice.origin[d] ) / lattice.dx;
        double hi = ( box.max[d] - lattice.origin[d] ) / lattice.dx;
        range.lo[d] = static_cast<std::int64_t>( std::ceil( lo - lattice_tolerance ) );
        range.hi[d] = static_cast<std::int64_t>( std::floor( hi + lattice_tolerance ) );
    }
    return range;
}

//! Indices whose points may lie within `radius` of `center` (a bounding range).
inline IndexRange cells_around_sphere( const Lattice& lattice, const std::vector<double>& center,
                                       double radius )
{
    IndexRange range;
    for ( int d = 0; d < lattice.dim; ++d )
    {
        double lo = ( center[d] - radius - lattice.origin[d] ) / lattice.dx - 0.5;
        double hi = ( center[d] + radius - lattice.origin[d] ) / lattice.dx - 0.5;
        range.lo[d] = static_cast<std::int64_t>( std::floor( lo ) );
        range.hi[d] = static_cast<std::int64_t>( std::ceil( hi ) ) + 1;
    }
    return range;
}

//! Intersection of two ranges.
inline IndexRange intersect( const IndexRange& a, const IndexRange& b )
{
    IndexRange range;
    for ( int d = 0; d < 3; ++d )
    {
        range.lo[d] = a.lo[d] > b.lo[d] ? a.lo[d] : b.lo[d];
        range.hi[d] = a.hi[d] < b.hi[d] ? a.hi[d] : b.hi[d];
    }
    return range;
}

//! Calls `f( index )` for every index of `range`, the first axis fastest.
template <class Function>
void for_each_index( const IndexRange& range, Function&& f )
{
    std::array<std::int64_t, 3> index;
    for ( index[2] = range.lo[2]; index[2] < range.hi[2]; ++index[2] )
        for ( index[1] = range.lo[1]; index[1] < range.hi[1]; ++index[1] )
            for ( index[0] = range.lo[0]; index[0] < range.hi[0]; ++index[0] )
                f( index );
}

//! Squared distance of the first `dim` components of `x` from `center`.
inline double squared_distance( const double* x, const std::vector<double>& center, int dim )
{
    double r2 = 0.0;
    for ( int d = 0; d < dim; ++d )
        r2 += ( x[d] - center[d] ) * ( x[d] - center[d] );
    return r2;
}

} // namespace scene
} // namespace pfsph
