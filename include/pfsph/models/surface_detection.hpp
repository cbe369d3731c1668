#pragma once
//! \file surface_detection.hpp
//! Surface particles, layer by layer (paper Section 4.2, Fig. 9), by the method of Barecasco,
//! Terissa and Naa (2013): every particle is a sphere; a particle whose sphere is not covered
//! by its neighbours' lies at the surface. The test is the sum of the unit vectors from the
//! neighbours to the particle: it cancels for a covered particle and points out of the fluid
//! at the surface. pfsph uses its length relative to the neighbour count,
//!   q_i = | sum_j x_ij / |x_ij| | / N_i      (neighbours within h, the SPH support),
//! and calls i a surface particle when q_i >= beta (or N_i = 0). For a half-space continuum q
//! is 2/pi (2D) and 1/2 (3D) at the surface and 0 inside; the default beta is 0.4 times that,
//! 0.25 (2D) and 0.2 (3D). Measured on lattices (h = 2 dx): the outermost layer of a square
//! (cube) gives q >= 0.48 (0.36) and every deeper layer 0 exactly; with a random jitter of
//! 0.1 dx per axis the outermost layer stays >= 0.32 (0.26) and the interior <= 0.17 (0.09).
//! Within h = 2 dx of a flat surface the second layer is covered, so one threshold separates
//! the layers (within the enlarged radius k h it would not: the second layer reaches 0.25-0.43).
//!
//! Layers (Fig. 9) by peeling: pass 1 marks the surface of all particles (layer 1); pass k
//! repeats the test over the particles not yet marked, ignoring the marked ones as
//! neighbours, and marks the new surface with k. Layer 0 = interior (or deeper than the
//! passes requested). Each pass reads the previous passes' labels only, so the result does
//! not depend on the order in which threads run.
//!
//! Options: `same_phase` counts only neighbours of the particle's own phase as covering (the
//! surface of a bubble against the liquid around it, Section 4.2); solid particles cover
//! fluid ones unless `solids_cover` is false (a fluid resting on a wall is not free surface
//! there). Runs on the solver's neighbour rows (neighbours within h at their last build),
//! device-clean: one parallel_for per layer.
//! \see A. Barecasco, H. Terissa, C. F. Naa, "Simple free-surface detection in two and
//!      three-dimensional SPH solver", International Symposium on Computational Science
//!      (2013); Yang et al. 2017 Section 4.2 (their reference [45]).

#include <pfsph/core/compat.hpp>
#include <pfsph/core/vec.hpp>
#include <pfsph/neighbours/neighbour_list.hpp>

#include <stdexcept>
#include <string>

namespace pfsph
{

//! Parameters of the surface detection. \tparam Scalar float or double
template <class Scalar>
struct SurfaceDetectionConfig
{
    int layers = 1;                 //!< surface layers to label (1 = outermost only), >= 1
    Scalar threshold = Scalar( 0 ); //!< beta; 0 selects the default 0.25 (2D) / 0.2 (3D)
    bool same_phase = false;        //!< only neighbours of the own phase cover a particle
    bool solids_cover = true;       //!< solid neighbours cover fluid particles

