// The main() of every pfsph test executable: Kokkos lives for the whole run, so tests may
// create Views and launch kernels; Kokkos options (--kokkos-threads=2, ...) are accepted.
#include <Kokkos_Core.hpp>

#include <gtest/gtest.h>

int main( int argc, char* argv[] )
{
    Kokkos::ScopeGuard guard( argc, argv );
    ::testing::InitGoogleTest( &argc, argv );
    return RUN_ALL_TESTS();
}
