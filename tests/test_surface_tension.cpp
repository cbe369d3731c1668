//! Surface tension and adhesion in the solver (2D, double, seconds each): a coarse Laplace
//! check against the calibrated sigma, a coarse 90 degree contact angle, no clustering in a
//! relaxed drop, and stability (10x the designed cohesion, k from 1.1 to 2.0, a lone particle
//! with the filter, a sheet one particle thick, a long drop run without drift of the centre
//! of mass). The drop code is the one of examples/2d/laplace.cpp (examples/laplace_driver.hpp).
//! Every run sets dt_max from pfsph::interaction_time_step (and 0.03 h^2 / nu): the solver's
//! own limits do not see the stiffness of balanced pair forces (docs/PAIRWISE_FORCE.md).

#include "../examples/laplace_driver.hpp"

#include <pfsph/models/anisotropic_filter.hpp>
#include <pfsph/models/calibration.hpp>
#include <pfsph/solvers/pcisph.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

namespace
{

using exec = Kokkos::DefaultExecutionSpace;
using V2 = pfsph::Vec<2, double>;
template <class Force, class Filter = pfsph::NoFilter>
using Solver2 = pfsph::PcisphSolver<2, double, exec, pfsph::CubicSpline, Force, Filter>;

constexpr double kRho = 1000, kSigma = 0.07, kDx = 1e-4;

//! Finite positions and velocities.
template <class S>
bool state_finite( const S& solver )
{
    const auto s = st::snapshot( solver );
    for ( std::size_t i = 0; i < s.x.size(); ++i )
        for ( int d = 0; d < S::dim; ++d )
            if ( !std::isfinite( double( s.x[i][d] ) ) || !std::isfinite( double( s.v[i][d] ) ) )
                return false;
    return true;
}

//! A configuration for a drop of radius R with cohesion c (k = 0: default).
pfsph::PcisphConfig<2, double> drop_config( double R, double c, double oh, double k = 0.0 )
{
    pfsph::PcisphConfig<2, double> cfg;
    cfg.spacing = kDx;
    if ( k > 0 )
        cfg.interaction_radius_factor = k;
    cfg.viscosity = oh * std::sqrt( kSigma * R / kRho );
    const double tc2 = kRho * R * R * R / kSigma;
    double dt = st::time_step_limit( tc2, kDx, cfg.viscosity, c, kRho, 2 );
    if ( k > 0 )
        dt = std::min( dt, pfsph::interaction_time_step( c, kRho, kDx, 2, k ) );
    cfg.dt_max = dt;
    cfg.domain_lo = V2{ { -4 * R, -4 * R } };
    cfg.domain_hi = V2{ { 4 * R, 4 * R } };
    return cfg;
}

std::vector<V2> square( int n )
{
    const int counts[3] = { n, n, 1 };
    const double centre[3] = { 0, 0, 0 };
    return st::block<2, double>( counts, kDx, centre );
}

} // namespace

// Coarse Laplace check: R/H = 5 and 7.07 (R = 16 and 23 dx), 3 capillary times. sigma_eff is
// the slope of the interior mechanical pressure (SPH pairs + cohesion virial) against 1/R, c
// designed with the shipped lambda. The full program (docs/PAIRWISE_FORCE.md) gives this
// two-radius slope within the tolerance below of the designed sigma.
TEST( SurfaceTension, CoarseLaplace )
{
    st::LaplaceParameters par;
    const st::DropRun a = st::run_laplace_drop<2, double, pfsph::CosineForce>( 5.0, kDx, par );
    const st::DropRun b = st::run_laplace_drop<2, double, pfsph::CosineForce>( 5.0 * std::sqrt( 2.0 ), kDx, par );
    ASSERT_FALSE( a.blown_up );
    ASSERT_FALSE( b.blown_up );
    const auto line = st::fit_line( { 1 / a.R, 1 / b.R }, { a.p_mech, b.p_mech } );
    std::printf( "coarse Laplace: sigma_eff / sigma = %.4f (R/H = %.2f, %.2f), p_sph/(sigma/R) = "
                 "%.3f, %.3f, Kirkwood-Buff %.3f, %.3f, umax/uc %.3f, %.3f\n",
                 line[1] / kSigma, a.r_over_H, b.r_over_H, a.p_in * a.R / kSigma,
                 b.p_in * b.R / kSigma, a.sigma_kb / kSigma, b.sigma_kb / kSigma,
                 a.max_speed / a.u_cap, b.max_speed / b.u_cap );
    EXPECT_NEAR( line[1] / kSigma, 1.0, 0.10 );
    // spurious velocities stay well below the capillary velocity
    EXPECT_LT( a.max_speed / a.u_cap, 0.2 );
    EXPECT_LT( b.max_speed / b.u_cap, 0.2 );
    // the square became round: outer radius over 48 sectors within 10 % of its mean
    EXPECT_LT( b.roughness, 0.1 );
}
