#pragma once
//! \file floating_body.hpp
//! A solid phase that the fluid moves (two-way coupling): a rigid body of its own density,
//! pushed by the pressure, viscous and pair forces its particles exert on the fluid (reversed),
//! by gravity and by contact with the other solids (a penalty on each body particle's kernel
//! coverage by the other solids, with Coulomb friction; PcisphSolver::measure_contact_loads).
//! Its mass and inertia come from its particles, each standing for a cell of the lattice
//! (spacing^Dim of the body's material): a body filled with particles is solid, a shell of
//! particles hollow (a hull of that material). The state is integrated on the host in double,
//! once per step, by semi-implicit Euler on the momentum and the angular momentum (the
//! orientation turned by the exact rotation of the new angular velocity over the step), with
//! the impulse of the step before's loads; the solver then places the body's particles as it
//! places prescribed motions (solid_motion.hpp). 2D bodies are 3D bodies in the plane z = 0,
//! turning about z.

#include <pfsph/solvers/solid_motion.hpp>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace pfsph
{

//! Which solid phase floats, the density of its material and how it starts moving.
struct FloatingBody
{
    using vec3 = Vec<3, double>;
    int phase = -1; //!< the solid phase (index into the solver's phase table)
    //! of the body's material, in the fluids' units (kg/m^Dim; the fluid's: neutrally buoyant)
    double density = 0;
    vec3 velocity{ { 0, 0, 0 } };         //!< of its centre of mass at the start, m/s (z = 0 in 2D)
    vec3 angular_velocity{ { 0, 0, 0 } }; //!< at the start, rad/s (2D: about z only)
    //! Coulomb friction coefficient of its particles' contacts with the other solids (0:
    //! frictionless; between two bodies each side's particles rub with their own coefficient,
    //! so the pair's is about the mean of the two)
    double friction = 0;

    //! Throws std::invalid_argument naming the invalid field.
    void validate() const
    {
        if ( phase < 0 )
            throw std::invalid_argument( "pfsph::FloatingBody: phase must be >= 0, got " +
                                         std::to_string( phase ) );
        if ( !( density > 0 ) || !std::isfinite( density ) )
            throw std::invalid_argument( "pfsph::FloatingBody (phase " + std::to_string( phase ) +
                                         "): density must be a positive number of kg/m^3" );
        if ( !( friction >= 0 ) || !std::isfinite( friction ) )
            throw std::invalid_argument( "pfsph::FloatingBody (phase " + std::to_string( phase ) +
                                         "): friction must be a number >= 0, got " +
                                         std::to_string( friction ) );
        for ( int d = 0; d < 3; ++d )
            if ( !std::isfinite( velocity[d] ) || !std::isfinite( angular_velocity[d] ) )
                throw std::invalid_argument( "pfsph::FloatingBody (phase " +
                                             std::to_string( phase ) +
                                             "): velocity and angular_velocity must be finite" );
    }
};

//! A floating body's state (host, double). Vectors have three components whatever the
//! dimension (z = 0 in 2D; angular velocity, torque and angular momentum along z only).
struct FloatingBodyState
{
    using vec3 = Vec<3, double>;
    using mat3 = Mat<3, double>;

    double mass = 0;         //!< kg (per metre of depth in 2D)
    int particles = 0;       //!< how many particles make it
    mat3 inertia_body{};     //!< about the centre of mass, at the initial orientation
    vec3 centre0{};          //!< the centre of mass at the start
    double radius = 0;       //!< the farthest particle from the centre of mass, m
    vec3 centre{};           //!< centre of mass, m
    vec3 velocity{};         //!< of the centre of mass, m/s
    mat3 rotation{};         //!< orientation: x = centre + rotation (x0 - centre0)
    vec3 angular_momentum{}; //!< about the centre of mass, kg m^2/s
    vec3 angular_velocity{}; //!< rad/s
    vec3 force{};            //!< of the fluid on the body over the last step (no gravity), N
    vec3 torque{};           //!< of the fluid about the centre of mass, N m
    vec3 contact_force{};    //!< of the other solids (contact) over the last step, N
    vec3 contact_torque{};   //!< of the other solids about the centre of mass, N m
    //! The step the loads acted on the fluid over, s: the body takes the same impulse (force
    //! times load_dt) in its next advance(), so the exchange conserves momentum whatever the
    //! next step's length.
    double load_dt = 0;

    //! The body made of particles at `x0` (the rows of a Dim-vector list), each of mass
    //! `density * cell_volume`, a cube (square) of side `spacing` (its own inertia included).
    template <class Points>
    static FloatingBodyState from_particles( const Points& x0, const int dim, const double density,
                                             const double spacing )
    {
        FloatingBodyState s;
        const double cell = std::pow( spacing, dim );
        const double m = density * cell;
        const std::size_t n = x0.size();
        s.mass = m * double( n );
        s.particles = static_cast<int>( n );
        s.centre0 = vec3::zero();
        for ( const auto& p : x0 )
            s.centre0 += lift( p, dim ) * ( 1.0 / double( n ) );
        mat3 inertia = mat3::zero();
        double far = 0;
        for ( const auto& p : x0 )
        {
            const vec3 r = lift( p, dim ) - s.centre0;
            const double r2 = squared_norm( r );
            far = std::fmax( far, std::sqrt( r2 ) );
            for ( int a = 0; a < 3; ++a )
                for ( int b = 0; b < 3; ++b )
                    inertia( a, b ) += m * ( ( a == b ? r2 : 0.0 ) - r[a] * r[b] );
        }
        // Each particle's own cell: m spacing^2 / 6 about any axis through its centre.
        for ( int a = 0; a < 3; ++a )
            inertia( a, a ) += s.mass * spacing * spacing / 6;
        s.inertia_body = inertia;
        s.radius = far + 0.5 * spacing;
        s.centre = s.centre0;
        s.velocity = s.angular_momentum = s.angular_velocity = vec3::zero();
        s.force = s.torque = s.contact_force = s.contact_torque = vec3::zero();
        s.rotation = mat3::identity();
        return s;
    }

    //! The body of `spec` made of particles at `x0`, moving as `spec` starts it.
    template <class Points>
    static FloatingBodyState start( const FloatingBody& spec, const Points& x0, const int dim,
                                    const double spacing )
    {
        FloatingBodyState s = from_particles( x0, dim, spec.density, spacing );
        s.velocity = spec.velocity;
        s.angular_velocity = spec.angular_velocity;
        s.angular_momentum = s.inertia_body * spec.angular_velocity;
        return s;
    }

    //! One step of dt: the impulse of the last step's loads (fluid and contact, times load_dt),
    //! then gravity `g` (3 components) over dt; semi-implicit Euler.
    void advance( const vec3& g, const double dt )
    {
        velocity += ( force + contact_force ) * ( load_dt / mass ) + g * dt;
        centre += velocity * dt;
        angular_momentum += ( torque + contact_torque ) * load_dt;
        angular_velocity = solve( world_inertia(), angular_momentum );
        rotation = multiply( rodrigues( angular_velocity * dt ), rotation );
        angular_velocity = solve( world_inertia(), angular_momentum );
    }

    //! The upper bound of a particle's speed: |v| + |omega| radius.
    double max_speed() const { return norm( velocity ) + norm( angular_velocity ) * radius; }

    //! The angle turned about z (2D), rad in (-pi, pi].
    double angle() const { return std::atan2( rotation( 1, 0 ), rotation( 0, 0 ) ); }

    //! The pose for the solver's kernels.
    template <int Dim, class Scalar>
    RigidPose<Dim, Scalar> pose() const
    {
        RigidPose<Dim, Scalar> q;
        const vec3 shift = centre - rotation * centre0;
        const double w[3] = { angular_velocity[0], angular_velocity[1], angular_velocity[2] };
        const double k[3][3] = { { 0, -w[2], w[1] }, { w[2], 0, -w[0] }, { -w[1], w[0], 0 } };
        for ( int a = 0; a < Dim; ++a )
        {
            for ( int b = 0; b < Dim; ++b )
            {
                q.rotation( a, b ) = Scalar( rotation( a, b ) );
                q.spin( a, b ) = Scalar( k[a][b] );
            }
            q.offset[a] = Scalar( shift[a] );
            q.centre[a] = Scalar( centre[a] );
            q.velocity[a] = Scalar( velocity[a] );
        }
        q.moving = 1;
        return q;
    }

    template <class P>
    static vec3 lift( const P& p, const int dim )
    {
        vec3 v = vec3::zero();
        for ( int d = 0; d < dim; ++d )
            v[d] = double( p[d] );
        return v;
    }

  private:
    mat3 world_inertia() const
    {
        mat3 rt = mat3::zero();
        for ( int a = 0; a < 3; ++a )
            for ( int b = 0; b < 3; ++b )
                rt( a, b ) = rotation( b, a );
        return multiply( multiply( rotation, inertia_body ), rt );
    }

    static mat3 multiply( const mat3& a, const mat3& b )
    {
        mat3 c = mat3::zero();
        for ( int i = 0; i < 3; ++i )
            for ( int j = 0; j < 3; ++j )
                for ( int k = 0; k < 3; ++k )
                    c( i, j ) += a( i, k ) * b( k, j );
        return c;
    }

    //! m^-1 y by Cramer's rule (m symmetric positive definite: the inertia of a body).
    static vec3 solve( const mat3& m, const vec3& y )
    {
        const auto det3 = []( const mat3& a ) {
            return a( 0, 0 ) * ( a( 1, 1 ) * a( 2, 2 ) - a( 1, 2 ) * a( 2, 1 ) ) -
                   a( 0, 1 ) * ( a( 1, 0 ) * a( 2, 2 ) - a( 1, 2 ) * a( 2, 0 ) ) +
                   a( 0, 2 ) * ( a( 1, 0 ) * a( 2, 1 ) - a( 1, 1 ) * a( 2, 0 ) );
        };
        const double d = det3( m );
        vec3 x = vec3::zero();
        for ( int c = 0; c < 3; ++c )
        {
            mat3 mc = m;
            for ( int r = 0; r < 3; ++r )
                mc( r, c ) = y[r];
            x[c] = det3( mc ) / d;
        }
        return x;
    }

    //! The rotation by the vector `phi` (angle |phi| about phi / |phi|).
    static mat3 rodrigues( const vec3& phi )
    {
        const double angle = norm( phi );
        mat3 r = mat3::identity();
        if ( !( angle > 0 ) )
            return r;
        const vec3 u = phi * ( 1.0 / angle );
        const double k[3][3] = { { 0, -u[2], u[1] }, { u[2], 0, -u[0] }, { -u[1], u[0], 0 } };
        const double s = std::sin( angle ), c = 1 - std::cos( angle );
        for ( int a = 0; a < 3; ++a )
            for ( int b = 0; b < 3; ++b )
            {
                double k2 = 0;
                for ( int j = 0; j < 3; ++j )
                    k2 += k[a][j] * k[j][b];
                r( a, b ) += s * k[a][b] + c * k2;
            }
        return r;
    }
};

} // namespace pfsph
