// A program of a pfsph user: includes the library, starts Kokkos, prints the versions.
#if __has_include( <pfsph/pfsph.hpp>)
#include <pfsph/pfsph.hpp>
#endif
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