    //! The threshold in use for dimension `dim`.
    Scalar beta( int dim ) const
    {
        if ( threshold > Scalar( 0 ) )
            return threshold;
        return dim == 2 ? Scalar( 0.25 ) : Scalar( 0.2 );
    }
    void validate() const
    {
        if ( layers < 1 )
            throw std::invalid_argument(
                "pfsph::SurfaceDetectionConfig: layers must be >= 1, got " +
                std::to_string( layers ) );
        if ( !( threshold >= Scalar( 0 ) && threshold < Scalar( 1 ) ) )
            throw std::invalid_argument(
                "pfsph::SurfaceDetectionConfig: threshold must lie in [0, 1) (0: default), got " +
                std::to_string( double( threshold ) ) );
    }
};

//! Labels the surface layers of particles `x(0 .. n-1)` (phases `phase`) into `layer`
//! (1 = outermost, 2 = next, ..., 0 = interior). `fluid_rows` are their neighbour rows among
//! themselves, `solid_rows` against the solid positions `xb` (pass empty rows and an empty View
//! for no solids). `scratch` must hold n ints (it is used between passes).
//! \tparam Dim spatial dimension
template <int Dim, class ExecutionSpace, class Positions, class Phases, class SolidPositions,
          class Labels, class Scalar>
void detect_surface_layers( const ExecutionSpace& space, const Positions& x, const Phases& phase,
                            const int n, const NeighbourRows<ExecutionSpace>& fluid_rows,
                            const SolidPositions& xb,
                            const NeighbourRows<ExecutionSpace>& solid_rows, const Labels& layer,
                            const Labels& scratch, const SurfaceDetectionConfig<Scalar>& config )
{
    using vec_type = Vec<Dim, Scalar>;
    config.validate();
    if ( static_cast<int>( layer.extent( 0 ) ) < n || static_cast<int>( scratch.extent( 0 ) ) < n )
        throw std::invalid_argument( "pfsph::detect_surface_layers: the label Views hold " +
                                     std::to_string( layer.extent( 0 ) ) + " and " +
                                     std::to_string( scratch.extent( 0 ) ) + " entries for " +
                                     std::to_string( n ) + " particles" );
    if ( n > 0 && static_cast<int>( fluid_rows.near.extent( 0 ) ) < n )
        throw std::invalid_argument( "pfsph::detect_surface_layers: neighbour rows for " +
                                     std::to_string( fluid_rows.near.extent( 0 ) ) +
                                     " particles, need " + std::to_string( n ) );
    ScopedRegion region( "pfsph::detect_surface_layers" );
    const Scalar beta = config.beta( Dim );
    const bool same_phase = config.same_phase;
    const bool use_solids = config.solids_cover && solid_rows.near.extent( 0 ) > 0;
    const auto frows = fluid_rows;
    const auto srows = solid_rows;
    Kokkos::deep_copy( space, Kokkos::subview( layer, Kokkos::make_pair( 0, n ) ), 0 );
    for ( int pass = 1; pass <= config.layers; ++pass )
    {
        const Labels before = pass % 2 == 1 ? layer : scratch; // labels of passes < pass
        const Labels after = pass % 2 == 1 ? scratch : layer;  // written by this pass
        Kokkos::parallel_for(
            "pfsph::detect_surface_layers", Kokkos::RangePolicy<ExecutionSpace>( space, 0, n ),
            KOKKOS_LAMBDA( const int i ) PFSPH_INLINE_CALLS {
                const int mine = before( i );
                if ( mine != 0 )
                {
                    after( i ) = mine;
                    return;
                }
                const vec_type xi = x( i );
                const int pi_ = phase( i );
                vec_type sum = vec_type::zero();
                int count = 0;
                frows.for_near( i, [&]( const int j ) {
                    if ( before( j ) != 0 || ( same_phase && phase( j ) != pi_ ) )
                        return;
                    const vec_type d = xi - x( j );
                    const Scalar r = norm( d );
                    if ( r > Scalar( 0 ) )
                    {
                        sum += d * ( Scalar( 1 ) / r );
                        ++count;
                    }
                } );
                if ( use_solids )
                    srows.for_near( i, [&]( const int b ) {
                        const vec_type d = xi - xb( b );
                        const Scalar r = norm( d );
                        if ( r > Scalar( 0 ) )
                        {
                            sum += d * ( Scalar( 1 ) / r );
                            ++count;
                        }
                    } );
                const bool surface =
                    count == 0 || norm( sum ) >= beta * static_cast<Scalar>( count );
                after( i ) = surface ? pass : 0;
            } );
    }
    if ( config.layers % 2 == 1 ) // the last pass wrote scratch
        Kokkos::deep_copy( space, Kokkos::subview( layer, Kokkos::make_pair( 0, n ) ),
                           Kokkos::subview( scratch, Kokkos::make_pair( 0, n ) ) );
}

//! The surface layers of a PcisphSolver's fluid at its current positions, on the rows of its
//! last neighbour build (call after step()). `layer` and `scratch` need fluid().count ints.
template <class Solver, class Labels>
void detect_surface_layers( const Solver& solver, const Labels& layer, const Labels& scratch,
                            const SurfaceDetectionConfig<typename Solver::scalar_type>& config )
{
    detect_surface_layers<Solver::dim>( solver.space(), solver.fluid().x, solver.fluid().phase,
                                        solver.fluid().count, solver.fluid_rows(), solver.solid().x,
                                        solver.solid_rows(), layer, scratch, config );
}

} // namespace pfsph
