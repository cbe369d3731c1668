#pragma once
//! \file calibration.hpp
//! From physical targets (surface tension, interfacial tension, contact angle) to interaction
//! coefficients c_ab and back (paper Section 4.1, Eqs. 13-21, as corrected in MODEL.md).
//!
//! Convention. The solver's pair force on particle i from j is (interaction_force.hpp)
//!   F_ij = c_ab m_i m_j f(r) x_ij / r,    f dimensionless, f(0) = 1, support H = k h,
//! so the pairwise strength of Eq. (13) is s_ab = c_ab m_a m_b. Every particle has the rest
//! volume V0 (number density n = 1/V0 for all phases) and mass m_a = rho_a V0, hence
//!   cbar_ab = n_a n_b s_ab = rho_a rho_b c_ab                                     (Eq. 14)
//!   sigma_ab = lambda (cbar_aa + cbar_bb - 2 cbar_ab)                              (Eq. 13)
//! and against void sigma_a = lambda rho_a^2 c_aa: V0 and dx cancel except through H.
//! lambda has units of length^(Dim+2) (m^4 in 2D, m^5 in 3D); c has units N/kg^2 (force per
//! mass squared). In 2D densities are per area (kg/m^2) and sigma is a force (N).
//!
//! Mean field (uniform density n, sharp interface, pair correlation 1): separating two
//! half-spaces creates two surfaces; the work per area is 2 sigma, which gives
//!   2D: lambda = -(1/3)    int_0^H r^3 f(r) dr = lambda_hat H^4
//!   3D: lambda = -(pi/8)   int_0^H r^4 f(r) dr = lambda_hat H^5
//! (the 3D form is Kirkwood-Buff's). Cosine: lambda_hat = 0.0475678 (2D), 0.0423574 (3D);
//! Akinci: 0.0245536 (2D), 0.0187425 (3D). mean_field_lambda_unit() evaluates the integrals by
//! adaptive quadrature for any force functor, so a new shape needs no new algebra.
//!
//! Measured. The particle system is neither uniform nor sharp: the lambda a Laplace test
//! measures differs from the mean field by a ratio that depends on the dimension, the force,
//! k, h/dx and the drop size R/H, not on dx itself (the problem is scale-free at fixed k and
//! h/dx, the SPH kernel). The ratios measured by examples/2d/laplace.cpp and
//! examples/3d/laplace.cpp at the default k and h = 2 dx (cubic spline), and at the settings
//! listed there, are in measured_lambda_table (with the R/H range and the scatter);
//! SurfaceTensionModel uses the measured lambda where (kernel, k, h/dx) match an entry and
//! otherwise falls back to mean field times the ratio measured for that dimension and force at
//! the default k, h = 2 dx, cubic spline (documented, not validated).
//!
//! Adhesion. A solid particle b acts on fluid particle i of phase a with c_ab rho_a V_b
//! (pcisph.hpp): the wall's pairwise strength is c_wa m_a (rho_a V_b). The constants below
//! assume the wall the examples and tests build: a half-space of solid particles on the
//! fluid's lattice (number density n_w = 1/V0), at least 3 layers (deeper than H = k h minus
//! one spacing for the default k and h = 2 dx, so the wall acts as a half-space), with
//! SolidVolume::rest (V_b = V0). Then n_w V_b = 1 and cbar_wa = rho_a^2 c_wa. For other walls
//! (one layer with Akinci volumes) pass the wall factor n_w V_b * (wall lambda / fluid lambda)
//! through `wall_factor`; it is 1 for the wall above.
//!
//! Contact angle of fluid a on wall w surrounded by fluid b (Young with mean-field tensions;
//! MODEL.md: the paper's Eq. 18 has cbar_aa and cbar_bb swapped):
//!   cos theta = (cbar_bb - cbar_aa + 2 cbar_wa - 2 cbar_wb) / (cbar_aa + cbar_bb - 2 cbar_ab)
//! with b void (Eq. 21): cos theta = 2 cbar_wa / cbar_aa - 1 = 2 c_wa / c_aa - 1.

#include <pfsph/kernels/cubic_spline.hpp>
#include <pfsph/kernels/wendland.hpp>
#include <pfsph/models/coefficients.hpp>
#include <pfsph/models/interaction_force.hpp>

