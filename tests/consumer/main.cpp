// A program of a pfsph user (the README's example): a 2D block of water falls in a box.
#include <pfsph/pfsph.hpp>
#include <pfsph/version.hpp>

#include <cstdio>
#include <vector>

int main( int argc, char* argv[] )
{
    Kokkos::ScopeGuard guard( argc, argv );
    using Solver = pfsph::PcisphSolver<2, double>; // dimension, scalar; defaults for the rest
    using Vec = Solver::vec_type;

    pfsph::PcisphConfig<2, double> config;
    config.spacing = 0.01; // dx [m]; support radius h = 2 dx
    config.gravity = Vec{ { 0.0, -9.81 } };
    config.viscosity = 1e-5;                    // kinematic [m^2/s]
    config.domain_lo = Vec{ { -0.03, -0.03 } }; // the domain spans the walls: fluid that
    config.domain_hi = Vec{ { 0.43, 0.4 } };    // leaks through them is removed
    config.solid_volume = pfsph::SolidVolume::rest;

    std::vector<Vec> fluid, velocity, wall;
    for ( int i = -3; i < 43; ++i )
        for ( int j = -3; j < 40; ++j )
        {
            const Vec x{ { ( i + 0.5 ) * 0.01, ( j + 0.5 ) * 0.01 } };
            if ( i < 0 || i >= 40 || j < 0 )
                wall.push_back( x ); // three layers of wall particles
            else if ( i < 15 && j < 20 )
                fluid.push_back( x );
        }
    velocity.assign( fluid.size(), Vec{ { 0.0, 0.0 } } );

    Solver solver( config, { { "water", true, 1000.0 }, { "wall", false, 0.0 } } );
    solver.set_particles( fluid, velocity, std::vector<int>( fluid.size(), 0 ), wall,
                          std::vector<int>( wall.size(), 1 ) );
    pfsph::StepReport report;
    while ( solver.time() < 0.05 && report.status == pfsph::StepReport::Status::ok )
        report = solver.step();
    std::printf( "pfsph %s on Kokkos %d (%s): t = %.3f s, %d particles, max speed %.3f m/s\n",
                 pfsph::version_string(), KOKKOS_VERSION, Kokkos::DefaultExecutionSpace::name(),
                 solver.time(), solver.fluid().count, report.max_speed );
    return report.status == pfsph::StepReport::Status::ok ? 0 : 1;
}
