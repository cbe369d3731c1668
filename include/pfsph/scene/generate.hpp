#pragma once

//! \file generate.hpp
//! Initial particles of a scene: host arrays, ready to copy into the library's particle storage.
//!
//! Fluid blocks fill one lattice of spacing `dx` anchored at `domain.min` (cells lying entirely
//! inside a box; lattice points within the radius of a sphere). Where fluid blocks overlap, the
//! earlier block keeps the lattice point (and gives it its phase and velocity). Fluid lattice
//! points covered by a solid block are dropped, so solids can be placed inside fluid.
//!
//! Solid blocks use their own lattices of spacing `dx`: a container's is anchored at its
//! interior's min corner, so wall particle centres lie `(l + 0.5) * dx` outside the wall planes,
//! `l = 0 .. layers-1`, corners and edges filled; a solid box's at its min corner; a sphere
//! shell's at its centre (points at `center + (i + 0.5) * dx` with `radius <= |x - center| <
//! radius + layers * dx`).

#include "pfsph/scene/lattice.hpp"
#include "pfsph/scene/scene_spec.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_set>
#include <vector>

namespace pfsph
{

//! Particles of a scene, in host arrays. Positions and velocities are interleaved, `dim`
//! components per particle (`x0 y0 [z0] x1 y1 ...`); phases are indices into
//! `SceneSpec::phases`.
struct ParticleSet
{
    int dim = 2;
    double particle_spacing = 0.0;         //!< dx
    std::vector<double> fluid_positions;   //!< dim * fluid_count()
    std::vector<double> fluid_velocities;  //!< dim * fluid_count()
    std::vector<int> fluid_phase;          //!< fluid_count()
    std::vector<double> solid_positions;   //!< dim * solid_count()
    std::vector<int> solid_phase;          //!< solid_count()
    std::vector<std::size_t> phase_counts; //!< particles of each phase (fluid or solid)
    std::size_t fluid_removed = 0;         //!< fluid lattice points dropped under solid blocks