#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace pfsph
{

//! The interaction force shapes the calibration knows by name (runtime twin of the functors).
enum class ForceShape
{
    cosine, //!< CosineForce, paper Eq. (6)
    akinci  //!< AkinciForce, Akinci et al. 2013
};

inline const char* to_string( ForceShape s )
{
    return s == ForceShape::cosine ? "cosine" : "akinci";
}

//! The ForceShape whose to_string is id (the scene files' interaction.force); throws
//! std::invalid_argument naming id otherwise.
namespace detail
{
//! The shape among `shapes` whose to_string is id; throws naming id and the choices otherwise.
template <class Shape>
Shape shape_from_id( const std::string& id, std::initializer_list<Shape> shapes, const char* what )
{
    std::string expected;
    for ( Shape s : shapes )
    {
        if ( id == to_string( s ) )
            return s;
        expected += ( expected.empty() ? "\"" : " | \"" ) + std::string( to_string( s ) ) + "\"";
    }
    throw std::invalid_argument( "pfsph: unknown " + std::string( what ) + " \"" + id +
                                 "\" (expected " + expected + ")" );
}
} // namespace detail

inline ForceShape force_shape_from_id( const std::string& id )
{
    return detail::shape_from_id( id, { ForceShape::cosine, ForceShape::akinci }, "force shape" );
}

//! ForceShape of a force functor (compile-time error for shapes without one).
template <class Force>
struct force_shape_of;
template <>
struct force_shape_of<CosineForce>
{
    static constexpr ForceShape value = ForceShape::cosine;
};
template <>
struct force_shape_of<AkinciForce>
{
    static constexpr ForceShape value = ForceShape::akinci;
};

//! The SPH kernels the measured calibration knows by name (runtime twin of the kernel classes):
//! the measured lambda depends on the kernel through the PCISPH pressure that balances the
//! cohesion.
enum class KernelShape
{
    cubic_spline, //!< CubicSpline
    wendland_c2   //!< WendlandC2
};

inline const char* to_string( KernelShape s )
{
    return s == KernelShape::cubic_spline ? "cubic_spline" : "wendland_c2";
}

//! The KernelShape whose to_string is id (the scene files' kernel); throws
//! std::invalid_argument naming id otherwise.
inline KernelShape kernel_shape_from_id( const std::string& id )
{
    return detail::shape_from_id( id, { KernelShape::cubic_spline, KernelShape::wendland_c2 },
                                  "kernel" );
}

//! KernelShape of a kernel class template (compile-time error for kernels without one).
template <template <int, class> class Kernel>
struct kernel_shape_of;
template <>
struct kernel_shape_of<CubicSpline>
{
    static constexpr KernelShape value = KernelShape::cubic_spline;
};
template <>
struct kernel_shape_of<WendlandC2>
{
    static constexpr KernelShape value = KernelShape::wendland_c2;
};

namespace detail
{
[[noreturn]] inline void calibration_error( const std::string& what )
{
    throw std::invalid_argument( "pfsph calibration: " + what );
}

inline void require_dim( int dim )
{
    if ( dim != 2 && dim != 3 )
        calibration_error( "dimension must be 2 or 3, got " + std::to_string( dim ) );
}

inline void require_positive( double v, const char* name )
{
    if ( !std::isfinite( v ) || !( v > 0.0 ) )
    {
        std::ostringstream s;
        s << name << " must be a positive finite number, got " << v;
        calibration_error( s.str() );
    }
}

inline void require_non_negative( double v, const char* name )
{
    if ( !std::isfinite( v ) || v < 0.0 )
    {
        std::ostringstream s;
        s << name << " must be a finite number >= 0, got " << v;
        calibration_error( s.str() );
    }
}

//! cos(theta) of a contact angle in degrees; throws unless theta lies in (0, 180).
inline double contact_angle_cos( double theta_degrees )
{
    if ( !std::isfinite( theta_degrees ) || !( theta_degrees > 0.0 && theta_degrees < 180.0 ) )
    {
        std::ostringstream m;
        m << "contact angle must lie in (0, 180) degrees, got " << theta_degrees;
        calibration_error( m.str() );
    }
    return std::cos( theta_degrees * pi<double> / 180.0 );
}

//! The angle in degrees of a cosine, clamped to [-1, 1].
inline double degrees_of_cos( double c )
{
    return std::acos( c < -1.0 ? -1.0 : ( c > 1.0 ? 1.0 : c ) ) * 180.0 / pi<double>;
}

//! Adaptive Simpson on [a, b] to absolute tolerance `tol`.
template <class F>
double adaptive_simpson( const F& f, double a, double b, double fa, double fm, double fb,
                         double whole, double tol, int depth )
{
    const double m = 0.5 * ( a + b );
    const double lm = 0.5 * ( a + m ), rm = 0.5 * ( m + b );
    const double flm = f( lm ), frm = f( rm );
    const double left = ( m - a ) / 6.0 * ( fa + 4.0 * flm + fm );
    const double right = ( b - m ) / 6.0 * ( fm + 4.0 * frm + fb );
    const double delta = left + right - whole;
    if ( depth <= 0 || std::fabs( delta ) <= 15.0 * tol )
        return left + right + delta / 15.0;
    return adaptive_simpson( f, a, m, fa, flm, fm, left, 0.5 * tol, depth - 1 ) +
           adaptive_simpson( f, m, b, fm, frm, fb, right, 0.5 * tol, depth - 1 );
}

//! int_a^b f over 64 equal panels, each adaptive (kinks at panel edges such as H/2 are exact).
template <class F>
double integrate( const F& f, double a, double b, double tol = 1e-14 )
{
    const int panels = 64;
    double sum = 0.0;
    for ( int p = 0; p < panels; ++p )
    {
        const double x0 = a + ( b - a ) * p / panels, x1 = a + ( b - a ) * ( p + 1 ) / panels;
        const double f0 = f( x0 ), f1 = f( x1 ), fm = f( 0.5 * ( x0 + x1 ) );
        const double whole = ( x1 - x0 ) / 6.0 * ( f0 + 4.0 * fm + f1 );
        sum += adaptive_simpson( f, x0, x1, f0, fm, f1, whole, tol / panels, 40 );
    }
    return sum;
}
} // namespace detail

//! Mean-field lambda / H^(Dim+2) for the force functor `Force` (any type with a static
//! `shape(r, H)`), by adaptive quadrature of the moment integrals above (H = 1).
template <class Force>
double mean_field_lambda_unit( int dim )
{
    detail::require_dim( dim );
    const int power = dim + 1;
    const double moment = detail::integrate(
        [power]( double q ) { return std::pow( q, power ) * Force::shape( q, 1.0 ); }, 0.0, 1.0 );
    return dim == 2 ? -moment / 3.0 : -pi<double> * moment / 8.0;
}

//! Mean-field lambda / H^(Dim+2) of a named shape.
inline double mean_field_lambda_unit( int dim, ForceShape shape )
{
    return shape == ForceShape::cosine ? mean_field_lambda_unit<CosineForce>( dim )
                                       : mean_field_lambda_unit<AkinciForce>( dim );
}

//! Mean-field lambda (length^(Dim+2)) for support H = k h.
inline double mean_field_lambda( int dim, ForceShape shape, double H )
{
    detail::require_positive( H, "the interaction radius H = k h" );
    return mean_field_lambda_unit( dim, shape ) * std::pow( H, dim + 2 );
}

//! How a measured ratio was taken from the Laplace drops (docs/PAIRWISE_FORCE.md 3, 6g).
enum class LambdaFit
{
    drop_mean, //!< mean over the drops of the per-drop sigma_L = p_mech R / (Dim - 1)
    slope      //!< slope of p_mech against kappa over the drops (VALIDATION.md item 4)
};

//! One measured calibration constant: lambda = ratio * mean_field, at interaction radius
//! factor k and support h = h_over_dx * dx, SPH kernel `kernel`, PCISPH, per_iteration.
//! The drops: squares (cubes) of R/H in [r_over_H_min, r_over_H_max] relaxed in void, p_mech
//! the interior mechanical pressure (SPH pressure pairs + cohesion virial, no bulk offset).
//! With LambdaFit::drop_mean, ratio is the mean of the per-drop estimates sigma_L = p_mech R /
//! (Dim - 1) / sigma_designed and spread their relative standard deviation; with
//! LambdaFit::slope, ratio is the slope of p_mech against kappa (the line with intercept) over
//! sigma_designed and spread the rms relative residual of the drops about that line. The
//! relaxed particle arrangement, which depends on a drop's history, moves sigma_L by about the
//! spread (the drops are soft solids at small strain, see the docs).
struct MeasuredLambda
{
    int dim;
    ForceShape shape;
    double k;            //!< interaction_radius_factor of the measurement
    double h_over_dx;    //!< support_factor of the measurement
    double lambda_unit;  //!< measured lambda / H^(Dim+2)
    double ratio;        //!< measured / mean field
    double spread;       //!< relative standard deviation of the ratio over the drops
    double r_over_H_min; //!< smallest drop used, R / H
    double r_over_H_max; //!< largest drop used
    KernelShape kernel = KernelShape::cubic_spline; //!< SPH kernel of the measurement
    LambdaFit fit = LambdaFit::drop_mean;           //!< how ratio was taken from the drops
};

//! Measured with examples/2d/laplace.cpp --calibrate and examples/3d/laplace.cpp --calibrate
//! (c designed from the mean field, per_iteration, Oh = 0.1, tolerance 0.01). k: the default
//! (80/30)^(1/Dim). 3D: only drops up to R/H = 4.9 (R = 13.6 dx, 10648 particles) fit the
//! machine; 2D shows that such small drops are softer than large ones (R/H = 5: 0.71 against
//! 0.97 for R/H = 7 to 14), so the 3D entries hold for drops of that size, not beyond
//! (the 3D cosine entry, checked at R/H 3.6, 4.9 and 6.9: slope 1.014 of the design).
//! The softest setting measured, Akinci with Wendland C2 at h = 3 dx, k = 2 (2D; R/H 5, 7.07,
//! 10 run to 8 capillary times): slope-fitted, and checked: c designed with it gives a slope
//! 0.989 of the designed sigma over those drops, but 0.934 with a drop at R/H 14.1 added
//! (docs/PAIRWISE_FORCE.md 6g): valid for R/H 5-10.
inline constexpr MeasuredLambda measured_lambda_table[] = {
    { 2, ForceShape::cosine, 1.632993161855452, 2.0, 0.046331, 0.974, 0.13, 7.07, 14.17 },
    { 2, ForceShape::akinci, 1.632993161855452, 2.0, 0.022970, 0.9355, 0.21, 7.08, 10.02 },
    { 3, ForceShape::cosine, 1.3867225487012693, 2.0, 0.017367, 0.410, 0.10, 4.92, 4.92 },
    { 3, ForceShape::akinci, 1.3867225487012693, 2.0, 0.003486, 0.186, 0.20, 4.92, 4.92 },
    { 2, ForceShape::akinci, 2.0, 3.0, 0.026680, 1.0866, 0.013, 4.98, 9.97,
      KernelShape::wendland_c2, LambdaFit::slope },
};

//! The default-k, h = 2 dx, cubic-spline entry of (dim, shape): the fall-back ratio.
inline bool is_default_entry( const MeasuredLambda& e )
{
    return e.kernel == KernelShape::cubic_spline && e.h_over_dx == 2.0 &&
           std::fabs( e.k - std::pow( 80.0 / 30.0, 1.0 / e.dim ) ) < 1e-9;
}

//! Where a lambda came from.
enum class LambdaSource
{
    measured,         //!< a table entry with this kernel, k and h/dx
    mean_field_ratio, //!< mean field times the ratio measured at the default k, h = 2 dx, cubic
    mean_field,       //!< pure mean field (requested explicitly)
    given             //!< a ratio the caller measured (SurfaceTensionModel::with_ratio)
};

namespace detail
{
//! The entry of a measured table for (dim, shape, k, h/dx, kernel), or nullptr; k and h/dx
//! match within 1e-6.
template <class Entry, std::size_t N>
const Entry* find_setting( const Entry ( &table )[N], int dim, ForceShape shape, double k,
                           double h_over_dx, KernelShape kernel )
{
    for ( const Entry& e : table )
        if ( e.dim == dim && e.shape == shape && e.kernel == kernel &&
             std::fabs( e.k - k ) < 1e-6 * e.k &&
             std::fabs( e.h_over_dx - h_over_dx ) < 1e-6 * e.h_over_dx )
            return &e;
    return nullptr;
}
} // namespace detail

//! The table entry for (dim, shape, k, h/dx, kernel), or nullptr. k and h/dx match within 1e-6.
inline const MeasuredLambda* find_measured_lambda( int dim, ForceShape shape, double k,
                                                   double h_over_dx,
                                                   KernelShape kernel = KernelShape::cubic_spline )
{
    return detail::find_setting( measured_lambda_table, dim, shape, k, h_over_dx, kernel );
}

//! The measured ratio for (dim, shape) at the default k, h = 2 dx, cubic spline (used as the
//! fall-back factor).
inline double measured_ratio( int dim, ForceShape shape )
{
    for ( const MeasuredLambda& e : measured_lambda_table )
        if ( e.dim == dim && e.shape == shape && is_default_entry( e ) )
            return e.ratio;
    return 1.0;
}

//! A setting's measured map from the adhesion ratio c_wa / c_aa to the static contact angle of
//! a drop of fluid a in void on the lattice wall of the file comment (on the fluid's lattice,
//! max(3, ceil(H / dx)) layers, SolidVolume::rest), no gravity. Measured with
//! examples/2d/contact_angle.cpp (a square of n x n particles, c_aa from the lambda table,
//! 12 capillary times at Oh = 0.1, the angle of a circle fitted to the outline above y = H:
//! the macroscopic angle, away from the layers the wall potential shapes). Points in increasing
//! ratio; SurfaceTensionModel closes the map with the mean-field ends (ratio 0: 180 degrees;
//! ratio 1: 0 degrees, the wall acting as the fluid itself) and interpolates cos(theta)
//! linearly in the ratio between points.
struct MeasuredContactAngles
{
    int dim;
    ForceShape shape;
    double k;         //!< interaction_radius_factor of the measurement
    double h_over_dx; //!< support_factor of the measurement
    KernelShape kernel;
    double r0_over_H; //!< radius of the free drop R0 = n dx / sqrt(pi) over H
    int points;
    double ratio[12]; //!< c_wa / c_aa, increasing
    double theta[12]; //!< measured angle (degrees) at ratio[i], decreasing
};

//! docs/PAIRWISE_FORCE.md 6h: Akinci with Wendland C2, h = 3 dx, k = 2 (the setting of the
//! slope-fitted lambda entry), n = 72 (R0 / H = 6.8).
inline constexpr MeasuredContactAngles measured_contact_angle_table[] = {
    { 2,
      ForceShape::akinci,
      2.0,
      3.0,
      KernelShape::wendland_c2,
      6.77,
      9,
      { 0.0669873, 0.1034, 0.25, 0.278, 0.5, 0.7035, 0.75, 0.904, 0.9330127 },
      { 160.29, 150.47, 124.42, 120.29, 89.26, 59.62, 52.26, 28.71, 22.76 } },
};

//! The measured contact-angle map for (dim, shape, k, h/dx, kernel), or nullptr.
inline const MeasuredContactAngles*
find_measured_contact_angles( int dim, ForceShape shape, double k, double h_over_dx,
                              KernelShape kernel = KernelShape::cubic_spline )
{
    return detail::find_setting( measured_contact_angle_table, dim, shape, k, h_over_dx, kernel );
}

//! Where a contact-angle design came from.
enum class ContactAngleSource
{
    measured,  //!< measured_contact_angle_table has this setting
    mean_field //!< Eq. (21): c_wa / c_aa = (1 + cos theta) / 2
};

//! The surface-tension calibration of one setup: dimension, force shape, lattice spacing dx,
//! support h = support_factor dx and interaction radius H = k h, SPH kernel (for the measured
//! table; the mean field does not depend on it). Host-side, cheap to build.
//! \see Yang et al. 2017 Section 4.1; docs/PAIRWISE_FORCE.md
class SurfaceTensionModel
{
  public:
    //! \param k interaction_radius_factor, > 1 (the solver's requirement); exactly 0 selects
    //!        the default (80/30)^(1/dim)
    //! \param source LambdaSource::mean_field forces the uncorrected mean field; otherwise the
    //!        measured table (or its ratio) is used
    //! \param kernel the solver's SPH kernel (kernel_shape_of<Kernel>::value)
    SurfaceTensionModel( int dim, ForceShape shape, double spacing, double k = 0.0,
                         double support_factor = 2.0, bool use_mean_field = false,
                         KernelShape kernel = KernelShape::cubic_spline )
        : _dim( dim ),
          _shape( shape ),
          _kernel( kernel ),
          _spacing( spacing ),
          _support_factor( support_factor )
    {
        detail::require_dim( dim );
        detail::require_positive( spacing, "the particle spacing dx" );
        detail::require_positive( support_factor, "support_factor (h / dx)" );
        if ( !( support_factor > 1.0 ) )
            detail::calibration_error( "support_factor (h / dx) must be > 1" );
        _k = k == 0.0 ? std::pow( 80.0 / 30.0, 1.0 / dim ) : k;
        if ( !std::isfinite( _k ) || !( _k > 1.0 ) )
        {
            std::ostringstream s;
            s << "the interaction radius factor k must be > 1 (the solver requires it), got " << k;
            detail::calibration_error( s.str() );
        }
        _H = _k * support_factor * spacing;
        _mean_field = mean_field_lambda( dim, shape, _H );
        const MeasuredLambda* entry =
            find_measured_lambda( dim, shape, _k, support_factor, kernel );
        if ( use_mean_field )
        {
            _ratio = 1.0;
            _source = LambdaSource::mean_field;
        }
        else if ( entry )
        {
            _ratio = entry->ratio;
            _source = LambdaSource::measured;
        }
        else
        {
            _ratio = measured_ratio( dim, shape );
            _source = LambdaSource::mean_field_ratio;
        }
        _lambda = _ratio * _mean_field;
        _angles = find_measured_contact_angles( dim, shape, _k, support_factor, kernel );
        if ( !( _lambda > 0.0 ) )
            detail::calibration_error( std::string( "force shape " ) + to_string( shape ) +
                                       " gives no net cohesion (lambda <= 0)" );
    }

    //! The same setup with lambda = ratio * mean field, for a calibration the caller measured
    //! (a Laplace fit at a setting the table lacks, a candidate before it is shipped).
    SurfaceTensionModel with_ratio( double ratio ) const
    {
        if ( !std::isfinite( ratio ) || !( ratio > 0.0 ) )
        {
            std::ostringstream s;
            s << "the lambda ratio (measured / mean field) must be finite and > 0, got " << ratio;
            detail::calibration_error( s.str() );
        }
        SurfaceTensionModel m = *this;
        m._ratio = ratio;
        m._lambda = ratio * _mean_field;
        m._source = LambdaSource::given;
        return m;
    }

    int dim() const { return _dim; }
    ForceShape shape() const { return _shape; }
    KernelShape kernel() const { return _kernel; }
    double spacing() const { return _spacing; }
    double k() const { return _k; }
    double support_factor() const { return _support_factor; }
    double interaction_radius() const { return _H; }  //!< H = k h
    double lambda() const { return _lambda; }         //!< sigma = lambda (cbar_aa + ...)
    double mean_field() const { return _mean_field; } //!< mean-field lambda at this H
    double ratio() const { return _ratio; }           //!< lambda / mean field
    LambdaSource source() const { return _source; }
    ContactAngleSource contact_angle_source() const
    {
        return _angles ? ContactAngleSource::measured : ContactAngleSource::mean_field;
    }

    //! c_wa / c_aa giving the contact angle theta (degrees, in (0, 180)) of fluid a in void on
    //! the lattice wall: this setting's measured map where the table has one, else Eq. (21).
    double adhesion_ratio_for( double theta_degrees ) const
    {
        const double target = detail::contact_angle_cos( theta_degrees );
        return _angles ? along_map( target, 1 ) : 0.5 * ( 1.0 + target );
    }

    //! The contact angle (degrees) of fluid a in void on the lattice wall for c_wa / c_aa =
    //! ratio in [0, 1]: the inverse of adhesion_ratio_for.
    double contact_angle_for( double ratio ) const
    {
        if ( !std::isfinite( ratio ) || ratio < 0.0 || ratio > 1.0 )
        {
            std::ostringstream m;
            m << "the adhesion ratio c_wa / c_aa must lie in [0, 1] for a contact angle, got "
              << ratio;
            detail::calibration_error( m.str() );
        }
        return detail::degrees_of_cos( _angles ? along_map( ratio, 0 ) : 2.0 * ratio - 1.0 );
    }

    //! c_aa giving surface tension sigma of fluid a (rest density rho_a) against void.
    double cohesion_for( double sigma, double rho_a ) const
    {
        detail::require_positive( sigma, "the surface tension sigma" );
        detail::require_positive( rho_a, "the rest density" );
        return sigma / ( _lambda * rho_a * rho_a );
    }

    //! sigma of fluid a against void for coefficient c_aa.
    double surface_tension( double c_aa, double rho_a ) const
    {
        detail::require_non_negative( c_aa, "the cohesion coefficient c_aa" );
        detail::require_positive( rho_a, "the rest density" );
        return _lambda * rho_a * rho_a * c_aa;
    }

    //! Interfacial tension between fluids a and b, Eq. (13): lambda (cbar_aa + cbar_bb - 2
    //! cbar_ab).
    double interfacial_tension( double c_aa, double rho_a, double c_bb, double rho_b,
                                double c_ab ) const
    {
        detail::require_non_negative( c_aa, "c_aa" );
        detail::require_non_negative( c_bb, "c_bb" );
        detail::require_non_negative( c_ab, "c_ab" );
        detail::require_positive( rho_a, "rho_a" );
        detail::require_positive( rho_b, "rho_b" );
        return _lambda *
               ( rho_a * rho_a * c_aa + rho_b * rho_b * c_bb - 2.0 * rho_a * rho_b * c_ab );
    }

    //! c_ab for a target interfacial tension sigma_ab given c_aa, c_bb (Eq. 13 solved for
    //! c_ab). Needs 0 < sigma_ab <= sigma_a + sigma_b (c_ab >= 0); larger targets need
    //! repulsion between the fluids, which non-negative coefficients cannot give.
    double interfacial_coefficient( double sigma_ab, double c_aa, double rho_a, double c_bb,
                                    double rho_b ) const
    {
        detail::require_positive( sigma_ab, "the interfacial tension sigma_ab" );
        const double sum = interfacial_tension( c_aa, rho_a, c_bb, rho_b, 0.0 );
        if ( sigma_ab > sum * ( 1.0 + 1e-12 ) )
        {
            std::ostringstream s;
            s << "interfacial tension " << sigma_ab << " exceeds sigma_a + sigma_b = " << sum
              << ": it would need c_ab < 0";
            detail::calibration_error( s.str() );
        }
        const double c = ( sum - sigma_ab ) / ( 2.0 * _lambda * rho_a * rho_b );
        return c > 0.0 ? c : 0.0;
    }

    //! The coefficient matrix for fluids with surface tensions `sigma[a]` against void and
    //! interfacial tensions `sigma_ab` (row-major fluids x fluids, diagonal ignored), no solids.
    CoefficientMatrix fluid_coefficients( const std::vector<double>& rho,
                                          const std::vector<double>& sigma,
                                          const std::vector<double>& sigma_ab = {} ) const
    {
        const int n = static_cast<int>( rho.size() );
        if ( n == 0 || sigma.size() != rho.size() )
            detail::calibration_error( "need one surface tension per fluid" );
        if ( !sigma_ab.empty() && sigma_ab.size() != rho.size() * rho.size() )
            detail::calibration_error( "sigma_ab must be fluids x fluids" );
        CoefficientMatrix c( n );
        for ( int a = 0; a < n; ++a )
            c.set( a, a, cohesion_for( sigma[a], rho[a] ) );
        for ( int a = 0; a < n; ++a )
            for ( int b = a + 1; b < n; ++b )
            {
                const double s = sigma_ab.empty() ? sigma[a] + sigma[b] : sigma_ab[a * n + b];
                c.set( a, b, interfacial_coefficient( s, c( a, a ), rho[a], c( b, b ), rho[b] ) );
            }
        return c;
    }

  private:
    //! Coordinate `which` (0: c_wa / c_aa, 1: cos theta) of node i of the measured map closed
    //! by its mean-field ends: (0, -1), the measured points, (1, 1).
    double map_node( int i, int which ) const
    {
        if ( i == 0 )
            return which == 0 ? 0.0 : -1.0;
        if ( i > _angles->points )
            return 1.0;
        return which == 0 ? _angles->ratio[i - 1]
                          : std::cos( _angles->theta[i - 1] * pi<double> / 180.0 );
    }

    //! The map, piecewise linear between nodes, read from coordinate `from` to the other one.
    double along_map( double value, int from ) const
    {
        const int to = 1 - from, last = _angles->points + 1;
        int i = 1;
        while ( i < last && value > map_node( i, from ) )
            ++i;
        const double t =
            ( value - map_node( i - 1, from ) ) / ( map_node( i, from ) - map_node( i - 1, from ) );
        return map_node( i - 1, to ) + t * ( map_node( i, to ) - map_node( i - 1, to ) );
    }

    int _dim;
    ForceShape _shape;
    KernelShape _kernel;
    double _spacing, _support_factor, _k = 0, _H = 0;
    double _mean_field = 0, _ratio = 1, _lambda = 0;
    LambdaSource _source = LambdaSource::measured;
    const MeasuredContactAngles* _angles = nullptr;
};

// ---- the two directions as free functions ---------------------------------------------------

//! c_aa for surface tension sigma (fluid of rest density rho against void). k = 0: default.
inline double coefficients_for_surface_tension( double sigma, double rest_density, double dx,
                                                int dim, ForceShape shape, double k = 0.0,
                                                double support_factor = 2.0,
                                                KernelShape kernel = KernelShape::cubic_spline )
{
    return SurfaceTensionModel( dim, shape, dx, k, support_factor, false, kernel )
        .cohesion_for( sigma, rest_density );
}

//! sigma of a fluid with cohesion c_aa against void.
inline double surface_tension_for( double c_aa, double rest_density, double dx, int dim,
                                   ForceShape shape, double k = 0.0, double support_factor = 2.0,
                                   KernelShape kernel = KernelShape::cubic_spline )
{
    return SurfaceTensionModel( dim, shape, dx, k, support_factor, false, kernel )
        .surface_tension( c_aa, rest_density );
}

// ---- time step -------------------------------------------------------------------------------

//! Lattice sites within distance H of a site (excluding it), spacing dx: N_H of the time step.
inline int lattice_neighbours( int dim, double H_over_dx )
{
    detail::require_dim( dim );
    detail::require_positive( H_over_dx, "H / dx" );
    return lattice_sites_within( dim, H_over_dx );
}

//! Largest time step the pair forces allow: dt <= safety sqrt(dx / (N_H c m)), c the largest
//! coefficient, m = rho dx^Dim the largest particle mass, N_H the lattice neighbours within
//! H = k h. Pair forces are stiff springs that balance in the bulk, so the net acceleration
//! the solver's CFL limit watches stays small while they act; this bound is separate.
//! Measured (2D drop, cosine, default k, h = 2 dx; docs/PAIRWISE_FORCE.md): safety 0.4
//! (= 0.15 sqrt(rho dx^3 / sigma)) keeps the spurious velocities below 0.06 sqrt(sigma/(rho R));
//! 0.8 lets the surface layer slide at ~0.5 sqrt(sigma/(rho R)); 1.8 blows up.
inline double interaction_time_step( double c_max, double rho_max, double dx, int dim,
                                     double k = 0.0, double support_factor = 2.0,
                                     double safety = 0.4 )
{
    detail::require_positive( c_max, "the largest coefficient" );
    detail::require_positive( rho_max, "the rest density" );
    detail::require_positive( dx, "the particle spacing dx" );
    detail::require_positive( safety, "safety" );
    detail::require_dim( dim );
    const double kk = k == 0.0 ? std::pow( 80.0 / 30.0, 1.0 / dim ) : k;
    if ( !std::isfinite( kk ) || !( kk > 1.0 ) )
        detail::calibration_error( "the interaction radius factor k must be > 1" );
    const int n = lattice_neighbours( dim, kk * support_factor );
    const double m = rho_max * std::pow( dx, dim );
    return safety * std::sqrt( dx / ( n * c_max * m ) );
}

// ---- contact angles (Eqs. 18, 21); lambda cancels ------------------------------------------

//! Fluids and wall of one contact-angle problem: fluid a on wall w, surrounded by fluid b
//! (rho_b = 0 or all b coefficients 0: void). wall_factor: n_w V_b (wall lambda / fluid
//! lambda), 1 for the half-space lattice wall with SolidVolume::rest (see the file comment).
struct ContactAngleSetup
{
    double c_aa = 0, rho_a = 1;
    double c_wa = 0;
    double c_bb = 0, rho_b = 0, c_ab = 0, c_wb = 0;
    double wall_factor = 1;
};

namespace detail
{
inline void check_setup( const ContactAngleSetup& s )
{
    require_positive( s.c_aa, "c_aa" );
    require_positive( s.rho_a, "rho_a" );
    require_non_negative( s.c_wa, "c_wa" );
    require_non_negative( s.c_bb, "c_bb" );
    require_non_negative( s.rho_b, "rho_b" );
    require_non_negative( s.c_ab, "c_ab" );
    require_non_negative( s.c_wb, "c_wb" );
    require_positive( s.wall_factor, "wall_factor" );
}
} // namespace detail

//! cos(theta) of fluid a, consistent Eq. (18); with b void it is Eq. (21). Not clamped: a
//! value outside [-1, 1] means complete wetting (> 1) or complete drying (< -1).
inline double contact_angle_cosine( const ContactAngleSetup& s )
{
    detail::check_setup( s );
    const double aa = s.rho_a * s.rho_a * s.c_aa;
    const double bb = s.rho_b * s.rho_b * s.c_bb;
    const double ab = s.rho_a * s.rho_b * s.c_ab;
    const double wa = s.wall_factor * s.rho_a * s.rho_a * s.c_wa;
    const double wb = s.wall_factor * s.rho_b * s.rho_b * s.c_wb;
    const double den = aa + bb - 2.0 * ab;
    if ( !( den > 0.0 ) )
        detail::calibration_error( "the fluids mix (cbar_aa + cbar_bb - 2 cbar_ab <= 0): no "
                                   "interface, no contact angle" );
    return ( bb - aa + 2.0 * wa - 2.0 * wb ) / den;
}

//! Contact angle in degrees (cos clamped to [-1, 1]).
inline double contact_angle_degrees( const ContactAngleSetup& s )
{
    return detail::degrees_of_cos( contact_angle_cosine( s ) );
}

//! Eq. (21) shortcut: theta of fluid a (cohesion c_aa) in void on a wall with adhesion c_wa.
inline double contact_angle_degrees( double c_aa, double c_wa, double wall_factor = 1.0 )
{
    ContactAngleSetup s;
    s.c_aa = c_aa;
    s.c_wa = c_wa;
    s.wall_factor = wall_factor;
    return contact_angle_degrees( s );
}

//! c_wa giving contact angle theta (degrees, in (0, 180)) for the setup s (its c_wa ignored).
inline double adhesion_for_contact_angle( double theta_degrees, const ContactAngleSetup& s )
{
    const double cos_t = detail::contact_angle_cos( theta_degrees );
    ContactAngleSetup t = s;
    t.c_wa = 0.0;
    detail::check_setup( t );
    const double aa = t.rho_a * t.rho_a * t.c_aa;
    const double bb = t.rho_b * t.rho_b * t.c_bb;
    const double ab = t.rho_a * t.rho_b * t.c_ab;
    const double wb = t.wall_factor * t.rho_b * t.rho_b * t.c_wb;
    const double den = aa + bb - 2.0 * ab;
    if ( !( den > 0.0 ) )
        detail::calibration_error( "the fluids mix (cbar_aa + cbar_bb - 2 cbar_ab <= 0)" );
    const double wa = 0.5 * ( cos_t * den - bb + aa + 2.0 * wb );
    if ( wa < 0.0 )
    {
        std::ostringstream m;
        m << "contact angle " << theta_degrees
          << " degrees needs a negative adhesion c_wa: with these c_bb, c_ab and c_wb even "
             "c_wa = 0 gives a smaller angle";
        detail::calibration_error( m.str() );
    }
    return wa / ( t.wall_factor * t.rho_a * t.rho_a );
}

//! Eq. (21) inverse: c_wa = c_aa (1 + cos theta) / 2 (fluid a in void).
inline double adhesion_for_contact_angle( double theta_degrees, double c_aa,
                                          double wall_factor = 1.0 )
{
    ContactAngleSetup s;
    s.c_aa = c_aa;
    s.wall_factor = wall_factor;
    return adhesion_for_contact_angle( theta_degrees, s );
}

} // namespace pfsph
