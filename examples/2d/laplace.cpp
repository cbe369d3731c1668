//! 2D Laplace test (VALIDATION.md item 4): squares relax to circles in void, zero gravity;
//! sigma_eff is the slope of the interior pressure against the curvature 1/R over several radii.
//! Prints one row per drop and the fits: all radii R/H = 5..14 at one spacing, then three
//! resolutions (the same physical radii at dx0, dx0/sqrt(2), dx0/2).
//!
//! Usage: laplace [--force cosine|akinci] [--calibrate] [--float] [--once]
//!                [--sigma 0.07] [--oh 0.1] [--tc 3] [--levels 3] [--radii 5,7.07,10,14.1]
//!                [--tolerance 0.01] [--kernel cubic|wendland] [--support 2] [--k K]
//!                [--shift D] [--shift-v] (particle shifting, docs/PAIRWISE_FORCE.md 6c)
//!                [--ratio r] (c from lambda = r * mean field: checks a candidate calibration)
//!                [--measure-every n] (Kirkwood-Buff tension over 1 in n steps, at random)
//!                [--pair-safety 0.4] (PcisphConfig::pair_force_safety, the pair-force dt bound)
//! (--kernel wendland runs in double.)
//! --calibrate designs c with the uncorrected mean-field lambda and prints the measured ratio
//! that calibration.hpp ships; without it c comes from the shipped table and the goal is
//! |sigma_eff / sigma - 1| < 3 %.

#include "../laplace_driver.hpp"

#include <Kokkos_Core.hpp>

#include <cmath>

int main( int argc, char** argv )
{
    Kokkos::ScopeGuard guard( argc, argv );
    return st::laplace_main<2, double, float>(
        argc, argv, { 5.0, 5.0 * std::sqrt( 2.0 ), 10.0, 10.0 * std::sqrt( 2.0 ) }, 3, "--float" );
}
