//! 3D Laplace test (VALIDATION.md item 4): cubes relax to spheres in void, zero gravity;
//! sigma_eff is the slope of the interior pressure against the curvature 2/R over several
//! radii (R = 0.62035 L). Small: R/H = 3.5, 5, 7 (R = 10 to 19 dx, 4k to 30k particles).
//! Same driver as examples/2d/laplace.cpp (examples/laplace_driver.hpp).
//!
//! Usage: laplace [--force cosine|akinci] [--calibrate] [--double] [--once]
//!                [--sigma 0.07] [--oh 0.1] [--tc 3] [--levels 2] [--radii 3.5,5,7]
//!                [--kernel cubic|wendland] [--support 2] [--k K] (--kernel wendland runs in float)
//!                [--shift D] [--shift-v] (particle shifting, docs/PAIRWISE_FORCE.md 6c)
//!                [--ratio r] (c from lambda = r * mean field: checks a candidate calibration)
//!                [--measure-every n] (Kirkwood-Buff tension over 1 in n steps, at random)
//!                [--pair-safety 0.4] (PcisphConfig::pair_force_safety, the pair-force dt bound)
//! Precision: float by default in 3D (double with --double).

#include "../laplace_driver.hpp"

#include <Kokkos_Core.hpp>

#include <cmath>

int main( int argc, char** argv )
{
    Kokkos::ScopeGuard guard( argc, argv );
    return st::laplace_main<3, float, double>( argc, argv, { 3.5, 5.0, 7.0 }, 1, "--double" );
}
