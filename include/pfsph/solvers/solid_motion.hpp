#pragma once
//! \file solid_motion.hpp
//! Prescribed (kinematic) rigid motion of a solid phase, whatever the fluid does: a particle
//! that starts at x0 is at x(t) = p + s(t) + R(t) (x0 - p), with a translation s(t) and a
//! rotation R(t) by the angle theta(t) about an axis through the pivot p. A motion either
//! translates (a gate lifted out of a dam-break tank, a piston wave maker, a plate dragged
//! under a fluid layer) or rotates (a spinning cylinder or paddle, a flap wave maker rocking
//! about its hinge). The fluid sees the moving particles' positions (density, pressure, pair
//! forces) and their velocities s'(t) + theta'(t) K (x - p - s(t)) (the viscous wall term, so a
//! no-slip wall drags the fluid along); K is the cross-product matrix of the unit axis.

#include <pfsph/core/compat.hpp>
#include <pfsph/core/vec.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace pfsph
{

//! A solid phase's place and velocity field at one time, for kernels: a particle that started
//! at x0 is at offset + rotation x0 and moves at velocity + spin (x - centre).
template <int Dim, class Scalar>
struct RigidPose
{
    Mat<Dim, Scalar> rotation, spin;
    Vec<Dim, Scalar> offset, centre, velocity;
    int moving; //!< 0: a static phase (the rest is unused)

    static RigidPose at_rest()
    {
        RigidPose p;
        p.rotation = Mat<Dim, Scalar>::identity();
        p.spin = Mat<Dim, Scalar>::zero();
        p.offset = p.centre = p.velocity = Vec<Dim, Scalar>::zero();
        p.moving = 0;
        return p;
    }
};

//! \tparam Dim spatial dimension \tparam Scalar float or double
template <int Dim, class Scalar>
struct SolidMotion
{
    using vec_type = Vec<Dim, Scalar>;
    using mat_type = Mat<Dim, Scalar>;
    using axis_type = Vec<3, double>;

    enum class Kind
    {
        //! translation from rest at `start`, constant acceleration for `ramp` seconds up to
        //! `velocity`, then constant velocity until it has travelled `distance` (then at rest)
        linear,
        //! translation s(t) = r(t) amplitude sin(2 pi (t - start) / period) for t > start, r
        //! growing linearly from 0 to 1 over `ramp` seconds (1 at once when ramp = 0)
        oscillation,
        //! rotation about the axis through `pivot`: from rest at `start`, constant angular
        //! acceleration for `ramp` seconds up to `angular_velocity`, then steady until it has
        //! turned by `angle` (then at rest)
        rotation,
        //! rotation theta(t) = r(t) angle sin(2 pi (t - start) / period) about the axis through
        //! `pivot` (a flap wave maker hinged at `pivot`), r as for `oscillation`
        rocking
    };

    int phase = -1; //!< the solid phase that moves (index into the solver's phase table)
    Kind kind = Kind::linear;
    double start = 0;                     //!< s
    vec_type velocity = vec_type::zero(); //!< linear: final velocity, m/s
    //! seconds to reach `velocity` / `angular_velocity` or the full amplitude / angle
    double ramp = 0;
    //! linear: m travelled before it stops; infinite: never (particles that leave the
    //! neighbour grid then drop out of the search; a finite distance makes the grid cover it)
    double distance = std::numeric_limits<double>::infinity();
    vec_type amplitude = vec_type::zero(); //!< oscillation, m
    double period = 1;                     //!< oscillation and rocking, s
    vec_type pivot = vec_type::zero();     //!< rotation and rocking: a point of the axis, m
    //! rotation and rocking: the axis (right-hand rule; need not be unit length). In 2D the
    //! motion turns the x-y plane and the axis is +z (counter-clockwise) or -z.
    axis_type axis{ { 0, 0, 1 } };
    double angular_velocity = 0; //!< rotation: final angular velocity about `axis`, rad/s
    //! rotation: radians turned before it stops (infinite: never); rocking: amplitude, rad
    double angle = std::numeric_limits<double>::infinity();

    static SolidMotion lifted( int phase, const vec_type& velocity, double distance,
                               double ramp = 0, double start = 0 )
    {
        SolidMotion m;
        m.phase = phase;
        m.kind = Kind::linear;
        m.velocity = velocity;
        m.distance = distance;
        m.ramp = ramp;
        m.start = start;
        return m;
    }

    static SolidMotion oscillating( int phase, const vec_type& amplitude, double period,
                                    double start = 0, double ramp = 0 )
    {
        SolidMotion m;
        m.ramp = ramp;
        m.phase = phase;
        m.kind = Kind::oscillation;
        m.amplitude = amplitude;
        m.period = period;
        m.start = start;
        return m;
    }

    static SolidMotion rotating( int phase, const vec_type& pivot, double angular_velocity,
                                 double angle = std::numeric_limits<double>::infinity(),
                                 double ramp = 0, double start = 0,
                                 const axis_type& axis = axis_type{ { 0, 0, 1 } } )
    {
        SolidMotion m = turning( phase, Kind::rotation, pivot, angle, ramp, start, axis );
        m.angular_velocity = angular_velocity;
        return m;
    }

    static SolidMotion rocking( int phase, const vec_type& pivot, double angle, double period,
                                double start = 0, double ramp = 0,
                                const axis_type& axis = axis_type{ { 0, 0, 1 } } )
    {
        SolidMotion m = turning( phase, Kind::rocking, pivot, angle, ramp, start, axis );
        m.period = period;
        return m;
    }

    //! True for the kinds that rotate (rotation, rocking).
    bool rotates() const { return kind == Kind::rotation || kind == Kind::rocking; }

    //! Throws std::invalid_argument naming the first invalid parameter.
    void validate() const
    {
        auto fail = [this]( const std::string& what ) {
            throw std::invalid_argument( "pfsph::SolidMotion (phase " + std::to_string( phase ) +
                                         "): " + what );
        };
        if ( !std::isfinite( start ) )
            fail( "start must be finite" );
        for ( int d = 0; d < Dim; ++d )
            if ( !std::isfinite( double( velocity[d] ) ) ||
                 !std::isfinite( double( amplitude[d] ) ) || !std::isfinite( double( pivot[d] ) ) )
                fail( "velocity, amplitude and pivot must be finite" );
        if ( !( ramp >= 0 ) || !std::isfinite( ramp ) )
            fail( "ramp must be a finite number of seconds >= 0" );
        if ( kind == Kind::linear && !( distance > 0 ) )
            fail( "distance must be > 0 (infinite: no stop)" );
        if ( ( kind == Kind::oscillation || kind == Kind::rocking ) &&
             ( !( period > 0 ) || !std::isfinite( period ) ) )
            fail( "period must be a positive number of seconds" );
        if ( !rotates() )
            return;
        const double n = axis_length();
        if ( !( n > 0 ) || !std::isfinite( n ) )
            fail( "axis must be a finite, non-zero vector" );
        if ( Dim == 2 && ( axis[0] != 0 || axis[1] != 0 ) )
            fail( "axis must be along z in 2D (+z counter-clockwise, -z clockwise)" );
        if ( kind == Kind::rotation )
        {
            if ( !std::isfinite( angular_velocity ) )
                fail( "angular_velocity must be finite" );
            if ( !( angle > 0 ) )
                fail( "angle must be > 0 radians (infinite: no stop)" );
        }
        else if ( !( angle >= 0 ) || !std::isfinite( angle ) )
            fail( "angle (the rocking amplitude) must be a finite number of radians >= 0" );
    }

    //! s(t): the translation (zero for the rotating kinds).
    vec_type displacement( double t ) const
    {
        return translation_base() * Scalar( travel( t ).value );
    }

    //! s'(t)
    vec_type velocity_at( double t ) const
    {
        return translation_base() * Scalar( travel( t ).rate );
    }

    //! theta(t), rad about `axis` (zero for the translating kinds).
    double angle_at( double t ) const { return turn( t ).value; }

    //! theta'(t), rad/s
    double angular_velocity_at( double t ) const { return turn( t ).rate; }

    //! R(t) = I + sin(theta) K + (1 - cos(theta)) K^2 (Rodrigues; the identity when the
    //! motion translates), evaluated in double.
    mat_type rotation_at( double t ) const
    {
        const double theta = angle_at( t );
        return combine( 1, std::sin( theta ), 1 - std::cos( theta ) );
    }

    //! theta'(t) K: the velocity of a point is s'(t) + theta'(t) K (x - p - s(t)).
    mat_type spin_at( double t ) const { return combine( 0, angular_velocity_at( t ), 0 ); }

    //! Where the particle that started at x0 is at time t.
    vec_type position( const vec_type& x0, double t ) const
    {
        return pivot + displacement( t ) + rotation_at( t ) * ( x0 - pivot );
    }

    //! The velocity at time t of the particle that started at x0.
    vec_type point_velocity( const vec_type& x0, double t ) const
    {
        return velocity_at( t ) + spin_at( t ) * ( rotation_at( t ) * ( x0 - pivot ) );
    }

    //! The pose at time t (offset p + s(t) - R(t) p, centre p + s(t); translations have p = 0
    //! and R = I, so their particles move by exactly s(t)).
    RigidPose<Dim, Scalar> pose( double t ) const
    {
        RigidPose<Dim, Scalar> q;
        q.rotation = rotation_at( t );
        q.spin = spin_at( t );
        q.centre = pivot + displacement( t );
        q.offset = q.centre - q.rotation * pivot;
        q.velocity = velocity_at( t );
        q.moving = 1;
        return q;
    }

    //! An upper bound over all t of the speed of a particle within `radius` of the pivot
    //! (the largest value for ramp = 0; the translating kinds ignore `radius`).
    double max_speed( double radius = 0 ) const
    {
        const double growth = ramp > 0 ? 1 / ramp : 0;
        switch ( kind )
        {
            case Kind::linear:
                return double( norm( velocity ) );
            case Kind::oscillation:
                return double( norm( amplitude ) ) * ( omega() + growth );
            case Kind::rotation:
                return std::fabs( angular_velocity ) * radius;
            case Kind::rocking:
            default:
                return angle * ( omega() + growth ) * radius;
        }
    }

    //! Componentwise bounds lo <= x(t) <= hi over all t of the particle that started at x0:
    //! along the path of a translation (its start only for a linear motion that never stops,
    //! whose path has no end to cover); along the arc of a rotation that turns by less than a
    //! full turn (the arc's points sampled every pi/32 at most, the box padded by the sagitta
    //! between samples), the ball about the pivot otherwise.
    void sweep( const vec_type& x0, vec_type& lo, vec_type& hi ) const
    {
        if ( rotates() )
        {
            const double r = double( norm( x0 - pivot ) );
            const double end = angular_velocity < 0 ? -angle : angle;
            const double from = kind == Kind::rocking ? -angle : std::fmin( 0.0, end );
            const double to = kind == Kind::rocking ? angle : std::fmax( 0.0, end );
            if ( !(to - from < 2 * pi<double>))
            {
                for ( int d = 0; d < Dim; ++d )
                {
                    lo[d] = Scalar( double( pivot[d] ) - r );
                    hi[d] = Scalar( double( pivot[d] ) + r );
                }
                return;
            }
            const int samples =
                1 + static_cast<int>( std::ceil( ( to - from ) * 32 / pi<double> ) );
            const double step = ( to - from ) / ( samples - 1 > 0 ? samples - 1 : 1 );
            const double pad = r * ( 1 - std::cos( 0.5 * step ) ) + 1e-6 * r;
            for ( int d = 0; d < Dim; ++d )
            {
                lo[d] = Scalar( std::numeric_limits<double>::infinity() );
                hi[d] = Scalar( -std::numeric_limits<double>::infinity() );
            }
            for ( int k = 0; k < samples; ++k )
            {
                const double theta = from + k * step;
                const vec_type x =
                    pivot + combine( 1, std::sin( theta ), 1 - std::cos( theta ) ) * ( x0 - pivot );
                for ( int d = 0; d < Dim; ++d )
                {
                    lo[d] = Scalar( std::fmin( double( lo[d] ), double( x[d] ) - pad ) );
                    hi[d] = Scalar( std::fmax( double( hi[d] ), double( x[d] ) + pad ) );
                }
            }
            return;
        }
        const double v = double( norm( velocity ) );
        for ( int d = 0; d < Dim; ++d )
        {
            double reach = 0;
            if ( kind == Kind::oscillation )
                reach = std::fabs( double( amplitude[d] ) );
            else if ( v > 0 && std::isfinite( distance ) )
                reach = double( velocity[d] ) / v * distance;
            const double a = kind == Kind::oscillation ? -reach : std::fmin( reach, 0.0 );
            const double b = kind == Kind::oscillation ? reach : std::fmax( reach, 0.0 );
            lo[d] = x0[d] + Scalar( a );
            hi[d] = x0[d] + Scalar( b );
        }
    }

  private:
    //! The fields the two rotating kinds share.
    static SolidMotion turning( int phase, Kind kind, const vec_type& pivot, double angle,
                                double ramp, double start, const axis_type& axis )
    {
        SolidMotion m;
        m.phase = phase;
        m.kind = kind;
        m.pivot = pivot;
        m.angle = angle;
        m.ramp = ramp;
        m.start = start;
        m.axis = axis;
        return m;
    }

    //! A scalar coordinate of the motion and its time derivative.
    struct Profile
    {
        double value, rate;
    };

    //! s(t) = translation_base() travel(t).value, s'(t) the same with .rate.
    vec_type translation_base() const
    {
        return kind == Kind::oscillation ? amplitude
               : kind == Kind::linear    ? velocity
                                         : vec_type::zero();
    }

    //! The translation's coordinate: the sine of an oscillation, the path of a linear motion
    //! in units of its speed (zero for a linear motion at rest and for the rotating kinds).
    Profile travel( double t ) const
    {
        if ( kind == Kind::oscillation )
            return sine( t );
        const double v = double( norm( velocity ) );
        if ( kind != Kind::linear || v == 0 )
            return { 0, 0 };
        const Profile q = path( t, v, distance );
        return { q.value / v, q.rate / v };
    }

    //! theta(t) and theta'(t) (zero for the translating kinds).
    Profile turn( double t ) const
    {
        if ( kind == Kind::rocking )
        {
            const Profile q = sine( t );
            return { angle * q.value, angle * q.rate };
        }
        if ( kind != Kind::rotation )
            return { 0, 0 };
        const Profile q = path( t, std::fabs( angular_velocity ), angle );
        return { std::copysign( q.value, angular_velocity ),
                 std::copysign( q.rate, angular_velocity ) };
    }

    double omega() const { return 2 * pi<double> / period; }

    double axis_length() const
    {
        return std::sqrt( axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2] );
    }

    //! From rest at `start`, a ramp of `ramp` s up to `rate`, then steady until `stop`.
    Profile path( double t, double rate, double stop ) const
    {
        const double tau = t - start;
        if ( tau <= 0 || rate == 0 )
            return { 0, 0 };
        const bool ramping = ramp > 0 && tau < ramp;
        const double done = ramping ? 0.5 * rate * tau * tau / ramp : rate * ( tau - 0.5 * ramp );
        if ( done >= stop )
            return { stop, 0 };
        return { done, ramping ? rate * tau / ramp : rate };
    }

    //! r(tau) sin(omega tau), the envelope r growing from 0 to 1 over `ramp` s.
    Profile sine( double t ) const
    {
        const double tau = t - start;
        if ( tau <= 0 )
            return { 0, 0 };
        const bool ramping = ramp > 0 && tau < ramp;
        const double r = ramping ? tau / ramp : 1, growth = ramping ? 1 / ramp : 0;
        const double s = std::sin( omega() * tau ), c = std::cos( omega() * tau );
        return { r * s, r * omega() * c + growth * s };
    }

    //! a I + b K + c K^2 in double, then rounded to Scalar; K = 0 for the translating kinds.
    mat_type combine( double a, double b, double c ) const
    {
        double k[3][3] = {};
        if ( rotates() )
        {
            const double n = axis_length();
            const double x = axis[0] / n, y = axis[1] / n, z = axis[2] / n;
            const double kk[3][3] = { { 0, -z, y }, { z, 0, -x }, { -y, x, 0 } };
            for ( int r = 0; r < 3; ++r )
                for ( int col = 0; col < 3; ++col )
                    k[r][col] = kk[r][col];
        }
        // In 2D the plane's block of K (x, y) is all there is: K^2 = -I there.
        mat_type m = mat_type::zero();
        for ( int r = 0; r < Dim; ++r )
            for ( int col = 0; col < Dim; ++col )
            {
                double k2 = 0;
                for ( int j = 0; j < Dim; ++j )
                    k2 += k[r][j] * k[j][col];
                m( r, col ) = Scalar( ( r == col ? a : 0.0 ) + b * k[r][col] + c * k2 );
            }
        return m;
    }
};

} // namespace pfsph
