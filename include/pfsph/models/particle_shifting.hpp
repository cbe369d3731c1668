#pragma once
//! \file particle_shifting.hpp
//! Fickian particle shifting (Lind et al. 2012, after Xu et al. 2009): after the position
//! update every fluid particle moves by
//!   delta r_i = -D h^2 grad C_i,   C_i = V0 W(0) + sum_j V_j W(x_i - x_j),
//! grad C_i = sum_j V_j grad W(x_i - x_j) (fluid and solid neighbours within h), towards lower
//! concentration, so the packing rearranges towards uniform spacing without a force. D is
//! dimensionless (per step; h is the support radius). At a free surface (the particle's
//! Barecasco test of surface_detection.hpp: |sum_j x_ij / r_ij| >= beta N_i over its
//! neighbours within h, solids covering) and in the layers below it that the same test over
//! the neighbours within the interaction radius H finds (the surface band; H = h without an
//! interaction force), the normal component along n = sum_j W_H(r_ij) x_ij / r_ij is removed
//! (weighted by W_H, which vanishes at H, so that a neighbour at r = H that rounding puts in
//! or out of the row does not tilt the normal), so surface particles slide along the surface
//! and the surface does not move outwards. A shift is capped at `max_shift` (0.1 dx in the
//! solver). Optionally the velocity is carried to the new position by a first-order Taylor
//! expansion, v_i += (grad v)_i delta r_i, grad v_i = sum_j V_j (v_j - v_i) (x) grad W_ij (fluid
//! only).
//!
//! Number and mass are conserved trivially; without the velocity correction so is the
//! momentum (positions move, velocities do not). On a lattice with a flat free surface at rest
//! grad C vanishes below the outermost layer (h = 2 dx) and is normal in it, so nothing moves.
//! Runs on the solver's neighbour rows (pairs within h at the last build): one parallel_for
//! that writes the shifted state to `x_out`, `v_out`, and one that copies it back.
//! \see S. J. Lind, R. Xu, P. K. Stansby, B. D. Rogers, "Incompressible smoothed particle
//!      hydrodynamics for free-surface flows: a generalised diffusion-based algorithm for
//!      stability and validations for impulsive flows and propagating waves", J. Comput. Phys.
//!      231 (2012) 1499-1523
//! \see R. Xu, P. Stansby, D. Laurence, "Accuracy and stability in incompressible SPH (ISPH)
//!      based on the projection method and a new approach", J. Comput. Phys. 228 (2009)

#include <pfsph/core/compat.hpp>
#include <pfsph/core/vec.hpp>
#include <pfsph/neighbours/neighbour_list.hpp>

