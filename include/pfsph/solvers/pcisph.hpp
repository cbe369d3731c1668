#pragma once
//! \file pcisph.hpp
//! PCISPH (Solenthaler and Pajarola 2009) with the pairwise interaction force of Yang et al.
//! 2017 inside the correction loop, Akinci et al. 2012 boundary particles, Morris viscosity,
//! the multiphase number density of Eq. (23) and CFL time-step control.
//!
//! Densities are kept as ratios theta_i = rho_i / rho0_i with rho_i = m_i sum_j W_ij (Eq. 23;
//! identical to sum_j m_j W_ij for one fluid), so all phases share one rest value and one
//! PCISPH stiffness. Every particle has the rest volume V0 = 1 / sum_lattice W (its mass is
//! rho0_phase V0), which makes the initial lattice exactly at rest density.
//! \see B. Solenthaler, R. Pajarola, "Predictive-corrective incompressible SPH", ACM TOG 28 (2009)
//! \see B. Solenthaler, R. Pajarola, "Density contrast SPH interfaces", SCA 2008
//! \see J. P. Morris, P. J. Fox, Y. Zhu, J. Comput. Phys. 136 (1997) (viscosity)

#include <pfsph/kernels/cubic_spline.hpp>
#include <pfsph/models/anisotropic_filter.hpp>
#include <pfsph/models/coefficients.hpp>
#include <pfsph/models/interaction_force.hpp>
#include <pfsph/models/particle_shifting.hpp>
#include <pfsph/models/surface_area_minimisation.hpp>
#include <pfsph/neighbours/neighbour_list.hpp>
#include <pfsph/particles/particles.hpp>
#include <pfsph/solvers/pcisph_config.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace pfsph
{

namespace detail
{
//! parallel_reduce functor over indices b: `per(b, v)` fills the Width values v of index b and
//! returns its group (a floating body), sums[Width (k - first) + q] += v[q] for the groups
//! first .. first + value_count / Width - 1; other groups and negative ones add nothing. A
//! reduction, not atomic adds: its order is fixed (static partition on host threads, a fixed
//! tree on GPUs), so the sums are the same in every run.
template <int Width, class PerIndex>
struct GroupedSums
{
    using value_type = double[];
    int value_count; //!< Width times the number of groups summed
    int first;       //!< the first group summed
    PerIndex per;

    KOKKOS_INLINE_FUNCTION void operator()( const int b, value_type sums ) const
    {
        double v[Width];
        const int k = per( b, v ) - first;
        if ( k < 0 || Width * k >= value_count )
            return;
        for ( int q = 0; q < Width; ++q )
            sums[Width * k + q] += v[q];
    }
    KOKKOS_INLINE_FUNCTION void init( value_type sums ) const
    {
        for ( int q = 0; q < value_count; ++q )
            sums[q] = 0.0;
    }
    KOKKOS_INLINE_FUNCTION void join( PFSPH_JOIN_VOLATILE value_type dst,
                                      const PFSPH_JOIN_VOLATILE value_type src ) const
    {
        for ( int q = 0; q < value_count; ++q )
            dst[q] += src[q];
    }
};
} // namespace detail

//! Accumulated wall time of each stage (seconds), filled when timing is enabled.
struct StageTimes
{
    double neighbours = 0;   //!< cell sort, reorder, neighbour rows
    double non_pressure = 0; //!< viscosity, gravity, interaction force, filter tensor
    double predict = 0;      //!< the first predicted positions of a step
    double density = 0;      //!< predicted density, pressure update (+ per-iteration force)
    double pressure = 0;     //!< pressure acceleration and the next iteration's prediction
    double integrate = 0;    //!< time integration, motion measures, particle shifting
    long long steps = 0;
    long long iterations = 0;
    double total() const
    {
        return neighbours + non_pressure + predict + density + pressure + integrate;
    }
};

//! \tparam Dim spatial dimension (2 or 3)
//! \tparam Scalar float (real time) or double (validation)
//! \tparam ExecutionSpace Kokkos execution space (OpenMP, Serial, Cuda, ...)
//! \tparam Kernel smoothing kernel template (CubicSpline, WendlandC2), support radius h
//! \tparam Force interaction force shape (NoForce, CosineForce, AkinciForce)
//! \tparam Filter NoFilter or AnisotropicFilter (Eqs. 7-12)
template <int Dim, class Scalar = double, class ExecutionSpace = Kokkos::DefaultExecutionSpace,
          template <int, class> class Kernel = CubicSpline, class Force = NoForce,
          class Filter = NoFilter>
class PcisphSolver
{
    static_assert( Dim == 2 || Dim == 3, "pfsph supports Dim == 2 or 3" );
    static_assert( !Filter::enabled || Force::enabled,
                   "the anisotropic filter acts on the interaction force: enable a Force" );

  public:
    static constexpr int dim = Dim;
    using scalar_type = Scalar;
    using execution_space = ExecutionSpace;
    using memory_space = typename execution_space::memory_space;
    using kernel_type = Kernel<Dim, Scalar>;
    using force_type = Force;
    using filter_type = Filter;
    using vec_type = Vec<Dim, Scalar>;
    using mat_type = Mat<Dim, Scalar>;
    using config_type = PcisphConfig<Dim, Scalar>;
    using fluid_type = FluidParticles<Dim, Scalar, memory_space>;
    using solid_type = SolidParticles<Dim, Scalar, memory_space>;
    using rows_type = NeighbourRows<execution_space>;
    using vector_view = typename fluid_type::vector_view;
    using scalar_view = typename fluid_type::scalar_view;
    using loop_view = Kokkos::View<Scalar* [2], Kokkos::LayoutRight, memory_space>;
    using index_view = typename fluid_type::index_view;
    using matrix_view = Kokkos::View<mat_type*, Kokkos::LayoutRight, memory_space>;
    using table_view = Kokkos::View<Scalar**, Kokkos::LayoutRight, memory_space>;
    //! Per solid particle, a value for each of its contact surfaces (measure_contact_loads).
    using surface_scalars = Kokkos::View<Scalar* [Dim], Kokkos::LayoutRight, memory_space>;
    using surface_vectors = Kokkos::View<vec_type* [Dim], Kokkos::LayoutRight, memory_space>;
    //! Per solid particle, the fluid's force on it, in double (measure_body_loads).
    using load_view = Kokkos::View<double* [Dim], Kokkos::LayoutRight, memory_space>;
    using motion_type = SolidMotion<Dim, Scalar>;
    using pose_type = RigidPose<Dim, Scalar>;
    using pose_view = Kokkos::View<pose_type*, Kokkos::LayoutRight, memory_space>;
    //! A value per near neighbour, beside the rows and in their layout.
    using gradient_table =
        Kokkos::View<vec_type**, typename execution_space::array_layout, memory_space>;
    static constexpr bool large_radius_needed = Force::enabled || Filter::enabled;

    //! Everything a kernel reads, as one value copied into each dispatch.
    struct Context
    {
        kernel_type w;       //!< support h
        kernel_type w_large; //!< support k h (covariance weights)
        Scalar h;
        Scalar H;  //!< k h
        Scalar v0; //!< rest volume of a particle
        vec_type gravity;
        Scalar viscosity;
        Scalar boundary_viscosity;
        vector_view x, v, a_pressure, x_pred, a_other, a_int;
        scalar_view p, density;
        scalar_view diagonal; //!< D_i = -d theta_i / d p_i of the correction (per particle)
        index_view phase;
        matrix_view filter;
        vector_view xb;
        scalar_view vb;
        index_view phase_b;
        rows_type fluid_rows, solid_rows;
        //! grad W_ij at the start positions for each near neighbour (slot k of row i), written
        //! by compute_non_pressure() and read by every pressure pass of the step
        //! (cache_kernel_gradients; empty otherwise).
        bool cache_gradients = false;
        gradient_table fluid_grad, solid_grad;
        scalar_view rest_density;
        //! Extrapolated solid pressure (BoundaryPressure::extrapolated; empty otherwise):
        //! p_b = pb_sum * pb_weight + pb_head, see solid_pressure(). pb_weight and pb_head are
        //! gathered as sum_f W_bf and g . sum_f rho_f (x_b - x_f) W_bf once per step and then
        //! normalised (1 / sum_f W_bf and the head / sum_f W_bf), so an iteration costs a load
        //! and a multiply-add per fluid-solid pair.
        bool extrapolate;
        scalar_view pb_sum, pb_weight, pb_head;
        scalar_view inv_gamma_i;   //!< 1 / gamma_i (local_gradient_normalisation; empty otherwise)
        table_view fluid_coupling; //!< c_ab rho0_b V0: c_ij m_j of a fluid neighbour
        table_view solid_coupling; //!< c_aw rho0_a: times V_b gives c_ib m_b of a solid one
        vector_view normal;        //!< Akinci's n_i (surface_area_minimisation; empty otherwise)
        //! Velocity of each solid particle in the viscous wall term, read when `solid_velocities`:
        //! the wall's own (PcisphConfig::solid_motions; zero for static phases) or, with
        //! WallVelocity::extrapolated, the fluid's mirrored about it.
        bool solid_velocities = false;
        vector_view solid_velocity;
        //! The fluid's cell grid and bins (sorted at the step's start): for_fluid_around().
        GridGeometry<Dim, Scalar> grid;
        index_view fluid_offsets;

        //! f(i, d, r2) for every fluid particle i with r2 = |d|^2 < r2_limit, d = x_i - xq, in
        //! the fluid's cell order (the same in every run): a solid particle's sum over the
        //! fluid around it, the pairs of the rows (the same squared distances, x_i - x_b).
        template <class F>
        KOKKOS_INLINE_FUNCTION void for_fluid_around( const vec_type& xq, const Scalar r2_limit,
                                                      F&& f ) const
        {
            grid.for_each_row( xq, fluid_offsets, [&]( const int begin, const int end ) {
                for ( int i = begin; i < end; ++i )
                {
                    const vec_type d = x( i ) - xq;
                    const Scalar r2 = squared_norm( d );
                    if ( r2 < r2_limit )
                        f( i, d, r2 );
                }
            } );
        }

        //! for_fluid_around(x_b, h^2, f): the fluid within h of solid particle b.
        template <class F>
        KOKKOS_INLINE_FUNCTION void for_fluid_near( const int b, F&& f ) const
        {
            for_fluid_around( xb( b ), h * h, f );
        }

        //! Total acceleration of fluid particle i in the current iteration.
        KOKKOS_INLINE_FUNCTION vec_type acceleration( const int i ) const
        {
            return a_other( i ) + a_pressure( i ) + a_int( i );
        }

        //! Interaction acceleration of fluid particle i at position xi, neighbours read from
        //! `pos` (x or x_pred): sum_j c_ij m_j f(r) x_ij / r, plus solid neighbours.
        template <class Positions>
        KOKKOS_INLINE_FUNCTION vec_type interaction( const int i, const vec_type& xi,
                                                     const Positions& pos ) const
        {
            Scalar unused = Scalar( 0 );
            return interaction_pass<false>( i, xi, pos, unused );
        }

        //! The acceleration cm f(r) d / r of one pair (d = x_i - x_j, r = |d| > 0, cm = c_ij m_j).
        KOKKOS_INLINE_FUNCTION vec_type pair_acceleration( const vec_type& d, const Scalar r,
                                                           const Scalar cm ) const
        {
            return d * ( cm * Force::shape( r, H ) / r );
        }

        //! The boundary part of fluid particle i's pressure acceleration from its k-th solid
        //! neighbour b, before wall_pressure_scale(): V_b grad W_ib (Akinci et al. 2012) or, with
        //! BoundaryPressure::extrapolated, V_b (p_i / theta_i^2 + p_b) grad W_ib
        //! (pi_ = p_i / theta_i^2).
        KOKKOS_INLINE_FUNCTION vec_type wall_pressure_term( const int i, const int k, const int b,
                                                            const vec_type& xi,
                                                            const Scalar pi_ ) const
        {
            return wall_pressure_term( start_gradient( solid_grad, xb, i, k, b, xi ), b, pi_ );
        }

        //! The same from the pair's gradient g = grad W_ib.
        KOKKOS_INLINE_FUNCTION vec_type wall_pressure_term( const vec_type& g, const int b,
                                                            const Scalar pi_ ) const
        {
            return extrapolate ? g * ( vb( b ) * ( pi_ + solid_pressure( b ) ) ) : g * vb( b );
        }

        //! The factor of the summed wall_pressure_term()s: -(p_i / theta_i^2) / (gamma_i rho0_i),
        //! or -1 / (gamma_i rho0_i) when the terms carry the pressures.
        KOKKOS_INLINE_FUNCTION Scalar wall_pressure_scale( const Scalar pi_, const Scalar inv_gi,
                                                           const Scalar rho0 ) const
        {
            return ( extrapolate ? Scalar( 1 ) : pi_ ) * ( -inv_gi / rho0 );
        }

        //! The viscous wall term of fluid particle i (velocity vi) from solid neighbour b
        //! (d = x_i - x_b, r = |d|, g = grad W_ib, visc_b = 2 (Dim + 2) nu_b, eps = 0.01 h^2).
        KOKKOS_INLINE_FUNCTION vec_type viscous_wall_term( const vec_type& g, const vec_type& d,
                                                           const Scalar r, const vec_type& vi,
                                                           const int b, const Scalar visc_b,
                                                           const Scalar eps ) const
        {
            const vec_type vib = solid_velocities ? vi - solid_velocity( b ) : vi;
            return g * ( visc_b * vb( b ) * dot( vib, d ) / ( r * r + eps ) );
        }

        //! grad W_ij at the start positions of i (at xi) and its k-th near neighbour j, read
        //! from `stored` (fluid_grad or solid_grad) or evaluated from `pos` (x or xb).
        template <class Positions>
        KOKKOS_INLINE_FUNCTION vec_type start_gradient( const gradient_table& stored,
                                                        const Positions& pos, const int i,
                                                        const int k, const int j,
                                                        const vec_type& xi ) const
        {
            if ( cache_gradients )
                return stored( i, k );
            const vec_type d = xi - pos( j );
            return w.gradient( d, norm( d ) );
        }

        //! f(d, r, cm, volume) for every fluid and solid neighbour of i within k h, neighbours
        //! read from `pos` (x or x_pred) for fluids: d = xi - x_j, r = |d|, cm = c_ij m_j (solids:
        //! c_ib m_b with their own volume), volume = V_j.
        template <class Positions, class F>
        KOKKOS_INLINE_FUNCTION void for_large( const int i, const vec_type& xi,
                                               const Positions& pos, F&& f ) const
        {
            const int pi = phase( i );
            fluid_rows.for_all( i, [&]( const int j ) {
                const vec_type d = xi - pos( j );
                f( d, norm( d ), fluid_coupling( pi, phase( j ) ), v0 );
            } );
            solid_rows.for_all( i, [&]( const int b ) {
                const vec_type d = xi - xb( b );
                f( d, norm( d ), solid_coupling( pi, phase_b( b ) ) * vb( b ), vb( b ) );
            } );
        }

        //! The interaction acceleration as above; with `Density`, the same pass over the
        //! neighbours within k h also adds sum_j V_j W(x_i - x_j) to `theta` (W vanishes beyond
        //! h), so a correction iteration reads each row once for both.
        template <bool Density, class Positions>
        KOKKOS_INLINE_FUNCTION vec_type interaction_pass( const int i, const vec_type& xi,
                                                          const Positions& pos,
                                                          Scalar& theta ) const
        {
            vec_type a = vec_type::zero();
            for_large( i, xi, pos,
                       [&]( const vec_type& d, const Scalar r, const Scalar cm, const Scalar vol ) {
                           if ( Density )
                               theta += vol * w.value( r );
                           if ( r > Scalar( 0 ) )
                               a += pair_acceleration( d, r, cm );
                       } );
            return a;
        }

        //! Solid pressure p_b extrapolated from the surrounding fluid (Adami et al. 2012), >= 0.
        KOKKOS_INLINE_FUNCTION Scalar solid_pressure( const int b ) const
        {
            const Scalar pb = pb_sum( b ) * pb_weight( b ) + pb_head( b );
            return pb > Scalar( 0 ) ? pb : Scalar( 0 );
        }

        //! The interaction acceleration at the step's start positions and, in the same walk of
        //! the rows within k h, the covariance of that neighbourhood (Eq. 7), weighted by W over
        //! k h and normalised by the weight sum (zero for a particle without neighbours).
        KOKKOS_INLINE_FUNCTION vec_type interaction_with_covariance( const int i,
                                                                     mat_type& cov ) const
        {
            vec_type a = vec_type::zero();
            cov = mat_type::zero();
            Scalar weight = Scalar( 0 );
            for_large( i, x( i ), x,
                       [&]( const vec_type& d, const Scalar r, const Scalar cm, Scalar ) {
                           const Scalar wij = w_large.value( r );
                           cov.add_outer( d, d, wij );
                           weight += wij;
                           if ( r > Scalar( 0 ) )
                               a += d * ( cm * Force::shape( r, H ) / r );
                       } );
            if ( weight > Scalar( 0 ) )
                cov *= Scalar( 1 ) / weight;
            return a;
        }
    };

    PcisphSolver( const config_type& config, const std::vector<Phase>& phases,
                  const CoefficientMatrix& coefficients = CoefficientMatrix(),
                  const execution_space& space = execution_space() )
        : _space( space ), _config( config ), _phases( phases )
    {
        _config.validate();
        if ( phases.empty() )
            throw std::invalid_argument( "pfsph::PcisphSolver: need at least one phase" );
        for ( const Phase& ph : phases )
            if ( ph.fluid && !( std::isfinite( ph.rest_density ) && ph.rest_density > 0 ) )
                throw std::invalid_argument( "pfsph::PcisphSolver: phase \"" + ph.name +
                                             "\" needs a positive rest density" );
        const int np = static_cast<int>( phases.size() );
        CoefficientMatrix c = coefficients.phases() == 0 ? CoefficientMatrix( np ) : coefficients;
        if ( c.phases() != np )
            throw std::invalid_argument( "pfsph::PcisphSolver: coefficient matrix is " +
                                         std::to_string( c.phases() ) + "x" +
                                         std::to_string( c.phases() ) + " but there are " +
                                         std::to_string( np ) + " phases" );
        _coefficients = c;
        for ( const auto& m : _config.solid_motions )
            if ( m.phase < 0 || m.phase >= np || phases[m.phase].fluid )
                throw std::invalid_argument(
                    "pfsph::PcisphSolver: solid_motions names phase " + std::to_string( m.phase ) +
                    ( m.phase >= 0 && m.phase < np ? " (\"" + phases[m.phase].name + "\", a fluid)"
                                                   : std::string( " (no such phase)" ) ) +
                    ": only a solid phase can be moved" );
        for ( const auto& body : _config.floating_bodies )
            if ( body.phase >= np || phases[body.phase].fluid )
                throw std::invalid_argument(
                    "pfsph::PcisphSolver: floating_bodies names phase " +
                    std::to_string( body.phase ) +
                    ( body.phase < np ? " (\"" + phases[body.phase].name + "\", a fluid)"
                                      : std::string( " (no such phase)" ) ) +
                    ": only a solid phase can float" );

        _h = _config.support();
        _H = large_radius_needed ? _config.interaction_radius_factor * _h : _h;
        _w = kernel_type::with_support( _h );
        _w_large = kernel_type::with_support( _H );
        compute_lattice_constants();

        _rest_density = scalar_view( "pfsph::PcisphSolver::rest_density", np );
        _fluid_coupling = table_view( "pfsph::PcisphSolver::fluid_coupling", np, np );
        _solid_coupling = table_view( "pfsph::PcisphSolver::solid_coupling", np, np );
        _fluid_coupling_host = Kokkos::create_mirror_view( _fluid_coupling );
        _solid_coupling_host = Kokkos::create_mirror_view( _solid_coupling );
        auto rho_h = Kokkos::create_mirror_view( _rest_density );
        for ( int a = 0; a < np; ++a )
            rho_h( a ) = Scalar( phases[a].fluid ? phases[a].rest_density : 0.0 );
        Kokkos::deep_copy( _rest_density, rho_h );
        _mixed_densities = false;
        for ( const Phase& a : phases )
            for ( const Phase& b : phases )
                if ( a.fluid && b.fluid && a.rest_density != b.rest_density )
                    _mixed_densities = true;
        upload_coefficients();
    }

    //! Replaces the interaction coefficients (same phases); used from the next step on. For
    //! coefficients that change during a run, e.g. the film fraction of bubbles in air (Eq. 24,
    //! docs/MULTIPHASE.md). Throws if the matrix has the wrong size.
    void set_coefficients( const CoefficientMatrix& c )
    {
        const int np = static_cast<int>( _phases.size() );
        if ( c.phases() != np )
            throw std::invalid_argument( "pfsph::PcisphSolver::set_coefficients: coefficient "
                                         "matrix is " +
                                         std::to_string( c.phases() ) + "x" +
                                         std::to_string( c.phases() ) + " but there are " +
                                         std::to_string( np ) + " phases" );
        _coefficients = c;
        upload_coefficients();
    }

    //! Loads particles (host arrays). Solids are sorted once and get their volumes V_b.
    //! `fluid_capacity` (>= the fluid count; 0: the fluid count) reserves room for fluid
    //! particles added later (add_fluid_particles, e.g. by an emitter). Throws if a phase id is
    //! out of range or of the wrong kind.
    void set_particles( const std::vector<vec_type>& fluid_x, const std::vector<vec_type>& fluid_v,
                        const std::vector<int>& fluid_phase,
                        const std::vector<vec_type>& solid_x = {},
                        const std::vector<int>& solid_phase = {}, int fluid_capacity = 0 )
    {
        const int nf = static_cast<int>( fluid_x.size() );
        if ( fluid_capacity != 0 && fluid_capacity < nf )
            throw std::invalid_argument( "pfsph::PcisphSolver::set_particles: fluid_capacity " +
                                         std::to_string( fluid_capacity ) + " below the " +
                                         std::to_string( nf ) + " fluid particles" );
        const int capacity = std::max( nf, fluid_capacity );
        const int ns = static_cast<int>( solid_x.size() );
        check_fluid_input( "set_particles: fluid", fluid_x, fluid_v, fluid_phase );
        if ( solid_phase.size() != solid_x.size() )
            throw std::invalid_argument(
                "pfsph::PcisphSolver::set_particles: solid arrays differ in length" );
        const int np = static_cast<int>( _phases.size() );
        for ( int i = 0; i < ns; ++i )
            if ( !all_finite( solid_x[i] ) )
                throw std::invalid_argument( "pfsph::PcisphSolver::set_particles: solid particle " +
                                             std::to_string( i ) + " has a non-finite position" );
        for ( int i = 0; i < ns; ++i )
            if ( solid_phase[i] < 0 || solid_phase[i] >= np || _phases[solid_phase[i]].fluid )
                throw std::invalid_argument( "pfsph::PcisphSolver::set_particles: solid particle " +
                                             std::to_string( i ) + " has phase id " +
                                             std::to_string( solid_phase[i] ) +
                                             ", which is not a solid phase" );

        // Floating bodies: mass, centre and inertia from their particles (the fluid moves them
        // anywhere in the domain, which the grid covers; outside it they drop out of the search).
        _bodies.clear();
        for ( const auto& body : _config.floating_bodies )
        {
            std::vector<vec_type> own;
            for ( int i = 0; i < ns; ++i )
                if ( solid_phase[i] == body.phase )
                    own.push_back( solid_x[i] );
            if ( own.empty() )
                throw std::invalid_argument(
                    "pfsph::PcisphSolver::set_particles: floating body phase " +
                    std::to_string( body.phase ) + " (\"" + _phases[body.phase].name +
                    "\") has no particles" );
            _bodies.push_back(
                FloatingBodyState::start( body, own, Dim, double( _config.spacing ) ) );
        }
        // (only with bodies: the contact pass is their only reader)
        _body_particle_mass = _body_friction = scalar_view();
        _contact_kappa = _contact_weight = surface_scalars();
        _contact_friction = _contact_leader = _contact_stick = _contact_buffer = surface_vectors();
        _contact_normal = vector_view();
        _contact_flag = _body_of_phase = index_view();
        _body_load = load_view();
        _body_sums.clear();
        if ( !_bodies.empty() )
        {
            _body_particle_mass = scalar_view( "pfsph::PcisphSolver::body_particle_mass", np );
            _body_friction = scalar_view( "pfsph::PcisphSolver::body_friction", np );
            auto mass = Kokkos::create_mirror_view( _body_particle_mass );
            auto friction = Kokkos::create_mirror_view( _body_friction );
            for ( int a = 0; a < np; ++a )
                mass( a ) = friction( a ) = Scalar( 0 );
            for ( std::size_t k = 0; k < _bodies.size(); ++k )
            {
                const int phase = _config.floating_bodies[k].phase;
                mass( phase ) = Scalar( _bodies[k].mass / double( _bodies[k].particles ) );
                friction( phase ) = Scalar( _config.floating_bodies[k].friction );
            }
            Kokkos::deep_copy( _body_particle_mass, mass );
            Kokkos::deep_copy( _body_friction, friction );
            _contact_coverage = contact_coverage();
            _contact_kappa = surface_scalars( "pfsph::PcisphSolver::contact_kappa", ns );
            _contact_friction = surface_vectors( "pfsph::PcisphSolver::contact_friction", ns );
            _contact_weight = surface_scalars( "pfsph::PcisphSolver::contact_weight", ns );
            _contact_leader = surface_vectors( "pfsph::PcisphSolver::contact_leader", ns );
            _contact_stick = surface_vectors( "pfsph::PcisphSolver::contact_stick", ns );
            _contact_buffer = surface_vectors( "pfsph::PcisphSolver::contact_buffer", ns );
            _contact_normal = vector_view( "pfsph::PcisphSolver::contact_normal", ns );
            _contact_flag = index_view( "pfsph::PcisphSolver::contact_flag", ns );
            _body_load = load_view( "pfsph::PcisphSolver::body_load", ns );
            const int nb = static_cast<int>( _bodies.size() );
            _body_sums.assign( 12 * std::size_t( nb ), 0.0 );
            _body_of_phase = index_view( "pfsph::PcisphSolver::body_of_phase", np );
            auto body_of = Kokkos::create_mirror_view( _body_of_phase );
            for ( int a = 0; a < np; ++a )
                body_of( a ) = -1;
            for ( int k = 0; k < nb; ++k )
                body_of( _config.floating_bodies[k].phase ) = k;
            Kokkos::deep_copy( _body_of_phase, body_of );
        }

        // The grid covers the domain and every solid particle, moving ones wherever their
        // motion takes them (to the end of a finite path, within a rotation's circle).
        std::vector<int> motion_of( np, -1 );
        for ( std::size_t k = 0; k < _config.solid_motions.size(); ++k )
            motion_of[_config.solid_motions[k].phase] = static_cast<int>( k );
        _motion_radius.assign( _config.solid_motions.size(), 0.0 );
        vec_type lo = _config.domain_lo, hi = _config.domain_hi;
        for ( int i = 0; i < ns; ++i )
        {
            vec_type a = solid_x[i], b = solid_x[i];
            const int k = motion_of[solid_phase[i]];
            if ( k >= 0 )
            {
                const motion_type& m = _config.solid_motions[k];
                m.sweep( solid_x[i], a, b );
                if ( m.rotates() )
                    _motion_radius[k] =
                        std::max( _motion_radius[k], double( norm( solid_x[i] - m.pivot ) ) );
            }
            for ( int d = 0; d < Dim; ++d )
            {
                lo[d] = pfsph::min( lo[d], a[d] );
                hi[d] = pfsph::max( hi[d], b[d] );
            }
        }
        // Fluid outside [domain_lo, domain_hi] is removed; solids may lie outside it.
        const int reach = _config.grid_reach;
        _grid = GridGeometry<Dim, Scalar>::make( lo, hi, _H, _config.domain_lo, _config.domain_hi,
                                                 reach );
        _fluid_bins = CellBinning<Dim, Scalar, execution_space>( _grid );
        _energy_bins = CellBinning<Dim, Scalar, execution_space>(); // a new grid: made on use
        _solid_bins = CellBinning<Dim, Scalar, execution_space>(
            GridGeometry<Dim, Scalar>::make( lo, hi, _H, reach ) );

        _fluid = fluid_type( capacity, "pfsph::fluid" );
        _fluid_buffer = fluid_type( capacity, "pfsph::fluid_buffer" );
        _fluid.count = _fluid_buffer.count = nf;
        upload_fluid( 0, nf, fluid_x, fluid_v, fluid_phase );
        _x_pred = vector_view( "pfsph::PcisphSolver::x_pred", capacity );
        _a_other = vector_view( "pfsph::PcisphSolver::a_other", capacity );
        _a_int = vector_view( "pfsph::PcisphSolver::a_int", capacity );
        _diagonal = scalar_view( "pfsph::PcisphSolver::diagonal", capacity );
        if ( _config.particle_shifting > Scalar( 0 ) )
            _v_shift = vector_view( "pfsph::PcisphSolver::v_shift", capacity );
        if ( _config.local_gradient_normalisation )
            _inv_gamma_i = scalar_view( "pfsph::PcisphSolver::inv_gamma_i", capacity );
        if ( _config.surface_area_minimisation > Scalar( 0 ) )
            _normal = vector_view( "pfsph::PcisphSolver::normal", capacity );
        if ( Filter::enabled )
            _filter = matrix_view( "pfsph::PcisphSolver::filter", capacity );

        solid_type unsorted( ns, "pfsph::solid_unsorted" );
        {
            auto x = Kokkos::create_mirror_view( unsorted.x );
            auto ph = Kokkos::create_mirror_view( unsorted.phase );
            for ( int i = 0; i < ns; ++i )
            {
                x( i ) = solid_x[i];
                ph( i ) = solid_phase[i];
            }
            Kokkos::deep_copy( unsorted.x, x );
            Kokkos::deep_copy( unsorted.phase, ph );
        }
        const bool moving = moves_solids();
        _solid = solid_type( ns, "pfsph::solid", moving );
        if ( _config.boundary_pressure == BoundaryPressure::extrapolated )
        {
            _pb_sum = scalar_view( "pfsph::PcisphSolver::pb_sum", ns );
            _pb_weight = scalar_view( "pfsph::PcisphSolver::pb_weight", ns );
            _pb_head = scalar_view( "pfsph::PcisphSolver::pb_head", ns );
        }
        _solid_bins.bin( _space, unsorted.x, ns );
        solid_type::gather( _space, unsorted, _solid, _solid_bins.permutation(), ns );
        if ( !moving ) // binned once: fluid far from every wall skips the walk over the solids
            _solid_bins.mark_occupied_stencils( _space );
        compute_solid_volumes();
        if ( moving )
        {
            Kokkos::deep_copy( _space, _solid.x0, _solid.x );
            _solid_buffer = solid_type( ns, "pfsph::solid_buffer", true );
            _solid_velocity = vector_view( "pfsph::PcisphSolver::solid_velocity", ns );
            _poses = pose_view( "pfsph::PcisphSolver::poses", np );
            _poses_host = Kokkos::create_mirror_view( _poses );
        }
        if ( extrapolates_wall_velocity() )
            _wall_velocity = vector_view( "pfsph::PcisphSolver::wall_velocity", ns );

        _time = 0;
        _max_speed = 0;
        _max_acceleration = 0;
        _removed_total = 0;
        measure_motion();
    }

    //! Appends fluid particles (host arrays) behind the current ones, at rest density and
    //! zero pressure, as many as the capacity reserved by set_particles leaves room for; returns
    //! how many were added (the first ones). Used between steps (the next step sorts them in).
    //! Throws if the arrays differ in length, a value is not finite or a phase is not a fluid.
    int add_fluid_particles( const std::vector<vec_type>& x, const std::vector<vec_type>& v,
                             const std::vector<int>& phase )
    {
        check_fluid_input( "add_fluid_particles:", x, v, phase );
        const int first = _fluid.count;
        const int m = std::min( static_cast<int>( x.size() ), _fluid.capacity() - first );
        if ( m <= 0 )
            return 0;
        upload_fluid( first, m, x, v, phase );
        // The other per-particle state of the new ones (set_particles' fresh Views are zero).
        const auto range = Kokkos::make_pair( first, first + m );
        Kokkos::deep_copy( Kokkos::subview( _fluid.p, range ), Scalar( 0 ) );
        // (No range-for over a braced list of Views: nvcc 13's front end rejects it.)
        const vector_view cleared[] = { _fluid.a_pressure, _a_other, _a_int };
        for ( const vector_view& a : cleared )
            Kokkos::deep_copy( Kokkos::subview( a, range ), vec_type::zero() );
        _fluid.count = _fluid_buffer.count = first + m;
        measure_motion(); // the new particles' speed bounds the next step
        return m;
    }

    //! One step with the largest stable time step (CFL, viscous and force limits, dt_max).
    StepReport step() { return step( _config.dt_max ); }

    //! One step of at most `dt_request`; a request above the stability limit is reduced
    //! (report.dt_limited) rather than taken.
    StepReport step( Scalar dt_request )
    {
        Kokkos::Profiling::pushRegion( "pfsph::PcisphSolver::step" );
        StepReport report;
        const Scalar limit = stable_time_step();
        Scalar dt = dt_request;
        if ( !( dt > Scalar( 0 ) ) || !is_finite( dt ) )
            throw std::invalid_argument( "pfsph::PcisphSolver::step: dt must be positive" );
        if ( dt > limit )
        {
            dt = limit;
            report.dt_limited = true;
        }
        report.dt = double( dt );

        report.removed = timed( _times.neighbours, [&] {
            if ( moves_solids() )
                move_solids( dt );
            return update_neighbours();
        } );
        timed( _times.non_pressure, [&] {
            if ( _config.surface_area_minimisation > Scalar( 0 ) )
                compute_normals();
            if ( extrapolates_wall_velocity() )
                extrapolate_wall_velocity();
            compute_non_pressure();
            return 0;
        } );
        // Every step solves for its pressure from zero. (Carrying the last step's pressure over,
        // "warm start", turns the correction into an integral controller on the density error:
        // measured here, it pumps energy into the fluid until it leaves the container.)
        Kokkos::deep_copy( _space, _fluid.p, Scalar( 0 ) );
        Kokkos::deep_copy( _space, _fluid.a_pressure, vec_type::zero() );
        Scalar error = Scalar( 0 );
        int iteration = 0;
        timed( _times.predict, [&] {
            predict( dt );
            return 0;
        } );
        // A strongly compressed state (a bad initial condition, an impact) asks for more
        // displacement in one step than the linearised correction can give: particles would
        // cross (measured: a 2D block at 0.95 dx reached 2e4 m/s). The correction stops once
        // pressure moves a particle by more than cfl dx / 4 in this step (|a_p| dt^2 above
        // it); the rest of the compression is relieved in the following steps.
        const Scalar push_limit = Scalar( 0.25 ) * _config.cfl * _config.spacing / ( dt * dt );
        const Scalar push_limit2 = push_limit * push_limit;
        // Each iteration's two reductions (compression sum, largest |a_p|^2) land in slots of
        // a small device array, and the host reads them once the minimum number of iterations
        // has run, then once per further iteration: one synchronisation for the first
        // min_iterations instead of two per iteration. Until it reads, an iteration after a
        // displacement-limited one sees the limit in the slots and does nothing on the device.
        reserve_loop_slots();
        int read = 0;
        for ( ;; )
        {
            timed( _times.density, [&] {
                launch_correct_density( dt, iteration, push_limit2 );
                return 0;
            } );
            // The pressure pass also predicts the positions of the next iteration.
            timed( _times.pressure, [&] {
                launch_pressure_acceleration( dt, iteration, push_limit2 );
                return 0;
            } );
            ++iteration;
            if ( iteration < _config.min_iterations && iteration < _config.max_iterations )
                continue;
            Kokkos::deep_copy( _loop_host, _loop );
            bool limited = false;
            for ( ; read < iteration && !limited; ++read )
                limited = _loop_host( read, 1 ) > push_limit2;
            iteration = read;
            error = _fluid.count > 0 ? _loop_host( iteration - 1, 0 ) / Scalar( _fluid.count )
                                     : Scalar( 0 );
            if ( limited )
            {
                report.displacement_limited = true;
                break;
            }
            const bool converged =
                iteration >= _config.min_iterations && error <= _config.density_tolerance;
            if ( converged || iteration >= _config.max_iterations )
                break;
        }
        if ( !_bodies.empty() )
            measure_body_loads( dt );
        timed( _times.integrate, [&] {
            integrate( dt );
            if ( _config.particle_shifting > Scalar( 0 ) )
                shift();
            measure_motion(); // once, after the last change of x and v
            return 0;
        } );
        _times.steps += 1;
        _times.iterations += iteration;
        report.iterations = iteration;
        report.density_error = double( error );
        report.converged = error <= _config.density_tolerance;
        report.max_speed = double( _max_speed );
        report.max_acceleration = double( _max_acceleration );
        _time += double( dt );
        Scalar body_speed = Scalar( 0 );
        for ( const auto& body : _bodies )
            body_speed = pfsph::max( body_speed, Scalar( body.max_speed() ) );
        const bool finite = _state_finite && is_finite( _max_speed ) && is_finite( body_speed );
        const bool unresolvable =
            pfsph::max( _max_speed, body_speed ) * _config.dt_min > _config.spacing;
        if ( !finite || unresolvable )
        {
            report.status = StepReport::Status::blown_up;
            report.reason =
                !finite ? "non-finite position or velocity"
                        : "max speed " +
                              std::to_string( double( pfsph::max( _max_speed, body_speed ) ) ) +
                              " m/s moves more than dx in dt_min";
        }
        Kokkos::Profiling::popRegion();
        return report;
    }

    //! The stability limit for the next step: min(dt_max, cfl dx / v_max, cfl/2 dx / sqrt(2 |g| H),
    //! cfl/2 sqrt(dx / max(a_max, |g|)), 0.03 h^2 / nu, the pair-force bound), never below
    //! dt_min. The force term keeps a step's own displacement a dt^2 below cfl dx / 4, the
    //! correction's limit. The viscous factor 0.03 (not the textbook 0.125) is for the Morris
    //! term with h the support radius (Morris' h is the smoothing length, h/2 here): measured,
    //! a 2D drop with nu = 0.2 sqrt(sigma R / rho) blows up at 0.125 and 0.068 h^2/nu and is
    //! stable at 0.034 (docs/PAIRWISE_FORCE.md). The pair-force bound is interaction_dt().
    Scalar stable_time_step() const
    {
        Scalar dt = _config.dt_max;
        Scalar speed = _max_speed;
        // (_motion_radius is set with the particles: none before)
        for ( std::size_t k = 0; k < _motion_radius.size(); ++k )
            speed = pfsph::max( speed,
                                Scalar( _config.solid_motions[k].max_speed( _motion_radius[k] ) ) );
        for ( const auto& body : _bodies )
            speed = pfsph::max( speed, Scalar( body.max_speed() ) );
        if ( speed > Scalar( 0 ) )
            dt = pfsph::min( dt, _config.cfl * _config.spacing / speed );
        // The free-fall speed over the fluid's height, sqrt(2 |g| H): a resting tank has no
        // other velocity scale, and the correction's few iterations hold a deep one only below
        // about 0.35 dx / sqrt(2 |g| H) (measured, 40 layers: stable at 0.32, sloshing at 0.40,
        // blown up at 0.8; docs/SOLVER.md, time step). Half the CFL number, as for the
        // acceleration. (A bound from the largest pressure instead follows the correction's
        // pressure spikes: a compressed start then relaxes at 20 instead of 6 m/s.)
        if ( _fall_speed > Scalar( 0 ) )
            dt = pfsph::min( dt, Scalar( 0.5 ) * _config.cfl * _config.spacing / _fall_speed );
        // Gravity bounds the acceleration from below: before the first step nothing has been
        // measured yet, and a resting fluid accelerates at least as fast as it falls.
        const Scalar a_max = pfsph::max( _max_acceleration, norm( _config.gravity ) );
        if ( a_max > Scalar( 0 ) )
            dt = pfsph::min( dt,
                             Scalar( 0.5 ) * _config.cfl * kmath::sqrt( _config.spacing / a_max ) );
        const Scalar nu = pfsph::max( _config.viscosity, _config.boundary_viscosity );
        if ( nu > Scalar( 0 ) )
            dt = pfsph::min( dt, Scalar( 0.03 ) * _h * _h / nu );
        if ( _interaction_dt > Scalar( 0 ) )
            dt = pfsph::min( dt, _interaction_dt );
        return pfsph::max( dt, _config.dt_min );
    }

    // ---- stages. Public: CUDA device lambdas cannot live in private member functions. ----

    //! Grows `table` to `n` rows of the longest near row of `rows` (never shrinks).
    void reserve_gradients( gradient_table& table, const rows_type& rows, const int n,
                            const char* label )
    {
        const int columns = rows.longest_near;
        const int have_n = static_cast<int>( table.extent( 0 ) );
        const int have_c = static_cast<int>( table.extent( 1 ) );
        if ( have_n >= n && have_c >= columns )
            return;
        table =
            gradient_table( Kokkos::view_alloc( Kokkos::WithoutInitializing, std::string( label ) ),
                            pfsph::max( n, have_n ), pfsph::max( columns + columns / 8, have_c ) );
    }

    //! Adds the force f acting at `arm` from a body's centre, and its torque, to the body's six
    //! load sums (three components whatever the dimension).
    template <class Force3>
    KOKKOS_INLINE_FUNCTION static void add_load( const Force3& f, const vec_type& arm, double& fx,
                                                 double& fy, double& fz, double& tx, double& ty,
                                                 double& tz )
    {
        const double f2 = Dim == 3 ? double( f[Dim - 1] ) : 0.0;
        const double r2 = Dim == 3 ? double( arm[Dim - 1] ) : 0.0;
        fx += double( f[0] );
        fy += double( f[1] );
        fz += f2;
        tx += double( arm[1] ) * f2 - r2 * double( f[1] );
        ty += r2 * double( f[0] ) - double( arm[0] ) * f2;
        tz += double( arm[0] ) * double( f[1] ) - double( arm[1] ) * double( f[0] );
    }

    //! True when some solid phase moves (solid_motions or floating_bodies).
    bool moves_solids() const
    {
        return !_config.solid_motions.empty() || !_config.floating_bodies.empty();
    }

    //! The fluid's loads on each floating body at this step's pressures (over `dt`): the reverse of
    //! the pressure, viscous wall and pair accelerations that the body's particles give the fluid
    //! (times the fluid particles' masses), summed with their torques about the body's centre.
    //! The pair forces are taken at the start positions and without the anisotropic filter.
    //! Each body particle gathers its load (in double) from the fluid around it, walked in the
    //! cell-sorted order of the fluid's bins, so the sum's order, and the load, are the same in
    //! every run (the scatter from the fluid's solid rows used until session 18 added doubles
    //! atomically in thread order: runs with floating bodies were not bit-reproducible). The
    //! pairs are those of the rows (the same squared distances against h^2 and (k h)^2); the
    //! gradient is evaluated, not read from the rows' cache, which holds the same value.
    //! measure_contact_loads then sums every body's loads over its particles.
    void measure_body_loads( const Scalar dt )
    {
        ScopedRegion region( "pfsph::PcisphSolver::measure_body_loads" );
        const Context c = context();
        const Scalar visc_b = Scalar( 2 * ( Dim + 2 ) ) * c.boundary_viscosity;
        const Scalar eps = Scalar( 0.01 ) * c.h * c.h;
        const Scalar inv_gamma = Scalar( 1 ) / _gradient_normalisation;
        const bool local_gamma = _config.local_gradient_normalisation;
        const auto particle_mass = _body_particle_mass; // per phase; 0: not a floating body
        const auto load = _body_load;
        const Scalar r2_small = c.h * c.h;
        const Scalar r2_large = c.H * c.H;
        Kokkos::parallel_for(
            "pfsph::PcisphSolver::measure_body_loads", solid_range(),
            KOKKOS_LAMBDA( const int b ) PFSPH_INLINE_CALLS {
                double sum[Dim];
                for ( int d = 0; d < Dim; ++d )
                    sum[d] = 0.0;
                const int phase = c.phase_b( b );
                if ( particle_mass( phase ) > Scalar( 0 ) )
                    c.for_fluid_around(
                        c.xb( b ), r2_large,
                        [&]( const int i, const vec_type& d, const Scalar r2 ) {
                            const int pi = c.phase( i );
                            const Scalar rho0 = c.rest_density( pi );
                            const Scalar r = norm( d );
                            // The body particle's share: -m_i a_ib (each term in double).
                            const double mass = double( rho0 * c.v0 );
                            const auto add = [&]( const vec_type& a ) {
                                for ( int q = 0; q < Dim; ++q )
                                    sum[q] -= mass * double( a[q] );
                            };
                            if ( r2 < r2_small )
                            {
                                const Scalar ti = c.density( i );
                                const Scalar pi_ = c.p( i ) / ( ti * ti );
                                const Scalar inv_gi = local_gamma ? c.inv_gamma_i( i ) : inv_gamma;
                                const vec_type g = c.w.gradient( d, r );
                                vec_type a = c.wall_pressure_term( g, b, pi_ ) *
                                             c.wall_pressure_scale( pi_, inv_gi, rho0 );
                                if ( visc_b > Scalar( 0 ) )
                                    a += c.viscous_wall_term( g, d, r, c.v( i ), b, visc_b, eps );
                                add( a );
                            }
                            if ( Force::enabled && r > Scalar( 0 ) )
                                add( c.pair_acceleration(
                                    d, r, c.solid_coupling( pi, phase ) * c.vb( b ) ) );
                        } );
                for ( int d = 0; d < Dim; ++d )
                    load( b, d ) = sum[d];
            } );
        for ( FloatingBodyState& body : _bodies )
            body.load_dt = double( dt );
        measure_contact_loads( dt );
    }

    //! Contact of the floating bodies with the other solids (walls, moving solids, each other):
    //! a penalty on each body particle's coverage by the solid particles of the other phases,
    //! phi = sum_s V0 W(x_b - x_s) within h, where it exceeds phi_c, its value at the distance
    //! dx from a flat lattice wall (contact_coverage). The particle is pushed along
    //! n = -grad phi / |grad phi| by f = m [w^2 gap - 2 zeta w u . n], never attracting, with
    //! gap = (phi - phi_c) / |grad phi| (at most dx), w = 1 / dt, zeta = 0.7 (stable for the
    //! explicit step; a resting body sinks by about g dt^2 N / N_contact), u its velocity
    //! against the kernel-weighted velocity of the solids it touches and m its mass, reduced
    //! with the lightest body particle it touches (m_a m_b / (m_a + m_b)). That push is
    //! -kappa_b V0 grad phi, a sum of central pair forces -kappa_b V0 grad W_bs; each touched
    //! body particle takes the opposite, so between bodies the pair force is
    //! -(kappa_a + kappa_b) V0 grad W_ab, equal and opposite. Friction: a tangential spring per
    //! body particle and surface, f_t = -m (w^2 xi + 2 zeta w u_t), xi stretched by u_t dt while
    //! the contact lasts (projected on the tangent plane), capped at mu |f_n| (beyond it the body
    //! slides and xi keeps the cap's stretch): Coulomb's static and kinetic friction, mu the
    //! body's coefficient (with damping alone a body on an incline crept at (N / N_contact)
    //! g sin(theta) dt / 1.4); each touched body particle takes the opposite share W_bs /
    //! sum_s W_bs. A flat wall's coverage varies by 1 % (2D) / 0.3 %
    //! (3D) along it, so bodies slide over walls and each other (point contacts between
    //! particles, whose lattice bumps are 0.13 dx deep, lock lattices into each other).
    //! Surfaces: the touched solids are split by their outward normals (-grad of each one's
    //! coverage by its own phase) into up to Dim surfaces (contact_surface: within 60 degrees
    //! of the normal of the closest touched particle not yet on one), and each surface's
    //! coverage is penalised on its own, so the floor and side wall of a concave corner do not
    //! add up to a push out of it (with one sum a frictionless box at rest in the corner left
    //! it at 0.22 m/s); a flat wall or face is one surface, as before. Passes: the normals of
    //! the touched solids, the penalties of all body particles, then a reduction over the solid
    //! particles that sums every body's contact and fluid loads (measure_body_loads' gathers).
    void measure_contact_loads( const Scalar dt )
    {
        ScopedRegion region( "pfsph::PcisphSolver::measure_contact_loads" );
        const GridGeometry<Dim, Scalar> grid = _solid_bins.geometry();
        const auto offsets = _solid_bins.offsets();
        const auto xs = _solid.x;
        const auto vs = _solid_velocity;
        const auto phase_s = _solid.phase;
        const kernel_type w = _w;
        const Scalar h = _h;
        const Scalar v0 = _v0;
        const Scalar coverage = _contact_coverage;
        const Scalar dx = _config.spacing;
        const Scalar omega = Scalar( 1 ) / dt;
        const Scalar damping = Scalar( 2 * 0.7 ) * omega;
        const auto particle_mass = _body_particle_mass; // per phase; 0: not a floating body
        const auto friction = _body_friction;           // per phase
        const auto kappa = _contact_kappa;
        const auto shear = _contact_friction;
        const auto weight = _contact_weight;
        const auto leader = _contact_leader;
        const auto stick = _contact_stick;
        const auto normal = _contact_normal;
        const auto flag = _contact_flag;
        const auto range = solid_range();
        // The outward normals of the solid particles that body particles touch (and of those
        // body particles): -grad of the coverage by their own phase, zero for a buried particle.
        Kokkos::deep_copy( _space, flag, 0 );
        Kokkos::parallel_for(
            "pfsph::PcisphSolver::mark_contacts", range, KOKKOS_LAMBDA( const int b ) {
                if ( !( particle_mass( phase_s( b ) ) > Scalar( 0 ) ) )
                    return;
                for_touching( grid, offsets, xs, phase_s, h, b,
                              [&]( const int s, const vec_type&, const Scalar ) {
                                  flag( b ) = 1; // idempotent stores: no race on the value
                                  flag( s ) = 1;
                              } );
            } );
        Kokkos::parallel_for(
            "pfsph::PcisphSolver::contact_normals", range, KOKKOS_LAMBDA( const int b ) {
                if ( flag( b ) == 0 )
                    return;
                const int own = phase_s( b );
                const vec_type xb = xs( b );
                vec_type g = vec_type::zero();
                Scalar total = Scalar( 0 );
                grid.for_each_row( xb, offsets, [&]( const int begin, const int end ) {
                    for ( int s = begin; s < end; ++s )
                    {
                        const vec_type d = xb - xs( s );
                        const Scalar r2 = squared_norm( d );
                        if ( phase_s( s ) == own && r2 < h * h && r2 > Scalar( 0 ) )
                        {
                            const vec_type gs = w.gradient( d, kmath::sqrt( r2 ) );
                            g -= gs;
                            total += norm( gs );
                        }
                    }
                } );
                const Scalar length = norm( g );
                normal( b ) = length > Scalar( 0.1 ) * total ? g * ( Scalar( 1 ) / length )
                                                             : vec_type::zero();
            } );
        Kokkos::parallel_for(
            "pfsph::PcisphSolver::contact_penalties", range,
            KOKKOS_LAMBDA( const int b ) PFSPH_INLINE_CALLS {
                // Last step's surfaces and springs (static friction), matched to this step's
                // surfaces by their leaders below.
                vec_type was_lead[Dim], was_stick[Dim];
                for ( int g = 0; g < Dim; ++g )
                {
                    was_lead[g] = leader( b, g );
                    was_stick[g] = stick( b, g );
                    kappa( b, g ) = weight( b, g ) = Scalar( 0 );
                    shear( b, g ) = leader( b, g ) = stick( b, g ) = vec_type::zero();
                }
                const Scalar m = particle_mass( phase_s( b ) );
                if ( !( m > Scalar( 0 ) ) || flag( b ) == 0 )
                    return;
                // The touched solids' surfaces: the leader of each is the normal of the closest
                // touched particle not on an earlier one (contact_surface).
                vec_type lead[Dim];
                for ( int g = 0; g < Dim; ++g )
                    lead[g] = vec_type::zero();
                int surfaces = 0;
                for ( ; surfaces < Dim; ++surfaces )
                {
                    Scalar closest = Scalar( 0 );
                    for_touching( grid, offsets, xs, phase_s, h, b,
                                  [&]( const int s, const vec_type&, const Scalar r ) {
                                      const Scalar ws = w.value( r );
                                      if ( ws > closest &&
                                           squared_norm( normal( s ) ) > Scalar( 0 ) &&
                                           contact_surface( normal( s ), lead, surfaces ) < 0 )
                                      {
                                          closest = ws;
                                          lead[surfaces] = normal( s );
                                      }
                                  } );
                    if ( !( closest > Scalar( 0 ) ) )
                        break;
                }
                // Touching buried particles only (deep in a wall): one surface, all of them.
                surfaces = surfaces > 0 ? surfaces : 1;
                flag( b ) = 1 + surfaces;       // read by the load reduction, for both sides
                Scalar phi[Dim], lightest[Dim]; // lightest: touched body particle
                vec_type grad[Dim], wall_v[Dim];
                for ( int g = 0; g < Dim; ++g )
                {
                    phi[g] = lightest[g] = Scalar( 0 );
                    grad[g] = wall_v[g] = vec_type::zero();
                }
                for_touching( grid, offsets, xs, phase_s, h, b,
                              [&]( const int s, const vec_type& d, const Scalar r ) {
                                  const int g = contact_surface_of( normal( s ), lead, surfaces );
                                  const Scalar ws = w.value( r );
                                  phi[g] += ws;
                                  grad[g] += w.gradient( d, r );
                                  wall_v[g] += vs( s ) * ws;
                                  const Scalar other = particle_mass( phase_s( s ) );
                                  if ( other > Scalar( 0 ) &&
                                       !( lightest[g] > Scalar( 0 ) && lightest[g] < other ) )
                                      lightest[g] = other;
                              } );
                const Scalar mu = friction( phase_s( b ) );
                for ( int g = 0; g < surfaces; ++g )
                {
                    leader( b, g ) = lead[g];
                    const Scalar slope = v0 * norm( grad[g] );
                    if ( !( v0 * phi[g] > coverage ) || !( slope > Scalar( 0 ) ) )
                        continue;
                    const Scalar gap = kmath::fmin( ( v0 * phi[g] - coverage ) / slope, dx );
                    const vec_type n = grad[g] * ( Scalar( -1 ) / norm( grad[g] ) );
                    const vec_type u = vs( b ) - wall_v[g] * ( Scalar( 1 ) / phi[g] );
                    const Scalar un = dot( u, n );
                    const Scalar push = omega * omega * gap - damping * un;
                    if ( !( push > Scalar( 0 ) ) )
                        continue;
                    const Scalar mass =
                        lightest[g] > Scalar( 0 ) ? m * lightest[g] / ( m + lightest[g] ) : m;
                    kappa( b, g ) = mass * push / slope;
                    weight( b, g ) = phi[g];
                    if ( !( mu > Scalar( 0 ) ) )
                        continue;
                    // Friction: a tangential spring (stiffness m w^2, the regularised damping)
                    // stretched by the sliding u_t dt while the contact lasts, capped at
                    // mu |f_n|; beyond the cap it slides and the spring keeps the cap's stretch.
                    const vec_type ut = u - n * un;
                    vec_type xi = vec_type::zero();
                    for ( int q = 0; q < Dim; ++q )
                        if ( dot( was_lead[q], lead[g] ) >= Scalar( 0.5 ) )
                        {
                            xi = was_stick[q];
                            break;
                        }
                    xi += ut * dt;
                    xi -= n * dot( xi, n );
                    vec_type f = ( xi * ( omega * omega ) + ut * damping ) * ( -mass );
                    const Scalar cap = mu * push * mass, size = norm( f );
                    if ( size > cap )
                    {
                        f = f * ( cap / size );
                        xi = ( f * ( Scalar( -1 ) / mass ) - ut * damping ) * ( dt * dt );
                    }
                    shear( b, g ) = f;
                    stick( b, g ) = xi;
                }
            } );
        // Every body's fluid and contact force and torque (12 doubles) summed over its
        // particles by a reduction (its order is fixed: the same sums in every run).
        const auto poses = _poses; // the bodies' poses of this step (move_solids)
        const auto body_of = _body_of_phase;
        const auto load = _body_load;
        const auto per_particle = KOKKOS_LAMBDA( const int b, double* v ) PFSPH_INLINE_CALLS
        {
            const int k = body_of( phase_s( b ) );
            if ( k < 0 )
                return k;
            const vec_type xb = xs( b );
            const vec_type arm = xb - poses( phase_s( b ) ).centre;
            double* fluid = v;
            double* contact = v + 6;
            for ( int q = 0; q < 12; ++q )
                v[q] = 0.0;
            Vec<Dim, double> fl;
            for ( int d = 0; d < Dim; ++d )
                fl[d] = load( b, d );
            add_load( fl, arm, fluid[0], fluid[1], fluid[2], fluid[3], fluid[4], fluid[5] );
            if ( flag( b ) != 0 )
            {
                vec_type lead_b[Dim];
                vec_type f = vec_type::zero();
                const int surfaces_b = flag( b ) - 1;
                for ( int g = 0; g < Dim; ++g )
                {
                    lead_b[g] = leader( b, g );
                    f += shear( b, g );
                }
                for_touching(
                    grid, offsets, xs, phase_s, h, b,
                    [&]( const int s, const vec_type& d, const Scalar r ) {
                        const Scalar kb =
                            kappa( b, contact_surface_of( normal( s ), lead_b, surfaces_b ) );
                        // s's side (0 for walls and untouched particles): the surface that
                        // b lies on in s's view
                        vec_type lead_s[Dim];
                        for ( int g = 0; g < Dim; ++g )
                            lead_s[g] = leader( s, g );
                        const int surfaces_s =
                            particle_mass( phase_s( s ) ) > Scalar( 0 ) ? flag( s ) - 1 : 0;
                        const int gs = surfaces_s > 0
                                           ? contact_surface_of( normal( b ), lead_s, surfaces_s )
                                           : 0;
                        const Scalar ks = kappa( s, gs );
                        if ( kb > Scalar( 0 ) || ks > Scalar( 0 ) )
                            f -= w.gradient( d, r ) * ( ( kb + ks ) * v0 );
                        if ( ks > Scalar( 0 ) )
                            f -= shear( s, gs ) * ( w.value( r ) / weight( s, gs ) );
                    } );
                add_load( f, arm, contact[0], contact[1], contact[2], contact[3], contact[4],
                          contact[5] );
            }
            return k;
        };
        // On GPUs a launch sums a few bodies (each thread's value lives in shared memory).
        const int nb = static_cast<int>( _bodies.size() );
        const bool on_host =
            Kokkos::SpaceAccessibility<Kokkos::HostSpace, memory_space>::accessible;
        const int group = on_host ? nb : 4;
        using sums_type = detail::GroupedSums<12, decltype( per_particle )>;
        for ( int first = 0; first < nb; first += group )
        {
            const int count = pfsph::min( group, nb - first );
            Kokkos::View<double*, Kokkos::HostSpace, Kokkos::MemoryTraits<Kokkos::Unmanaged>>
                result( _body_sums.data() + 12 * first, 12 * count );
            Kokkos::parallel_reduce( "pfsph::PcisphSolver::sum_body_loads", range,
                                     sums_type{ 12 * count, first, per_particle }, result );
        }
        const auto sums_host = [&]( const std::size_t k, const int q ) {
            return _body_sums[12 * k + q];
        };
        for ( std::size_t k = 0; k < _bodies.size(); ++k )
            for ( int q = 0; q < 3; ++q )
            {
                _bodies[k].force[q] = sums_host( k, q );
                _bodies[k].torque[q] = sums_host( k, 3 + q );
                _bodies[k].contact_force[q] = sums_host( k, 6 + q );
                _bodies[k].contact_torque[q] = sums_host( k, 9 + q );
            }
    }

    //! The surface, of the first `surfaces` with leading normals `lead`, that a solid particle
    //! of outward normal `n` belongs to: the first leader within 60 degrees of n; a buried
    //! particle (n = 0) belongs to the first; -1 for none. A flat wall is one surface; the
    //! floor and the side wall of a concave corner are two (their normals 90 degrees apart;
    //! the corner's own particles, at 45, belong to the last), so their coverages do not add.
    KOKKOS_INLINE_FUNCTION static int contact_surface( const vec_type& n, const vec_type* lead,
                                                       const int surfaces )
    {
        if ( surfaces > 0 && !( squared_norm( n ) > Scalar( 0 ) ) )
            return 0;
        for ( int g = 0; g < surfaces; ++g )
            if ( dot( n, lead[g] ) >= Scalar( 0.5 ) )
                return g;
        return -1;
    }

    //! contact_surface(), the last surface for a particle within 60 degrees of none.
    KOKKOS_INLINE_FUNCTION static int contact_surface_of( const vec_type& n, const vec_type* lead,
                                                          const int surfaces )
    {
        const int g = contact_surface( n, lead, surfaces );
        return g < 0 ? surfaces - 1 : g;
    }

    //! Calls f(s, x_b - x_s, r) for the solid particles s within h of solid particle b that
    //! are of another phase than b's (measure_contact_loads).
    template <class Grid, class Offsets, class Positions, class Phases, class F>
    KOKKOS_INLINE_FUNCTION static void for_touching( const Grid& grid, const Offsets& offsets,
                                                     const Positions& xs, const Phases& phase_s,
                                                     const Scalar h, const int b, F&& f )
    {
        const int own = phase_s( b );
        const vec_type xb = xs( b );
        grid.for_each_row( xb, offsets, [&]( const int begin, const int end ) {
            for ( int s = begin; s < end; ++s )
            {
                if ( phase_s( s ) == own )
                    continue;
                const vec_type d = xb - xs( s );
                const Scalar r2 = squared_norm( d );
                if ( r2 < h * h && r2 > Scalar( 0 ) )
                    f( s, d, kmath::sqrt( r2 ) );
            }
        } );
    }

    //! phi_c of measure_contact_loads: the coverage sum_s V0 W of a lattice half-space of solid
    //! particles (spacing dx) at the distance dx above its top layer, averaged over a point
    //! above a particle and above the middle between particles (they differ by 1 % in 2D).
    Scalar contact_coverage() const
    {
        const double dx = double( _config.spacing );
        const int reach = int( std::ceil( double( _h ) / dx ) ) + 1;
        const int kz = Dim == 3 ? reach : 0; // the lateral axes: x (and y); "up" is the last
        double sum = 0;
        for ( const double shift : { 0.0, 0.5 } )
            for ( int a = -reach; a <= reach; ++a )
                for ( int b = -kz; b <= kz; ++b )
                    for ( int up = 0; up <= reach; ++up ) // the half-space's layers, top first
                    {
                        vec_type d = vec_type::zero(); // point minus lattice site
                        d[0] = Scalar( ( shift - a ) * dx );
                        if ( Dim == 3 )
                            d[1] = Scalar( ( shift - b ) * dx );
                        d[Dim - 1] = Scalar( ( 1 + up ) * dx );
                        sum += double( _v0 * _w.value( norm( d ) ) );
                    }
        return Scalar( sum / 2 );
    }

    //! Moves the solid phases of PcisphConfig::solid_motions from time() to time() + dt (each
    //! particle to where its motion puts it, from its initial position), sorts the solids by
    //! cell again and, with SolidVolume::akinci, recomputes their volumes; sets every solid
    //! particle's velocity at time() + dt. The step then sees the solids where they are at its
    //! end, as the predicted fluid.
    void move_solids( Scalar dt )
    {
        ScopedRegion region( "pfsph::PcisphSolver::move_solids" );
        const double t0 = _time, t1 = _time + double( dt );
        bool moved = false;
        for ( std::size_t a = 0; a < _phases.size(); ++a )
            _poses_host( a ) = pose_type::at_rest();
        for ( const auto& m : _config.solid_motions )
        {
            _poses_host( m.phase ) = m.pose( t1 );
            moved = moved || squared_norm( m.displacement( t1 ) - m.displacement( t0 ) ) > 0 ||
                    m.angle_at( t1 ) != m.angle_at( t0 );
        }
        const auto g = FloatingBodyState::lift( _config.gravity, Dim );
        for ( std::size_t k = 0; k < _bodies.size(); ++k )
        {
            _bodies[k].advance( g, double( dt ) );
            _poses_host( _config.floating_bodies[k].phase ) =
                _bodies[k].template pose<Dim, Scalar>();
            moved = true;
        }
        Kokkos::deep_copy( _poses, _poses_host );
        if ( _solid.count == 0 )
            return;
        auto poses = _poses;
        const int ns = _solid.count;
        if ( moved )
        {
            auto xb = _solid.x;
            auto x0 = _solid.x0;
            auto phase = _solid.phase;
            Kokkos::parallel_for(
                "pfsph::PcisphSolver::move_solids",
                Kokkos::RangePolicy<execution_space>( _space, 0, ns ),
                KOKKOS_LAMBDA( const int b ) {
                    const pose_type& q = poses( phase( b ) );
                    if ( q.moving )
                        xb( b ) = q.offset + q.rotation * x0( b );
                } );
            _solid_bins.bin( _space, _solid.x, ns );
            solid_type::gather( _space, _solid, _solid_buffer, _solid_bins.permutation(), ns );
            std::swap( _solid, _solid_buffer );
            if ( !_bodies.empty() ) // the contacts' memory follows its particles
                for ( surface_vectors* kept : { &_contact_leader, &_contact_stick } )
                {
                    const auto from = *kept;
                    const auto to = _contact_buffer;
                    const auto order = _solid_bins.permutation();
                    Kokkos::parallel_for(
                        "pfsph::PcisphSolver::sort_contacts",
                        Kokkos::RangePolicy<execution_space>( _space, 0, ns ),
                        KOKKOS_LAMBDA( const int b ) {
                            for ( int g = 0; g < Dim; ++g )
                                to( b, g ) = from( order( b ), g );
                        } );
                    std::swap( *kept, _contact_buffer );
                }
            if ( _config.solid_volume == SolidVolume::akinci )
                compute_solid_volumes();
        }
        auto xb = _solid.x;
        auto phase = _solid.phase;
        auto vb = _solid_velocity;
        Kokkos::parallel_for(
            "pfsph::PcisphSolver::solid_velocity",
            Kokkos::RangePolicy<execution_space>( _space, 0, ns ), KOKKOS_LAMBDA( const int b ) {
                const pose_type& q = poses( phase( b ) );
                vb( b ) =
                    q.moving ? q.velocity + q.spin * ( xb( b ) - q.centre ) : vec_type::zero();
            } );
    }

    //! Sorts the fluid by cell, drops particles that left the domain, rebuilds neighbour rows.
    //! Returns the number of particles removed.
    int update_neighbours()
    {
        ScopedRegion region( "pfsph::PcisphSolver::update_neighbours" );
        const int n = _fluid.count;
        const int inside = _fluid_bins.bin( _space, _fluid.x, n );
        fluid_type::gather( _space, _fluid, _fluid_buffer, _fluid_bins.permutation(), inside );
        std::swap( _fluid, _fluid_buffer );
        _fluid.count = inside;
        _fluid_buffer.count = inside;
        const int removed = n - inside;
        _removed_total += removed;
        build_neighbour_rows_pair( _space, _fluid_rows, _solid_rows, _fluid.x, inside,
                                   _fluid_bins.offsets(), _solid.x, _solid_bins.offsets(), _grid,
                                   _h, _H, _solid_bins.occupied_stencils() );
        if ( caches_kernel_gradients() )
        {
            reserve_gradients( _fluid_grad, _fluid_rows, inside,
                               "pfsph::PcisphSolver::fluid_grad" );
            reserve_gradients( _solid_grad, _solid_rows, inside,
                               "pfsph::PcisphSolver::solid_grad" );
        }
        return removed;
    }

    //! Akinci's normals n_i = h sum_j V0 / theta_j grad W_ij over the fluid neighbours of i's
    //! phase within h, at the start positions (surface_area_minimisation > 0).
    void compute_normals()
    {
        const Context c = context();
        Kokkos::parallel_for(
            "pfsph::PcisphSolver::compute_normals", fluid_range(),
            KOKKOS_LAMBDA( const int i ) PFSPH_INLINE_CALLS {
                const vec_type xi = c.x( i );
                const int pi = c.phase( i );
                vec_type n = vec_type::zero();
                c.fluid_rows.for_near( i, [&]( const int j ) {
                    if ( c.phase( j ) != pi )
                        return;
                    const vec_type d = xi - c.x( j );
                    n += c.w.gradient( d, norm( d ) ) * ( c.v0 / c.density( j ) );
                } );
                c.normal( i ) = n * c.h;
            } );
    }

    //! Gravity, viscosity and the curvature force (surface_area_minimisation) into a_other; the
    //! interaction force (and filter tensor) at the start positions into a_int; with
    //! cache_kernel_gradients the kernel gradients within h for the pressure passes.
    void compute_non_pressure()
    {
        ScopedRegion region( "pfsph::PcisphSolver::compute_non_pressure" );
        const Context c = context();
        const Scalar visc = Scalar( 2 * ( Dim + 2 ) ) * c.viscosity * c.v0;
        const Scalar visc_b = Scalar( 2 * ( Dim + 2 ) ) * c.boundary_viscosity;
        const Scalar eps = Scalar( 0.01 ) * c.h * c.h;
        const Scalar s_min = _config.filter_s_min;
        const Scalar eta = _config.filter_eta;
        const Scalar inv_gamma = Scalar( 1 ) / _gradient_normalisation;
        const bool multiphase = _mixed_densities;
        const bool local_gamma = _config.local_gradient_normalisation;
        const Scalar gamma_floor = Scalar( 0.5 ) * _gradient_normalisation;
        const Scalar curvature = _config.surface_area_minimisation;
        // The diagonal's floor: half its value in a full lattice (V0^2 sum_j |grad W_ij|^2). A
        // particle squeezed between solids (a film under a landing body, a corner) has neither
        // an own gradient nor many movable neighbours, and its Jacobi pressure step would be
        // several times too large: measured, the film under a sinking box kicked the box off the
        // floor at up to 4 m/s; with the floor it lands (docs/SOLVER.md, "Pressure update").
        const Scalar kk_floor = Scalar( 0.5 ) * c.v0 * c.v0 * _stiffness_sum;
        Kokkos::parallel_for(
            "pfsph::PcisphSolver::compute_non_pressure", fluid_range(),
            KOKKOS_LAMBDA( const int i ) PFSPH_INLINE_CALLS {
                const vec_type xi = c.x( i );
                const vec_type vi = c.v( i );
                vec_type a = c.gravity;
                // One pass over the neighbours within h: viscosity and the diagonal of the
                // pressure correction (units 1/Pa per dt^2: how much theta_i drops per unit of
                // p_i, from i's own displacement (gf . gf, gf = grad theta_i) and from its
                // fluid neighbours' (kk)).
                vec_type gf = vec_type::zero();
                Scalar kk = Scalar( 0 );
                Scalar virial = Scalar( 0 ); // sum_j V_j x_ij . grad W_ij (local gamma)
                // Between phases of different rest density the viscous pair term is weighted
                // by 2 m_j / (m_i + m_j), so that m_i a_ij = -m_j a_ji (momentum conserved).
                const int pi = c.phase( i );
                const Scalar rho_i = c.rest_density( pi );
                const vec_type ni = curvature > Scalar( 0 ) ? c.normal( i ) : vec_type::zero();
                const Scalar theta_i = curvature > Scalar( 0 ) ? c.density( i ) : Scalar( 1 );
                c.fluid_rows.for_near_slots( i, [&]( const int k, const int j ) {
                    const vec_type d = xi - c.x( j );
                    const Scalar r = norm( d );
                    const vec_type g = c.w.gradient( d, r );
                    if ( c.cache_gradients )
                        c.fluid_grad( i, k ) = g;
                    gf += g * c.v0;
                    // Neighbour j moves under p_i by V0 grad W / rho0_j: with another rest
                    // density its share of the diagonal is rho0_i / rho0_j times that of i.
                    const Scalar rho_j = multiphase ? c.rest_density( c.phase( j ) ) : rho_i;
                    kk += squared_norm( g ) * ( c.v0 * c.v0 ) * ( rho_i / rho_j );
                    if ( local_gamma )
                        virial += dot( d, g ) * c.v0;
                    if ( visc > Scalar( 0 ) )
                    {
                        Scalar proj = dot( vi - c.v( j ), d ) / ( r * r + eps );
                        if ( multiphase )
                            proj *= Scalar( 2 ) * rho_j / ( rho_i + rho_j );
                        a += g * ( visc * proj );
                    }
                    if ( curvature > Scalar( 0 ) && c.phase( j ) == pi )
                        a += curvature_acceleration( curvature, ni, c.normal( j ), theta_i,
                                                     c.density( j ) );
                } );
                c.solid_rows.for_near_slots( i, [&]( const int k, const int b ) {
                    const vec_type d = xi - c.xb( b );
                    const Scalar r = norm( d );
                    const vec_type g = c.w.gradient( d, r );
                    if ( c.cache_gradients )
                        c.solid_grad( i, k ) = g;
                    gf += g * c.vb( b );
                    if ( local_gamma )
                        virial += dot( d, g ) * c.vb( b );
                    if ( visc_b > Scalar( 0 ) )
                        a += c.viscous_wall_term( g, d, r, vi, b, visc_b, eps );
                } );
                c.a_other( i ) = a;
                Scalar inv_g = inv_gamma;
                if ( local_gamma )
                {
                    inv_g = Scalar( 1 ) / pfsph::max( -virial / Scalar( Dim ), gamma_floor );
                    c.inv_gamma_i( i ) = inv_g;
                }
                c.diagonal( i ) = pfsph::max( dot( gf, gf ) + kk, kk_floor ) * inv_g / rho_i;
                if ( Force::enabled )
                {
                    if ( Filter::enabled )
                    {
                        mat_type cov;
                        const vec_type f = c.interaction_with_covariance( i, cov );
                        const mat_type t = filter_tensor( cov, s_min, eta );
                        c.filter( i ) = t;
                        c.a_int( i ) = t * f;
                    }
                    else
                        c.a_int( i ) = c.interaction( i, xi, c.x );
                }
                else
                    c.a_int( i ) = vec_type::zero();
            } );
        if ( c.extrapolate )
        {
            // Weights of the wall pressure extrapolation at the start positions (fixed during
            // the correction), gathered by each solid particle in the fluid's cell order:
            // 1 / sum_f W_bf and the hydrostatic part g . sum_f rho_f (x_b - x_f) W_bf over it.
            const auto weight = _pb_weight;
            const auto head = _pb_head;
            Kokkos::parallel_for(
                "pfsph::PcisphSolver::solid_pressure_weights", solid_range(),
                KOKKOS_LAMBDA( const int b ) PFSPH_INLINE_CALLS {
                    Scalar wsum = Scalar( 0 ), hsum = Scalar( 0 );
                    c.for_fluid_near( b, [&]( const int i, const vec_type& d, const Scalar ) {
                        const Scalar wib = c.w.value( norm( d ) );
                        wsum += wib;
                        hsum += -c.rest_density( c.phase( i ) ) * dot( c.gravity, d ) * wib;
                    } );
                    const Scalar inv = wsum > Scalar( 0 ) ? Scalar( 1 ) / wsum : Scalar( 0 );
                    weight( b ) = inv;
                    head( b ) = hsum * inv;
                } );
        }
    }

    //! True when the viscous wall term uses WallVelocity::extrapolated (and there is one).
    bool extrapolates_wall_velocity() const
    {
        return _config.wall_velocity == WallVelocity::extrapolated &&
               _config.boundary_viscosity > Scalar( 0 ) && _solid.count > 0;
    }

    //! WallVelocity::extrapolated: u_b = 2 v_b - sum_f v_f W_bf / sum_f W_bf over the fluid
    //! within h of each solid particle b (v_b its own velocity; u_b = v_b without fluid near),
    //! at the step's start, gathered by each solid particle in the fluid's cell order.
    void extrapolate_wall_velocity()
    {
        ScopedRegion region( "pfsph::PcisphSolver::extrapolate_wall_velocity" );
        const Context c = context();
        const bool moving = moves_solids();
        const auto own = _solid_velocity;
        const auto out = _wall_velocity;
        Kokkos::parallel_for(
            "pfsph::PcisphSolver::extrapolate_wall_velocity", solid_range(),
            KOKKOS_LAMBDA( const int b ) PFSPH_INLINE_CALLS {
                vec_type sum = vec_type::zero();
                Scalar weight = Scalar( 0 );
                c.for_fluid_near( b, [&]( const int i, const vec_type& d, const Scalar ) {
                    const Scalar w = c.w.value( norm( d ) );
                    weight += w;
                    sum += c.v( i ) * w;
                } );
                const vec_type vb = moving ? own( b ) : vec_type::zero();
                out( b ) =
                    weight > Scalar( 0 ) ? vb * Scalar( 2 ) - sum * ( Scalar( 1 ) / weight ) : vb;
            } );
    }

    //! x_pred = x + dt (v + dt a), a = a_other + a_pressure + a_int.
    void predict( Scalar dt )
    {
        const Context c = context();
        Kokkos::parallel_for(
            "pfsph::PcisphSolver::predict", fluid_range(), KOKKOS_LAMBDA( const int i ) {
                const vec_type a = c.acceleration( i );
                c.x_pred( i ) = c.x( i ) + ( c.v( i ) + a * dt ) * dt;
            } );
    }

    //! Density at the predicted positions and the pressure update
    //! p_i += omega (theta_i - 1) / (dt^2 D_i), p_i >= 0 (relaxed Jacobi with the exact
    //! per-particle diagonal D_i; omega = 0.5 is PCISPH's delta for a full neighbourhood);
    //! the interaction force at the predicted positions, in the same pass, when it is
    //! evaluated per iteration. Returns the mean relative compression.
    Scalar correct_density( Scalar dt )
    {
        reserve_loop_slots();
        launch_correct_density( dt, 0, Scalar( 0 ) );
        Kokkos::deep_copy( _loop_host, _loop );
        return _fluid.count > 0 ? _loop_host( 0, 0 ) / Scalar( _fluid.count ) : Scalar( 0 );
    }

    //! correct_density() of correction iteration `slot`, without waiting: the compression sum
    //! goes to slot (slot, 0) of the loop array; nothing is done when an earlier slot's
    //! largest |a_p|^2 exceeds `push_limit2` (> 0).
    void launch_correct_density( Scalar dt, const int slot, const Scalar push_limit2 )
    {
        const Context c = context();
        const Scalar self = c.v0 * c.w.value( Scalar( 0 ) );
        const Scalar gain = _relaxation / ( dt * dt );
        const bool per_iteration =
            Force::enabled && _config.evaluation == InteractionEvaluation::per_iteration;
        const loop_view loop = _loop;
        Kokkos::parallel_reduce(
            "pfsph::PcisphSolver::correct_density", fluid_range_ordered(),
            KOKKOS_LAMBDA( const int i, Scalar& err_sum ) PFSPH_INLINE_CALLS {
                if ( loop_limited( loop, slot, push_limit2 ) )
                    return;
                const vec_type xi = c.x_pred( i );
                Scalar theta = self;
                if ( per_iteration )
                {
                    vec_type f = c.template interaction_pass<true>( i, xi, c.x_pred, theta );
                    if ( Filter::enabled )
                        f = c.filter( i ) * f;
                    c.a_int( i ) = f;
                }
                else
                {
                    c.fluid_rows.for_near( i, [&]( const int j ) {
                        theta += c.v0 * c.w.value( norm( xi - c.x_pred( j ) ) );
                    } );
                    c.solid_rows.for_near( i, [&]( const int b ) {
                        theta += c.vb( b ) * c.w.value( norm( xi - c.xb( b ) ) );
                    } );
                }
                const Scalar err = theta - Scalar( 1 );
                c.density( i ) = theta;
                const Scalar d = c.diagonal( i );
                if ( d > Scalar( 0 ) )
                {
                    const Scalar p = c.p( i ) + gain * err / d;
                    c.p( i ) = p > Scalar( 0 ) ? p : Scalar( 0 );
                }
                err_sum += err > Scalar( 0 ) ? err : Scalar( 0 );
            },
            Kokkos::Sum<Scalar, memory_space>( loop_slot( slot, 0 ) ) );
        if ( c.extrapolate )
        {
            // The extrapolated solid pressure's sum_f p_f W_bf at the new pressures, weights at
            // the start positions (those of the pressure force), gathered by each solid
            // particle with fluid near it (1 / sum_f W_bf > 0) in the fluid's cell order.
            const auto sum = _pb_sum;
            const auto weight = _pb_weight;
            Kokkos::parallel_for(
                "pfsph::PcisphSolver::solid_pressure_sums", solid_range(),
                KOKKOS_LAMBDA( const int b ) PFSPH_INLINE_CALLS {
                    if ( loop_limited( loop, slot, push_limit2 ) )
                        return;
                    Scalar s = Scalar( 0 );
                    if ( weight( b ) > Scalar( 0 ) )
                        c.for_fluid_near( b, [&]( const int i, const vec_type& d, const Scalar ) {
                            s += c.p( i ) * c.w.value( norm( d ) );
                        } );
                    sum( b ) = s;
                } );
        }
    }

    //! Pressure acceleration (Eq. 4 in number-density form, Akinci boundary term) with kernel
    //! gradients at the step's start positions, so that the correction loop is a (projected,
    //! relaxed) Jacobi iteration on a fixed linear operator (with cache_kernel_gradients the
    //! gradients compute_non_pressure() stored: call it after update_neighbours() first). With
    //! `predict_dt` > 0 the same pass predicts x_pred = x + dt (v + dt a) for the next iteration
    //! (as predict() would). Returns the largest pressure acceleration.
    Scalar compute_pressure_acceleration( Scalar predict_dt = Scalar( 0 ) )
    {
        reserve_loop_slots();
        launch_pressure_acceleration( predict_dt, 0, Scalar( 0 ) );
        Kokkos::deep_copy( _loop_host, _loop );
        return _fluid.count > 0 ? kmath::sqrt( _loop_host( 0, 1 ) ) : Scalar( 0 );
    }

    //! compute_pressure_acceleration() of correction iteration `slot`, without waiting: the
    //! largest |a_p|^2 goes to slot (slot, 1); nothing is done when an earlier slot's exceeds
    //! `push_limit2` (> 0).
    void launch_pressure_acceleration( Scalar predict_dt, const int slot, const Scalar push_limit2 )
    {
        const Context c = context();
        const Scalar dt = predict_dt;
        const Scalar inv_gamma = Scalar( 1 ) / _gradient_normalisation;
        const bool local_gamma = _config.local_gradient_normalisation;
        const loop_view loop = _loop;
        Kokkos::parallel_reduce(
            "pfsph::PcisphSolver::compute_pressure_acceleration", fluid_range(),
            KOKKOS_LAMBDA( const int i, Scalar& most ) PFSPH_INLINE_CALLS {
                if ( loop_limited( loop, slot, push_limit2 ) )
                    return;
                const vec_type xi = c.x( i );
                const Scalar rho0 = c.rest_density( c.phase( i ) );
                const Scalar ti = c.density( i );
                const Scalar pi_ = c.p( i ) / ( ti * ti );
                vec_type sum = vec_type::zero();
                // Local normalisation: the pair term is multiplied by (1/gamma_i + 1/gamma_j) / 2,
                // which keeps it antisymmetric (momentum conserving).
                const Scalar inv_gi = local_gamma ? c.inv_gamma_i( i ) : inv_gamma;
                c.fluid_rows.for_near_slots( i, [&]( const int k, const int j ) {
                    const Scalar tj = c.density( j );
                    Scalar s = pi_ + c.p( j ) / ( tj * tj );
                    if ( local_gamma )
                        s *= Scalar( 0.5 ) * ( inv_gi + c.inv_gamma_i( j ) );
                    sum += c.start_gradient( c.fluid_grad, c.x, i, k, j, xi ) * s;
                } );
                vec_type a = sum * ( -c.v0 * ( local_gamma ? Scalar( 1 ) : inv_gamma ) / rho0 );
                // Akinci's boundary term carries p_i alone; with BoundaryPressure::extrapolated
                // the symmetric term adds the solid's own pressure p_b.
                vec_type sum_b = vec_type::zero();
                c.solid_rows.for_near_slots( i, [&]( const int k, const int b ) {
                    sum_b += c.wall_pressure_term( i, k, b, xi, pi_ );
                } );
                a += sum_b * c.wall_pressure_scale( pi_, inv_gi, rho0 );
                c.a_pressure( i ) = a;
                const Scalar a2 = squared_norm( a );
                most = a2 > most ? a2 : most;
                if ( dt > Scalar( 0 ) )
                    c.x_pred( i ) =
                        xi + ( c.v( i ) + ( c.a_other( i ) + a + c.a_int( i ) ) * dt ) * dt;
            },
            Kokkos::Max<Scalar, memory_space>( loop_slot( slot, 1 ) ) );
    }

    //! True when an iteration before `slot` stopped the correction (its largest |a_p|^2 in
    //! `loop` above `push_limit2`; a Max over no particle leaves the lowest value there).
    KOKKOS_INLINE_FUNCTION static bool loop_limited( const loop_view& loop, const int slot,
                                                     const Scalar push_limit2 )
    {
        for ( int s = 0; s < slot; ++s )
            if ( loop( s, 1 ) > push_limit2 )
                return true;
        return false;
    }

    //! Semi-implicit Euler: v += dt a, x += dt v (step() measures the motion afterwards).
    void integrate( Scalar dt )
    {
        const Context c = context();
        Kokkos::parallel_for(
            "pfsph::PcisphSolver::integrate", fluid_range(), KOKKOS_LAMBDA( const int i ) {
                const vec_type a = c.acceleration( i );
                const vec_type v = c.v( i ) + a * dt;
                c.v( i ) = v;
                c.x( i ) = c.x( i ) + v * dt;
            } );
    }

    //! Particle shifting (PcisphConfig::particle_shifting > 0) at the positions after
    //! integrate(), on the rows of this step's neighbour build; x_pred (free until the next
    //! step) holds the shifted positions, _v_shift the velocities. Surface test of
    //! surface_detection.hpp (beta 0.25 in 2D, 0.2 in 3D).
    void shift()
    {
        ParticleShifting<Scalar> s;
        s.coefficient = _config.particle_shifting;
        s.max_shift = Scalar( 0.1 ) * _config.spacing;
        s.surface_threshold = Dim == 2 ? Scalar( 0.25 ) : Scalar( 0.2 );
        s.velocity_correction = _config.shifting_velocity_correction;
        shift_particles<Dim>( _space, _fluid.x, _fluid.v, _fluid.count, _fluid_rows, _solid.x,
                              _solid.volume, _solid_rows, _w, _w_large, _v0, _h, s, _x_pred,
                              _v_shift );
    }

    //! Max speed, max total acceleration, the free-fall speed sqrt(2 |g| H) over the fluid's
    //! height H along gravity, and finiteness of the state.
    void measure_motion()
    {
        const Context c = context();
        const Scalar g = norm( _config.gravity );
        const vec_type up = g > Scalar( 0 ) ? _config.gravity * Scalar( -1 / g ) : vec_type::zero();
        Scalar v2 = Scalar( 0 ), a2 = Scalar( 0 ), top = Scalar( 0 ), bottom = Scalar( 0 );
        int bad = 0;
        Kokkos::parallel_reduce(
            "pfsph::PcisphSolver::measure_motion", fluid_range(),
            KOKKOS_LAMBDA( const int i, Scalar& vmax, Scalar& amax, Scalar& hmax, Scalar& hmin,
                           int& nonfinite ) {
                const Scalar s = squared_norm( c.v( i ) );
                const vec_type a = c.acceleration( i );
                const Scalar s_a = squared_norm( a );
                const Scalar height = dot( c.x( i ), up );
                if ( !is_finite( s ) || !is_finite( squared_norm( c.x( i ) ) ) )
                    nonfinite += 1;
                vmax = s > vmax ? s : vmax;
                amax = s_a > amax ? s_a : amax;
                hmax = height > hmax ? height : hmax;
                hmin = height < hmin ? height : hmin;
            },
            Kokkos::Max<Scalar>( v2 ), Kokkos::Max<Scalar>( a2 ), Kokkos::Max<Scalar>( top ),
            Kokkos::Min<Scalar>( bottom ), Kokkos::Sum<int>( bad ) );
        if ( _fluid.count == 0 ) // a Max reduction over nothing yields the lowest number
            v2 = a2 = top = bottom = Scalar( 0 );
        _max_speed = kmath::sqrt( v2 );
        _max_acceleration = kmath::sqrt( a2 );
        const Scalar fall = Scalar( 2 ) * g * ( top - bottom );
        _fall_speed = is_finite( fall ) && fall > Scalar( 0 ) ? kmath::sqrt( fall ) : Scalar( 0 );
        _state_finite = bad == 0;
    }

    //! V_b = 1 / sum_k W(x_b - x_k) over solid particles (Akinci et al. 2012, Eq. 4).
    void compute_solid_volumes()
    {
        auto xb = _solid.x;
        auto vb = _solid.volume;
        auto offsets = _solid_bins.offsets();
        const auto grid = _grid;
        const kernel_type w = _w;
        if ( _config.solid_volume == SolidVolume::rest )
        {
            Kokkos::deep_copy( vb, _v0 );
            return;
        }
        Kokkos::parallel_for(
            "pfsph::PcisphSolver::compute_solid_volumes", solid_range(),
            KOKKOS_LAMBDA( const int b ) {
                const vec_type xi = xb( b );
                Scalar sum = Scalar( 0 );
                grid.for_each_row( xi, offsets, [&]( const int begin, const int end ) {
                    for ( int k = begin; k < end; ++k )
                        sum += w.value( norm( xi - xb( k ) ) );
                } );
                vb( b ) = Scalar( 1 ) / sum;
            } );
    }

    // ---- access ----
    const config_type& config() const { return _config; }
    //! Whether the pressure passes read stored kernel gradients: the configuration's choice, or
    //! where it leaves it open, yes on host execution spaces and no on devices.
    bool caches_kernel_gradients() const
    {
        return _config.cache_kernel_gradients.value_or(
            Kokkos::SpaceAccessibility<Kokkos::HostSpace, memory_space>::accessible );
    }
    const std::vector<Phase>& phases() const { return _phases; }
    const CoefficientMatrix& coefficients() const { return _coefficients; }
    const fluid_type& fluid() const { return _fluid; }
    const solid_type& solid() const { return _solid; }
    //! Each solid particle's velocity (in solid()'s order) with solid_motions or
    //! floating_bodies; empty otherwise.
    const vector_view& solid_velocity() const { return _solid_velocity; }
    //! The floating bodies' states, in the order of PcisphConfig::floating_bodies.
    const std::vector<FloatingBodyState>& floating_bodies() const { return _bodies; }
    const rows_type& fluid_rows() const { return _fluid_rows; }
    const rows_type& solid_rows() const { return _solid_rows; }
    const vector_view& interaction_acceleration() const { return _a_int; }
    const vector_view& other_acceleration() const { return _a_other; }
    //! Akinci's normals of the last step (empty unless surface_area_minimisation > 0)
    const vector_view& normals() const { return _normal; }
    const matrix_view& filter_tensors() const { return _filter; }
    const kernel_type& kernel() const { return _w; }
    double time() const { return _time; }
    int removed_total() const { return _removed_total; }
    Scalar support() const { return _h; }            //!< h
    Scalar interaction_radius() const { return _H; } //!< k h (h when no interaction)
    Scalar rest_volume() const { return _v0; }       //!< V0
    //! max_k L(k)/K of the pressure update on the lattice, and the relaxation omega it implies
    double pressure_update_spectrum() const { return _jacobi_spectrum; }
    Scalar pressure_relaxation() const { return _relaxation; }
    //! gamma: the lattice normalisation of the pressure gradient
    Scalar gradient_normalisation() const { return _gradient_normalisation; }
    Scalar max_speed() const { return _max_speed; }
    //! Pair-force time-step bound s sqrt(dx / (N_H max(c m))) (s: pair_force_safety, 0.4 by
    //! default; 0 without a force): the pair forces are stiff springs that balance in the bulk,
    //! so the acceleration limit does not see them. N_H: lattice sites within H; c m: the
    //! largest c_ab m_b over fluid and solid partners (solids with V0). Same as
    //! interaction_time_step() of calibration.hpp.
    Scalar interaction_dt() const { return _interaction_dt; }
    const execution_space& space() const { return _space; }

    //! Per-stage timing: each stage is fenced and timed (costs a fence per stage on GPUs).
    void enable_timing( bool on ) { _timing = on; }
    const StageTimes& stage_times() const { return _times; }
    void reset_stage_times() { _times = StageTimes(); }

    //! Neighbour pairs currently listed: within h (fluid + solid) and within k h.
    std::pair<long long, long long> neighbour_pairs() const
    {
        auto fn = _fluid_rows.near, ff = _fluid_rows.far, sn = _solid_rows.near,
             sf = _solid_rows.far;
        long long near = 0, all = 0;
        Kokkos::parallel_reduce(
            "pfsph::PcisphSolver::neighbour_pairs", fluid_range(),
            KOKKOS_LAMBDA( const int i, long long& a, long long& b ) PFSPH_INLINE_CALLS {
                a += fn( i ) + sn( i );
                b += fn( i ) + ff( i ) + sn( i ) + sf( i );
            },
            Kokkos::Sum<long long>( near ), Kokkos::Sum<long long>( all ) );
        return { near, all };
    }

    //! Potential energy of the interaction forces, U = sum over fluid pairs i < j of
    //! c_ij m_i m_j Phi(r_ij) plus sum over fluid-solid pairs of c_ib m_i m_b Phi(r_ib), with
    //! Phi = Force::potential (the force is -grad U), at the current positions. With the
    //! kinetic energy, this is the mechanical energy that the pair forces exchange: the PCISPH
    //! pressure, a constraint on the density, does no work on motions that keep it. Zero
    //! without interaction forces. The pairs come from a binning of its own (the neighbour
    //! rows may be stale: before the first step, after set_particles or added particles),
    //! allocated on the first call, so a call costs a counting sort and one pass over the
    //! cells around each particle; fluid outside the domain (removed at the next sort) is left
    //! out.
    double interaction_energy() const
    {
        double energy = 0;
        if ( !Force::enabled || _fluid.count == 0 )
            return energy;
        // a binning of its own, made on the first call after set_particles and kept
        if ( _energy_bins.offsets().extent( 0 ) == 0 )
            _energy_bins = CellBinning<Dim, Scalar, execution_space>( _grid );
        _energy_bins.bin( _space, _fluid.x, _fluid.count );
        const auto perm = _energy_bins.permutation();
        const auto offsets = _energy_bins.offsets();
        const auto solid_offsets = _solid_bins.offsets();
        const bool solids = _solid.count > 0;
        const GridGeometry<Dim, Scalar> grid = _grid;
        const Context c = context();
        const Scalar H = _H;
        Kokkos::parallel_reduce(
            "pfsph::PcisphSolver::interaction_energy", fluid_range_ordered(),
            KOKKOS_LAMBDA( const int i, double& sum ) PFSPH_INLINE_CALLS {
                const vec_type xi = c.x( i );
                if ( grid.cell_of( xi ) == grid.cells )
                    return;
                const int pi = c.phase( i );
                // c_ij m_j Phi: fluid pairs are met from both ends (half each), solid pairs once
                double fluid = 0, solid = 0;
                grid.for_each_row( xi, offsets, [&]( const int begin, const int end ) {
                    for ( int k = begin; k < end; ++k )
                    {
                        const int j = perm( k );
                        const Scalar r = norm( xi - c.x( j ) );
                        if ( j != i && r < H )
                            fluid += double( c.fluid_coupling( pi, c.phase( j ) ) *
                                             Force::potential( r, H ) );
                    }
                } );
                if ( solids )
                    grid.for_each_row( xi, solid_offsets, [&]( const int begin, const int end ) {
                        for ( int b = begin; b < end; ++b )
                        {
                            const Scalar r = norm( xi - c.xb( b ) );
                            if ( r < H )
                                solid += double( c.solid_coupling( pi, c.phase_b( b ) ) *
                                                 c.vb( b ) * Force::potential( r, H ) );
                        }
                    } );
                sum += double( c.rest_density( pi ) * c.v0 ) * ( 0.5 * fluid + solid );
            },
            energy );
        return energy;
    }

    //! The launch range over the fluid particles. Dynamic scheduling (OpenMP; GPUs ignore it)
    //! balances the threads where the work per particle varies (wall neighbours, free surface):
    //! the 3D dam-break step at 10^5 particles on 2 threads took 4-14 % less, the 2D one did not
    //! change (docs/BENCHMARKS.md, sessions 11-12). Loops that sum floating-point values take
    //! `fluid_range_ordered()`.
    using fluid_policy = row_policy<execution_space>;
    fluid_policy fluid_range() const { return fluid_policy( _space, 0, _fluid.count ); }

    //! The fluid range split statically: a floating-point sum over it adds the same partial sums
    //! in the same order in every run (with dynamic chunks the grouping follows thread timing,
    //! and the density error's last bits would decide the iteration count differently).
    Kokkos::RangePolicy<execution_space> fluid_range_ordered() const
    {
        return Kokkos::RangePolicy<execution_space>( _space, 0, _fluid.count );
    }

    //! The solid particles' range, split statically (a reduction over it, the bodies' sums,
    //! then adds its partial sums in the same order in every run).
    Kokkos::RangePolicy<execution_space> solid_range() const
    {
        return Kokkos::RangePolicy<execution_space>( _space, 0, _solid.count );
    }

    Context context() const
    {
        Context c;
        c.w = _w;
        c.w_large = _w_large;
        c.h = _h;
        c.H = _H;
        c.v0 = _v0;
        c.gravity = _config.gravity;
        c.viscosity = _config.viscosity;
        c.boundary_viscosity = _config.boundary_viscosity;
        c.x = _fluid.x;
        c.v = _fluid.v;
        c.a_pressure = _fluid.a_pressure;
        c.p = _fluid.p;
        c.density = _fluid.density;
        c.diagonal = _diagonal;
        c.phase = _fluid.phase;
        c.x_pred = _x_pred;
        c.a_other = _a_other;
        c.a_int = _a_int;
        c.filter = _filter;
        c.xb = _solid.x;
        c.vb = _solid.volume;
        c.phase_b = _solid.phase;
        c.fluid_rows = _fluid_rows;
        c.solid_rows = _solid_rows;
        c.cache_gradients = caches_kernel_gradients();
        c.fluid_grad = _fluid_grad;
        c.solid_grad = _solid_grad;
        c.rest_density = _rest_density;
        c.extrapolate = _config.boundary_pressure == BoundaryPressure::extrapolated;
        c.pb_sum = _pb_sum;
        c.pb_weight = _pb_weight;
        c.pb_head = _pb_head;
        c.inv_gamma_i = _inv_gamma_i;
        c.fluid_coupling = _fluid_coupling;
        c.solid_coupling = _solid_coupling;
        c.normal = _normal;
        c.solid_velocities = moves_solids() || extrapolates_wall_velocity();
        c.solid_velocity = extrapolates_wall_velocity() ? _wall_velocity : _solid_velocity;
        c.grid = _grid;
        c.fluid_offsets = _fluid_bins.offsets();
        return c;
    }

  private:
    static bool all_finite( const vec_type& x )
    {
        for ( int d = 0; d < Dim; ++d )
            if ( !std::isfinite( double( x[d] ) ) )
                return false;
        return true;
    }

    //! Throws unless the fluid arrays have one length, finite values and fluid phase ids;
    //! `where` prefixes the messages ("set_particles: fluid", "add_fluid_particles:").
    void check_fluid_input( const std::string& where, const std::vector<vec_type>& x,
                            const std::vector<vec_type>& v, const std::vector<int>& phase ) const
    {
        const std::string head = "pfsph::PcisphSolver::" + where;
        if ( v.size() != x.size() || phase.size() != x.size() )
            throw std::invalid_argument( head + " arrays differ in length" );
        for ( std::size_t i = 0; i < x.size(); ++i )
            if ( !all_finite( x[i] ) || !all_finite( v[i] ) )
                throw std::invalid_argument( head + " particle " + std::to_string( i ) +
                                             " has a non-finite position or velocity" );
        const int np = static_cast<int>( _phases.size() );
        for ( std::size_t i = 0; i < x.size(); ++i )
            if ( phase[i] < 0 || phase[i] >= np || !_phases[phase[i]].fluid )
                throw std::invalid_argument( head + " particle " + std::to_string( i ) +
                                             " has phase id " + std::to_string( phase[i] ) +
                                             ", which is not a fluid phase" );
    }

    //! Copies the first `m` host particles to fluid slots [first, first + m), at rest density.
    void upload_fluid( const int first, const int m, const std::vector<vec_type>& x,
                       const std::vector<vec_type>& v, const std::vector<int>& phase )
    {
        const auto range = Kokkos::make_pair( first, first + m );
        auto xs = Kokkos::subview( _fluid.x, range );
        auto vs = Kokkos::subview( _fluid.v, range );
        auto ps = Kokkos::subview( _fluid.phase, range );
        auto xh = Kokkos::create_mirror_view( xs );
        auto vh = Kokkos::create_mirror_view( vs );
        auto ph = Kokkos::create_mirror_view( ps );
        for ( int i = 0; i < m; ++i )
        {
            xh( i ) = x[i];
            vh( i ) = v[i];
            ph( i ) = phase[i];
        }
        Kokkos::deep_copy( xs, xh );
        Kokkos::deep_copy( vs, vh );
        Kokkos::deep_copy( ps, ph );
        Kokkos::deep_copy( Kokkos::subview( _fluid.density, range ), Scalar( 1 ) );
    }

    //! The loop array holds a slot per allowed iteration (at least one).
    void reserve_loop_slots()
    {
        const int slots = _config.max_iterations > 1 ? _config.max_iterations : 1;
        if ( int( _loop.extent( 0 ) ) >= slots )
            return;
        _loop = loop_view( "pfsph::PcisphSolver::loop", slots );
        _loop_host = Kokkos::create_mirror_view( _loop );
    }

    //! Slot (s, k) of the loop array as the rank-0 result of a reduction.
    Kokkos::View<Scalar, memory_space> loop_slot( const int s, const int k ) const
    {
        return Kokkos::View<Scalar, memory_space>( _loop.data() + 2 * s + k );
    }

    template <class F>
    auto timed( double& slot, F&& f )
    {
        if ( !_timing )
            return f();
        _space.fence();
        const auto start = std::chrono::steady_clock::now();
        auto result = f();
        _space.fence();
        slot += std::chrono::duration<double>( std::chrono::steady_clock::now() - start ).count();
        return result;
    }

    //! The per-pair tables of the interaction force from _coefficients (through the host
    //! mirrors kept as members: set_coefficients may run every step) and its time-step bound.
    void upload_coefficients()
    {
        const int np = static_cast<int>( _phases.size() );
        for ( int a = 0; a < np; ++a )
            for ( int b = 0; b < np; ++b )
            {
                _fluid_coupling_host( a, b ) =
                    Scalar( _coefficients( a, b ) * _phases[b].rest_density * double( _v0 ) );
                _solid_coupling_host( a, b ) =
                    Scalar( _coefficients( a, b ) * _phases[a].rest_density );
            }
        Kokkos::deep_copy( _fluid_coupling, _fluid_coupling_host );
        Kokkos::deep_copy( _solid_coupling, _solid_coupling_host );
        _interaction_dt = Force::enabled ? interaction_time_bound() : Scalar( 0 );
    }

    //! The pair-force bound of interaction_dt(): s sqrt(dx / (n_H max c m)) (s: pair_force_safety),
    //! with the largest coupling of the host tables (c_ab m_b, c_aw rho_a V0) and n_H the lattice
    //! sites within H.
    Scalar interaction_time_bound() const
    {
        const int np = static_cast<int>( _phases.size() );
        double cm = 0;
        for ( int a = 0; a < np; ++a )
            for ( int b = 0; b < np; ++b )
                cm = std::max( { cm, double( _fluid_coupling_host( a, b ) ),
                                 double( _solid_coupling_host( a, b ) * _v0 ) } );
        if ( !( cm > 0 ) || _interaction_sites == 0 )
            return Scalar( 0 );
        return Scalar( double( _config.pair_force_safety ) *
                       std::sqrt( double( _config.spacing ) / ( _interaction_sites * cm ) ) );
    }

    //! V0 = 1 / sum_lattice W and K = |sum grad W|^2 + sum |grad W|^2 on a full lattice of
    //! spacing dx (the PCISPH prototype particle), and the relaxation of the pressure update.
    //!
    //! The correction p_i += omega err_i / D_i is a Jacobi iteration on the operator L that maps
    //! pressures to predicted density changes (pressure gradients at the start positions make
    //! L fixed during a step). On a lattice L is diagonal in Fourier space,
    //! L(k) = |sum_j sin(k.x_j) grad W(x_j)|^2 against the diagonal K; max_k L(k)/K is 2.15 (2D)
    //! and 2.82 (3D) for the cubic spline at h = 2 dx. Jacobi converges for omega < 2 / max:
    //! omega = min(0.5, 1.6 / max) (0.5 reproduces PCISPH's delta in the bulk). Measured: the
    //! unrelaxed update (omega = 1) diverges after a few tens of iterations.
    void compute_lattice_constants()
    {
        const double dx = double( _config.spacing );
        const int reach = static_cast<int>( double( _h ) / dx ) + 1;
        double sum_w = 0, sum_g2 = 0;
        double sum_g[Dim] = {};
        std::vector<std::array<double, Dim + 1>> grads; // lattice offset (units of dx), dW/dr / r
        const int kz = Dim == 3 ? reach : 0;
        for ( int a = -reach; a <= reach; ++a )
            for ( int b = -reach; b <= reach; ++b )
                for ( int e = -kz; e <= kz; ++e )
                {
                    vec_type d = vec_type::zero();
                    d[0] = Scalar( a * dx );
                    d[1] = Scalar( b * dx );
                    if ( Dim == 3 )
                        d[Dim - 1] = Scalar( e * dx );
                    const Scalar r = norm( d );
                    sum_w += double( _w.value( r ) );
                    const vec_type g = _w.gradient( d, r );
                    sum_g2 += double( squared_norm( g ) );
                    for ( int k = 0; k < Dim; ++k )
                        sum_g[k] += double( g[k] );
                    if ( r > Scalar( 0 ) && r < _h )
                    {
                        std::array<double, Dim + 1> entry{};
                        entry[0] = a;
                        entry[1] = b;
                        if ( Dim == 3 )
                            entry[2] = e;
                        entry[Dim] = double( _w.derivative( r ) / r ) * dx;
                        grads.push_back( entry );
                    }
                }
        double g2 = 0;
        for ( int k = 0; k < Dim; ++k )
            g2 += sum_g[k] * sum_g[k];
        _v0 = Scalar( 1.0 / sum_w );
        // Lattice gradient normalisation gamma = -(V0 / Dim) sum_j x_ij . grad W_ij: 1 in the
        // continuum, less on a discrete lattice (0.89 for the 2D cubic spline at h = 2 dx), so an
        // uncorrected pressure gradient needs pressures 1/gamma too high to carry gravity.
        // Pressure accelerations are divided by gamma; the stiffness is scaled to match.
        double virial = 0;
        for ( const auto& e : grads )
        {
            double r2 = 0;
            for ( int d = 0; d < Dim; ++d )
                r2 += e[d] * e[d];
            virial += r2 * e[Dim] * dx; // x_ij . grad W_ij = r dW/dr with r = |e| dx
        }
        _gradient_normalisation = Scalar( -double( _v0 ) * virial / Dim );
        _stiffness_sum = Scalar( g2 + sum_g2 );

        const int samples = Dim == 2 ? 64 : 24;
        double largest = 0;
        const int kmax3 = Dim == 3 ? samples : 0;
        for ( int i = 0; i <= samples; ++i )
            for ( int j = 0; j <= samples; ++j )
                for ( int l = 0; l <= kmax3; ++l )
                {
                    const double kv[3] = { pi<double> * i / samples, pi<double> * j / samples,
                                           pi<double> * l / samples };
                    double sv[Dim] = {};
                    for ( const auto& e : grads )
                    {
                        double phase = 0;
                        for ( int d = 0; d < Dim; ++d )
                            phase += kv[d] * e[d];
                        const double sp = std::sin( phase ) * e[Dim];
                        for ( int d = 0; d < Dim; ++d )
                            sv[d] += sp * e[d];
                    }
                    double l2 = 0;
                    for ( int d = 0; d < Dim; ++d )
                        l2 += sv[d] * sv[d];
                    largest = std::max( largest, l2 );
                }
        _jacobi_spectrum = largest / ( double( _stiffness_sum ) );
        _relaxation = Scalar( std::min( 0.5, 1.6 / _jacobi_spectrum ) );

        // lattice sites within the interaction radius, for interaction_time_bound()
        _interaction_sites = lattice_sites_within( Dim, double( _H ) / dx );
    }

    execution_space _space;
    config_type _config;
    std::vector<Phase> _phases;
    CoefficientMatrix _coefficients;
    Scalar _h = 0, _H = 0, _v0 = 0, _stiffness_sum = 0, _relaxation = 1;
    Scalar _gradient_normalisation = 1;
    Scalar _interaction_dt = 0; //!< pair-force time-step bound (0: none)
    double _jacobi_spectrum = 0;
    int _interaction_sites = 0; //!< lattice sites within H (compute_lattice_constants)
    kernel_type _w{}, _w_large{};
    GridGeometry<Dim, Scalar> _grid{};
    CellBinning<Dim, Scalar, execution_space> _fluid_bins, _solid_bins;
    //! interaction_energy()'s binning (a diagnostic of a const solver: mutable; empty until used)
    mutable CellBinning<Dim, Scalar, execution_space> _energy_bins;
    fluid_type _fluid, _fluid_buffer;
    solid_type _solid;
    solid_type _solid_buffer; //!< the re-sort's target (solid_motions; empty otherwise)
    //! solid_motions (empty otherwise): each solid particle's velocity, each phase's pose
    vector_view _solid_velocity;
    //! WallVelocity::extrapolated (empty otherwise): the mirrored velocity, the weights
    vector_view _wall_velocity;
    pose_view _poses;
    std::vector<FloatingBodyState> _bodies; //!< PcisphConfig::floating_bodies' states
    scalar_view _body_particle_mass; //!< per phase: a floating body's mass per particle, else 0
    scalar_view _body_friction;      //!< per phase: a floating body's friction coefficient, else 0
    Scalar _contact_coverage = 0;    //!< phi_c of measure_contact_loads (with bodies only)
    //! Per solid and contact surface (bodies only): the penalty kappa, the friction force, the
    //! surface's sum_s W, its leading normal; per solid: its outward normal and whether a body
    //! particle touches it this step.
    surface_scalars _contact_kappa;
    surface_vectors _contact_friction;
    surface_scalars _contact_weight;
    surface_vectors _contact_leader;
    surface_vectors _contact_stick;  //!< the friction springs' stretch (static friction)
    surface_vectors _contact_buffer; //!< for re-sorting the leaders and springs with the solids
    vector_view _contact_normal;
    index_view _contact_flag;
    load_view _body_load; //!< per solid: the fluid's force on it (bodies only)
    //! Per body: its fluid force and torque, contact force and torque (12 doubles); per phase:
    //! the body it is, or -1 (bodies only)
    std::vector<double> _body_sums; //!< per body: fluid force, torque, contact force, torque
    index_view _body_of_phase;
    typename pose_view::HostMirror _poses_host;
    std::vector<double> _motion_radius; //!< per motion: farthest particle from a rotation's pivot
    rows_type _fluid_rows, _solid_rows;
    gradient_table _fluid_grad, _solid_grad;
    vector_view _x_pred, _a_other, _a_int;
    vector_view _v_shift; //!< particle shifting scratch (empty when off)
    scalar_view _diagonal;
    matrix_view _filter;
    scalar_view _rest_density;
    scalar_view _pb_sum, _pb_weight, _pb_head; //!< BoundaryPressure::extrapolated
    scalar_view _inv_gamma_i;                  //!< local_gradient_normalisation
    vector_view _normal;                       //!< surface_area_minimisation
    table_view _fluid_coupling, _solid_coupling;
    typename table_view::HostMirror _fluid_coupling_host, _solid_coupling_host;
    //! Per correction iteration: compression sum (0) and largest |a_p|^2 (1), see step().
    loop_view _loop;
    typename loop_view::HostMirror _loop_host;
    double _time = 0;
    Scalar _max_speed = 0, _max_acceleration = 0;
    Scalar _fall_speed = 0; //!< sqrt(2 |g| H), H the fluid's extent along gravity
    bool _state_finite = true;
    bool _mixed_densities = false; //!< fluids of different rest density (viscosity weights)
    int _removed_total = 0;
    bool _timing = false;
    StageTimes _times;
};

} // namespace pfsph
