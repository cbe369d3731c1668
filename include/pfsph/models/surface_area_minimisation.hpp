#pragma once
//! \file surface_area_minimisation.hpp
//! The curvature ("surface area minimisation") force of Akinci, Akinci and Teschner 2013, the
//! term that the paper's Fig. 1 (e) adds to Akinci's cohesion and that the refined pairwise
//! model does without. Off by default (PcisphConfig::surface_area_minimisation = 0: no pass, no
//! memory). Per step, at the step's start positions, over the fluid neighbours of the same phase
//! within the SPH support h:
//!   n_i = h sum_j V_j grad W(x_i - x_j),   V_j = V0 / theta_j  (Akinci's m_j / rho_j),
//!   a_i = -gamma sum_j K_ij (n_i - n_j),   K_ij = 2 / (theta_i + theta_j)
//! (K_ij = 2 rho0 / (rho_i + rho_j): Akinci's correction of particle deficiency at the surface;
//! theta: the relative density of the last correction, as in the pressure force). m_i a_i is
//! antisymmetric pair by pair, so momentum is conserved. The solver owns the loops.
//! \see N. Akinci, G. Akinci, M. Teschner, "Versatile surface tension and adhesion for SPH
//!      fluids", ACM TOG 32 (2013), Eqs. (1)-(4).

#include <pfsph/core/vec.hpp>

namespace pfsph
{

//! The pair term of the curvature force: acceleration of i from neighbour j.
template <int Dim, class Scalar>
KOKKOS_INLINE_FUNCTION Vec<Dim, Scalar>
curvature_acceleration( const Scalar gamma, const Vec<Dim, Scalar>& n_i,
                        const Vec<Dim, Scalar>& n_j, const Scalar theta_i, const Scalar theta_j )
{
    return ( n_i - n_j ) * ( -gamma * Scalar( 2 ) / ( theta_i + theta_j ) );
}

//! Akinci's gamma that goes with the interaction coefficient c_aa of AkinciForce at radius H:
//! Akinci's cohesion is -gamma m_i m_j C(r) x_ij / r with C normalised by 32 / (pi H^9), pfsph's
//! is c m_i m_j f(r) x_ij / r with f(r) = -2 pi H^3 C(r), so gamma = 2 pi H^3 c_aa. Akinci uses
//! one gamma for the cohesion (units N m^4 / kg^2 there) and for the curvature term (m/s^2):
//! the numbers only agree in SI units, which is how Fig. 1 (e) is reproduced
//! (examples/3d/cube_to_sphere). Host or device.
template <class Scalar>
KOKKOS_INLINE_FUNCTION Scalar akinci_gamma( const Scalar c_aa, const Scalar H )
{
    return Scalar( 2 ) * pi<Scalar> * H * H * H * c_aa;
}

} // namespace pfsph