namespace pfsph
{

//! Parameters of one shifting pass. \tparam Scalar float or double
template <class Scalar>
struct ParticleShifting
{
    Scalar coefficient = Scalar( 0 );       //!< D (dimensionless, per step)
    Scalar max_shift = Scalar( 0 );         //!< cap on |delta r|, m
    Scalar surface_threshold = Scalar( 0 ); //!< beta of the Barecasco test
    bool velocity_correction = false;       //!< v += grad v . delta r
};

//! Shifts fluid particles `x(0 .. n-1)` (velocities `v`) as the file comment says, using the
//! neighbour rows `fluid_rows` / `solid_rows` (solid positions `xb`, volumes `vb`; near part
//! within h, far part within H), kernels `w` (support h) and `w_large` (support H, for the
//! surface band and its normal) and fluid volume `v0`. `x_out`, `v_out` are scratch of >= n
//! entries.
//! \tparam Dim spatial dimension
template <int Dim, class ExecutionSpace, class Kernel, class Scalar, class Vectors,
          class SolidPositions, class SolidVolumes>
void shift_particles( const ExecutionSpace& space, const Vectors& x, const Vectors& v, const int n,
                      const NeighbourRows<ExecutionSpace>& fluid_rows, const SolidPositions& xb,
                      const SolidVolumes& vb, const NeighbourRows<ExecutionSpace>& solid_rows,
                      const Kernel& w, const Kernel& w_large, const Scalar v0, const Scalar h,
                      const ParticleShifting<Scalar>& shifting, const Vectors& x_out,
                      const Vectors& v_out )
{
    using vec_type = Vec<Dim, Scalar>;
    using mat_type = Mat<Dim, Scalar>;
    ScopedRegion region( "pfsph::shift_particles" );
    const Scalar scale = shifting.coefficient * h * h;
    const Scalar cap = shifting.max_shift;
    const Scalar beta = shifting.surface_threshold;
    const bool correct_v = shifting.velocity_correction;
    const auto frows = fluid_rows;
    const auto srows = solid_rows;
    Kokkos::parallel_for(
        "pfsph::shift_particles", Kokkos::RangePolicy<ExecutionSpace>( space, 0, n ),
        KOKKOS_LAMBDA( const int i ) PFSPH_INLINE_CALLS {
            const vec_type xi = x( i );
            const vec_type vi = v( i );
            vec_type grad_c = vec_type::zero();
            vec_type outward = vec_type::zero(); // sum_j x_ij / r_ij (Barecasco)
            mat_type grad_v = mat_type::zero();
            int count = 0;
            frows.for_near( i, [&]( const int j ) {
                const vec_type d = xi - x( j );
                const Scalar r = norm( d );
                if ( !( r > Scalar( 0 ) ) )
                    return;
                const vec_type g = w.gradient( d, r );
                grad_c += g * v0;
                outward += d * ( Scalar( 1 ) / r );
                ++count;
                if ( correct_v )
                    grad_v.add_outer( v( j ) - vi, g, v0 );
            } );
            srows.for_near( i, [&]( const int b ) {
                const vec_type d = xi - xb( b );
                const Scalar r = norm( d );
                if ( !( r > Scalar( 0 ) ) )
                    return;
                grad_c += w.gradient( d, r ) * vb( b );
                outward += d * ( Scalar( 1 ) / r );
                ++count;
            } );
            // the surface band: the outermost layer (the test over the neighbours within h)
            // and the layers below it that the same test over the neighbours within the
            // interaction radius H >= h finds; its normal from W_H-weighted unit vectors
            vec_type outward_large = vec_type::zero(), normal = vec_type::zero();
            int count_large = 0;
            auto add_large = [&]( const vec_type& d ) {
                const Scalar r = norm( d );
                if ( !( r > Scalar( 0 ) ) )
                    return;
                outward_large += d * ( Scalar( 1 ) / r );
                normal += d * ( w_large.value( r ) / r );
                ++count_large;
            };
            frows.for_all( i, [&]( const int j ) { add_large( xi - x( j ) ); } );
            srows.for_all( i, [&]( const int b ) { add_large( xi - xb( b ) ); } );
            vec_type shift = grad_c * ( -scale );
            const bool surface = norm( outward ) >= beta * static_cast<Scalar>( count ) ||
                                 norm( outward_large ) >= beta * static_cast<Scalar>( count_large );
            const Scalar n_len = norm( normal );
            if ( count == 0 )
                shift = vec_type::zero();
            else if ( surface )
            {
                if ( n_len > Scalar( 0 ) )
                {
                    const vec_type nrm = normal * ( Scalar( 1 ) / n_len );
                    shift -= nrm * dot( shift, nrm );
                }
                else
                    shift = vec_type::zero();
            }
            const Scalar len = norm( shift );
            if ( len > cap )
                shift *= cap / len;
            x_out( i ) = xi + shift;
            v_out( i ) = correct_v ? vi + grad_v * shift : vi;
        } );
    Kokkos::parallel_for(
        "pfsph::shift_particles::copy", Kokkos::RangePolicy<ExecutionSpace>( space, 0, n ),
        KOKKOS_LAMBDA( const int i ) PFSPH_INLINE_CALLS {
            x( i ) = x_out( i );
            v( i ) = v_out( i );
        } );
}

} // namespace pfsph
