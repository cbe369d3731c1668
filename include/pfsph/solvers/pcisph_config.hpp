#pragma once
//! \file pcisph_config.hpp
//! Run-time parameters of the PCISPH solver and the phase table. Compile-time features
//! (kernel, interaction force, filter) are template parameters of PcisphSolver.

#include <pfsph/core/vec.hpp>
#include <pfsph/solvers/floating_body.hpp>
#include <pfsph/solvers/solid_motion.hpp>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace pfsph
{

//! Where the interaction force is evaluated inside a PCISPH step (paper Section 3.1).
enum class InteractionEvaluation
{
    per_iteration, //!< at the predicted positions in every correction iteration
    once_per_step  //!< once, at the positions of the start of the step
};

//! How solid particles get their volume V_b.
enum class SolidVolume
{
    akinci, //!< V_b = 1 / sum_k W_bk over solid neighbours (Akinci et al. 2012): for walls of
            //!< one particle layer, whose missing layers it compensates
    rest    //!< V_b = V0, the fluid's rest volume: for walls of several layers on the fluid's
            //!< lattice (>= h / dx layers), where Akinci's volume over-counts the top layer
};

//! Pressure of solid particles in the pressure force.
enum class BoundaryPressure
{
    akinci,      //!< Akinci et al. 2012: the boundary term carries p_i alone (no solid pressure)
    extrapolated //!< Adami et al. 2012: p_b = (sum_f p_f W_bf + g . sum_f rho_f (x_b - x_f) W_bf)
                 //!< / sum_f W_bf from the fluid around b, in every correction iteration, used in
                 //!< the symmetric term (p_i / theta_i^2 + p_b); the head term assumes
                 //!< walls that do not accelerate (a_b = 0; moving walls at constant velocity)
};

//! Velocity of solid particles in the viscous wall term (boundary_viscosity > 0).
enum class WallVelocity
{
    rigid,       //!< the wall's own velocity at the particle (zero for static walls): the fluid
                 //!< slips, by about dx (docs/SOLVER.md, circular Couette flow)
    extrapolated //!< Adami et al. 2012: u_b = 2 v_b - sum_f v_f W_bf / sum_f W_bf, the fluid's
                 //!< velocity mirrored about the wall's, so that the two average to v_b at the
                 //!< wall (one more pass over the fluid-solid pairs per step)
};

//! One phase: a fluid with a rest density, or a solid (boundary particles).
struct Phase
{
    std::string name;
    bool fluid = true;
    double rest_density = 1000.0; //!< kg/m^3; used for fluids
};

//! Default enlarged-radius factor k (paper Eq. 5): k = (N_large / N_small)^(1/Dim) with the
//! paper's neighbour counts N_small = 30, N_large = 80 kept in both dimensions, i.e. the same
//! ratio of neighbours inside k h to neighbours inside h: 1.387 in 3D, 1.633 in 2D.
template <int Dim>
inline double default_interaction_radius_factor()
{
    return std::pow( 80.0 / 30.0, 1.0 / Dim );
}

//! \tparam Dim spatial dimension \tparam Scalar float or double
template <int Dim, class Scalar>
struct PcisphConfig
{
    using vec_type = Vec<Dim, Scalar>;

    Scalar spacing = Scalar( 0.01 );         //!< dx: initial lattice spacing, m
    Scalar support_factor = Scalar( 2 );     //!< h = support_factor * dx (h: support radius)
    vec_type gravity = vec_type::zero();     //!< m/s^2
    Scalar viscosity = Scalar( 0 );          //!< kinematic viscosity nu (Morris et al. 1997), m^2/s
    Scalar boundary_viscosity = Scalar( 0 ); //!< nu against solids (0: free slip)
    SolidVolume solid_volume = SolidVolume::akinci;
    BoundaryPressure boundary_pressure = BoundaryPressure::akinci;
    WallVelocity wall_velocity = WallVelocity::rigid;
    //! false: pressure accelerations are divided by the lattice constant gamma; true: by a
    //! per-particle gamma_i = -(1/Dim) sum_j V_j x_ij . grad W_ij measured every step over
    //! fluid and solid neighbours (floored at gamma / 2), fluid pair terms multiplied by
    //! (1/gamma_i + 1/gamma_j) / 2 (antisymmetric)
    bool local_gradient_normalisation = false;
    //! true: grad W_ij at the step's start positions is stored for every pair within h (written
    //! by the non-pressure pass, read by every pressure pass of the step: 3-4x faster pressure
    //! passes on the 2-core CPU, docs/BENCHMARKS.md session 9) at Dim scalars of memory per
    //! pair (3D float dam break at 10^5 particles: 77 -> 153 MB); false: each pressure pass
    //! evaluates them again. Unset: on for host execution spaces, off for devices, where
    //! reading the stored gradients measured 1-4 % slower than evaluating them again (H100 and
    //! H200, docs/GPU.md sessions 11-12). Changes speed and memory, never results.
    std::optional<bool> cache_kernel_gradients;
    Scalar density_tolerance = Scalar( 0.01 ); //!< mean relative compression to stop at
    int min_iterations = 2;
    int max_iterations = 50;
    Scalar cfl = Scalar( 0.4 ); //!< dt <= cfl * dx / max|v|
    //! s of the pair-force bound dt <= s sqrt(dx / (n_H max c m)) (PcisphSolver::interaction_dt).
    //! 0.4 keeps drops stable and quiet (0.8 lets surface layers slide, 1.8 blows up); 0.2
    //! lengthens a 2D drop's mode-2 period by 3 % (docs/PAIRWISE_FORCE.md 6j).
    Scalar pair_force_safety = Scalar( 0.4 );
    Scalar dt_max = Scalar( 1e-3 );
    Scalar dt_min = Scalar( 1e-7 );
    Scalar interaction_radius_factor = Scalar( default_interaction_radius_factor<Dim>() ); //!< k
    InteractionEvaluation evaluation = InteractionEvaluation::per_iteration;
    Scalar filter_eta = Scalar( 0.2 );     //!< eta of Eq. (11)
    Scalar filter_s_min = Scalar( 0.5 );   //!< s_min of Eq. (9), relative to the largest eigenvalue
    vec_type domain_lo = vec_type::zero(); //!< fluid leaving [domain_lo, domain_hi] is removed
    vec_type domain_hi = vec_type::zero();
    //! Neighbour-grid cells per search radius (1: cells of k h, 27 cells in 3D; 2: cells of
    //! k h / 2, 125 cells but 42% fewer candidate pairs; 3). Changes speed, never results.
    int grid_reach = 2;
    //! D of the particle shifting after every step (models/particle_shifting.hpp, Lind et al.
    //! 2012): delta r = -D h^2 grad C, tangential at a free surface, capped at 0.1 dx; 0: off
    //! (no pass, no memory)
    Scalar particle_shifting = Scalar( 0 );
    //! With shifting: carry the velocity to the shifted position (v += grad v . delta r)
    bool shifting_velocity_correction = false;
    //! gamma of Akinci et al. 2013's curvature force, m/s^2 (models/surface_area_minimisation.hpp:
    //! a_i = -gamma sum_j K_ij (n_i - n_j) over fluid neighbours of i's phase within h, once per
    //! step; the paper's Fig. 1 (e), akinci_gamma() gives Akinci's value for a cohesion c_aa);
    //! 0: off (no pass, no memory)
    Scalar surface_area_minimisation = Scalar( 0 );
    //! Prescribed motions of solid phases (solid_motion.hpp), at most one per phase; empty: all
    //! solids static (sorted once, no per-step cost). A moving phase is moved, re-sorted and,
    //! with SolidVolume::akinci, given new volumes every step.
    std::vector<SolidMotion<Dim, Scalar>> solid_motions;
    //! Solid phases that the fluid moves (floating_body.hpp), at most one per phase and none
    //! with a prescribed motion; empty: no per-step cost. Each is moved and re-sorted as a
    //! prescribed motion is, plus one pass over the fluid's solid rows per body and step that
    //! sums the fluid's loads on it.
    std::vector<FloatingBody> floating_bodies;

    Scalar support() const { return support_factor * spacing; }

    //! Throws std::invalid_argument naming the first invalid parameter.
    void validate() const
    {
        auto fail = []( const std::string& what ) {
            throw std::invalid_argument( "pfsph::PcisphConfig: " + what );
        };
        auto positive = []( Scalar v ) { return std::isfinite( double( v ) ) && v > Scalar( 0 ); };
        if ( !positive( spacing ) )
            fail( "spacing must be a positive number" );
        if ( !positive( support_factor ) || !( support_factor > Scalar( 1 ) ) )
            fail( "support_factor must be > 1 (h = support_factor * spacing)" );
        if ( !( viscosity >= Scalar( 0 ) ) || !( boundary_viscosity >= Scalar( 0 ) ) )
            fail( "viscosity must be >= 0" );
        if ( !positive( density_tolerance ) || !( density_tolerance < Scalar( 1 ) ) )
            fail( "density_tolerance must be in (0, 1)" );
        if ( min_iterations < 1 || max_iterations < min_iterations )
            fail( "need 1 <= min_iterations <= max_iterations" );
        if ( !positive( cfl ) || cfl > Scalar( 1 ) )
            fail( "cfl must be in (0, 1]" );
        if ( !positive( pair_force_safety ) || pair_force_safety > Scalar( 1 ) )
            fail( "pair_force_safety must be in (0, 1]" );
        if ( !positive( dt_min ) || !positive( dt_max ) || dt_max < dt_min )
            fail( "need 0 < dt_min <= dt_max" );
        if ( !std::isfinite( double( interaction_radius_factor ) ) ||
             !( interaction_radius_factor > Scalar( 1 ) ) )
            fail( "interaction_radius_factor k must be > 1" );
        if ( !( filter_eta >= Scalar( 0 ) && filter_eta <= Scalar( 1 ) ) )
            fail( "filter_eta must be in [0, 1]" );
        if ( !( filter_s_min > Scalar( 0 ) && filter_s_min <= Scalar( 1 ) ) )
            fail( "filter_s_min must be in (0, 1]" );
        if ( !std::isfinite( double( particle_shifting ) ) ||
             !( particle_shifting >= Scalar( 0 ) && particle_shifting <= Scalar( 1 ) ) )
            fail( "particle_shifting must be in [0, 1]" );
        if ( !std::isfinite( double( surface_area_minimisation ) ) ||
             !( surface_area_minimisation >= Scalar( 0 ) ) )
            fail( "surface_area_minimisation (gamma) must be a number >= 0" );
        if ( grid_reach < 1 || grid_reach > 3 )
            fail( "grid_reach must be 1, 2 or 3" );
        for ( std::size_t m = 0; m < solid_motions.size(); ++m )
        {
            solid_motions[m].validate();
            for ( std::size_t k = 0; k < m; ++k )
                if ( solid_motions[k].phase == solid_motions[m].phase )
                    fail( "two solid_motions for phase " +
                          std::to_string( solid_motions[m].phase ) );
        }
        for ( std::size_t m = 0; m < floating_bodies.size(); ++m )
        {
            floating_bodies[m].validate();
            const int phase = floating_bodies[m].phase;
            for ( std::size_t k = 0; k < m; ++k )
                if ( floating_bodies[k].phase == phase )
                    fail( "two floating_bodies for phase " + std::to_string( phase ) );
            const auto& body = floating_bodies[m];
            if ( Dim == 2 && ( body.velocity[2] != 0 || body.angular_velocity[0] != 0 ||
                               body.angular_velocity[1] != 0 ) )
                fail( "floating body of phase " + std::to_string( phase ) +
                      ": in 2D velocity has no z and angular_velocity only z" );
            for ( const auto& motion : solid_motions )
                if ( motion.phase == phase )
                    fail( "phase " + std::to_string( phase ) +
                          " has a solid_motion and is a floating body: choose one" );
        }
        for ( int d = 0; d < Dim; ++d )
        {
            if ( !std::isfinite( double( gravity[d] ) ) )
                fail( "gravity must be finite" );
            if ( !std::isfinite( double( domain_lo[d] ) ) ||
                 !std::isfinite( double( domain_hi[d] ) ) || !( domain_hi[d] > domain_lo[d] ) )
                fail( "domain_hi must exceed domain_lo on every axis" );
        }
    }
};

//! What one step did.
struct StepReport
{
    enum class Status
    {
        ok,
        blown_up //!< non-finite state or a speed that not even dt_min can resolve
    };
    Status status = Status::ok;
    std::string reason;                //!< why the step blew up (empty when ok)
    double dt = 0;                     //!< time step taken
    bool dt_limited = false;           //!< the requested dt was reduced to the stability limit
    int iterations = 0;                //!< PCISPH correction iterations
    double density_error = 0;          //!< mean relative compression after the last iteration
    bool converged = false;            //!< density_error <= tolerance within max_iterations
    bool displacement_limited = false; //!< the correction stopped at its displacement limit
    int removed = 0;                   //!< fluid particles that left the domain this step
    double max_speed = 0;              //!< after the step
    double max_acceleration = 0;       //!< of the step
};

} // namespace pfsph