    std::size_t fluid_count() const { return fluid_phase.size(); }
    std::size_t solid_count() const { return solid_phase.size(); }
    //! Volume (area in 2D) of one particle, `dx^dim`.
    double particle_volume() const { return std::pow( particle_spacing, dim ); }
};

namespace scene
{

//! The fluid lattice of a scene: anchored at `domain.min`, spacing `dx`.
inline Lattice fluid_lattice( const SceneSpec& spec )
{
    return make_lattice( spec.dim, spec.domain.min, spec.particle_spacing );
}

//! The whole cells of the domain on the fluid lattice.
inline IndexRange domain_cells( const SceneSpec& spec )
{
    IndexRange range;
    for ( int d = 0; d < spec.dim; ++d )
        range.hi[d] = whole_cells( spec.domain.max[d] - spec.domain.min[d], spec.particle_spacing );
    return range;
}

//! Calls `f( index, x )` for every fluid lattice point of `block` (before deduplication).
template <class Function>
void for_each_fluid_block_point( const SceneSpec& spec, const FluidBlockSpec& block, Function&& f )
{
    const Lattice lattice = fluid_lattice( spec );
    const IndexRange domain = domain_cells( spec );
    double x[3] = { 0.0, 0.0, 0.0 };
    if ( block.shape == "box" )
    {
        for_each_index( intersect( cells_inside_box( lattice, block.box ), domain ),
                        [&]( const std::array<std::int64_t, 3>& index ) {
                            lattice.position( index, x );
                            f( index, x );
                        } );
    }
    else
    {
        const double r2 = block.radius * block.radius * ( 1.0 + 1e-12 );
        for_each_index(
            intersect( cells_around_sphere( lattice, block.center, block.radius ), domain ),
            [&]( const std::array<std::int64_t, 3>& index ) {
                lattice.position( index, x );
                if ( squared_distance( x, block.center, spec.dim ) <= r2 )
                    f( index, x );
            } );
    }
}

//! Number of interior cells of a container along `axis` (the loader checks that the extent is a
//! whole number of cells).
inline std::int64_t container_cells( const SolidBlockSpec& block, int axis, double dx )
{
    return std::llround( ( block.box.max[axis] - block.box.min[axis] ) / dx );
}

//! Calls `f( x )` for every particle of the solid block `block`.
template <class Function>
void for_each_solid_block_point( const SceneSpec& spec, const SolidBlockSpec& block, Function&& f )
{
    const int dim = spec.dim;
    const double dx = spec.particle_spacing;
    double x[3] = { 0.0, 0.0, 0.0 };
    if ( block.shape == "container" )
    {
        const Lattice lattice = make_lattice( dim, block.box.min, dx );
        IndexRange interior;
        IndexRange walls;
        for ( int d = 0; d < dim; ++d )
        {
            interior.hi[d] = container_cells( block, d, dx );
            walls.lo[d] = -block.layers;
            walls.hi[d] = interior.hi[d] + block.layers;
        }
        if ( block.open_top )
            walls.hi[dim - 1] = interior.hi[dim - 1];
        for_each_index( walls, [&]( const std::array<std::int64_t, 3>& index ) {
            bool inside = true;
            for ( int d = 0; d < dim; ++d )
                inside = inside && index[d] >= 0 && index[d] < interior.hi[d];
            if ( inside )
                return;
            lattice.position( index, x );
            f( x );
        } );
    }
    else if ( block.shape == "box" )
    {
        const Lattice lattice = make_lattice( dim, block.box.min, dx );
        IndexRange cells;
        for ( int d = 0; d < dim; ++d )
            cells.hi[d] = whole_cells( block.box.max[d] - block.box.min[d], dx );
        for_each_index( cells, [&]( const std::array<std::int64_t, 3>& index ) {
            lattice.position( index, x );
            f( x );
        } );
    }
    else
    {
        const Lattice lattice = make_lattice( dim, block.center, dx );
        const double inner = block.radius;
        const double outer = block.radius + block.layers * dx;
        for_each_index( cells_around_sphere( lattice, block.center, outer ),
                        [&]( const std::array<std::int64_t, 3>& index ) {
                            lattice.position( index, x );
                            double r2 = squared_distance( x, block.center, dim );
                            if ( r2 >= inner * inner && r2 < outer * outer )
                                f( x );
                        } );
    }
}

//! Whether the point `x` lies in the region occupied by the solid block `block`.
inline bool solid_block_covers( const SceneSpec& spec, const SolidBlockSpec& block,
                                const double* x )
{
    const int dim = spec.dim;
    const double thickness = block.layers * spec.particle_spacing;
    if ( block.shape == "container" )
    {
        bool in_interior = true;
        bool in_outer = true;
        for ( int d = 0; d < dim; ++d )
        {
            double top = block.box.max[d] + ( block.open_top && d == dim - 1 ? 0.0 : thickness );
            in_interior = in_interior && x[d] >= block.box.min[d] && x[d] <= block.box.max[d];
            in_outer = in_outer && x[d] >= block.box.min[d] - thickness && x[d] <= top;
        }
        return in_outer && !in_interior;
    }
    if ( block.shape == "box" )
    {
        bool inside = true;
        for ( int d = 0; d < dim; ++d )
            inside = inside && x[d] >= block.box.min[d] && x[d] <= block.box.max[d];
        return inside;
    }
    double r = std::sqrt( squared_distance( x, block.center, dim ) );
    return r >= block.radius && r <= block.radius + thickness;
}

} // namespace scene

//! Generates the initial particles of `spec` (a scene validated by `parse_scene`).
//! Throws `SceneError` if no fluid particle remains once solid blocks are placed.
inline ParticleSet generate_particles( const SceneSpec& spec )
{
    const int dim = spec.dim;
    ParticleSet set;
    set.dim = dim;
    set.particle_spacing = spec.particle_spacing;
    set.phase_counts.assign( spec.phases.size(), 0 );

    const scene::IndexRange domain = scene::domain_cells( spec );
    std::unordered_set<std::int64_t> placed;
    const bool dedupe = spec.fluid_blocks.size() > 1;
    for ( const FluidBlockSpec& block : spec.fluid_blocks )
    {
        scene::for_each_fluid_block_point(
            spec, block, [&]( const std::array<std::int64_t, 3>& index, const double* x ) {
                if ( dedupe )
                {
                    std::int64_t key =
                        index[0] + domain.hi[0] * ( index[1] + domain.hi[1] * index[2] );
                    if ( !placed.insert( key ).second )
                        return;
                }
                for ( const SolidBlockSpec& solid : spec.solid_blocks )
                {
                    if ( scene::solid_block_covers( spec, solid, x ) )
                    {
                        ++set.fluid_removed;
                        return;
                    }
                }
                for ( int d = 0; d < dim; ++d )
                {
                    set.fluid_positions.push_back( x[d] );
                    set.fluid_velocities.push_back( block.velocity[d] );
                }
                set.fluid_phase.push_back( block.phase );
                ++set.phase_counts[block.phase];
            } );
    }
    if ( set.fluid_count() == 0 && spec.emitters.empty() )
        throw SceneError( spec.source + ": field \"fluid_blocks\": no fluid particles (" +
                          std::to_string( set.fluid_removed ) +
                          " lattice points all lie under solid blocks)" );

    for ( const SolidBlockSpec& block : spec.solid_blocks )
    {
        scene::for_each_solid_block_point( spec, block, [&]( const double* x ) {
            for ( int d = 0; d < dim; ++d )
                set.solid_positions.push_back( x[d] );
            set.solid_phase.push_back( block.phase );
            ++set.phase_counts[block.phase];
        } );
    }
    return set;
}

} // namespace pfsph
