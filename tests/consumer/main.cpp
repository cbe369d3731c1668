// A program of a pfsph user: includes the library, starts Kokkos, prints the versions.
#include <pfsph/pfsph.hpp>
#include <pfsph/version.hpp>

#include <Kokkos_Core.hpp>

#include <cstdio>

int main( int argc, char* argv[] )
{
    Kokkos::ScopeGuard guard( argc, argv );
    std::printf( "pfsph %s on Kokkos %d (%s)\n", pfsph::version_string(), KOKKOS_VERSION,
                 Kokkos::DefaultExecutionSpace::name() );
    return 0;
}
