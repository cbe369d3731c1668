#pragma once
//! \file particles.hpp
//! Particle storage: structure-of-arrays in Kokkos Views, one set for the fluid (moving,
//! re-sorted by cell every step) and one for solid boundary particles (sorted once; a phase with
//! a prescribed motion, PcisphConfig::solid_motions, is moved and re-sorted every step).

#include <pfsph/core/vec.hpp>

#include <string>

namespace pfsph
{

//! Fluid particles. Persistent per-particle state; the solver's scratch arrays live elsewhere.
//! \tparam Dim spatial dimension
//! \tparam Scalar float or double
//! \tparam MemorySpace where the Views live
template <int Dim, class Scalar, class MemorySpace>
struct FluidParticles
{
    using vec_type = Vec<Dim, Scalar>;
    using memory_space = MemorySpace;
    using vector_view = Kokkos::View<vec_type*, Kokkos::LayoutRight, MemorySpace>;
    using scalar_view = Kokkos::View<Scalar*, Kokkos::LayoutRight, MemorySpace>;
    using index_view = Kokkos::View<int*, Kokkos::LayoutRight, MemorySpace>;

    int count = 0;          //!< active particles: [0, count)
    vector_view x;          //!< position
    vector_view v;          //!< velocity
    vector_view a_pressure; //!< pressure acceleration of the last correction iteration
    scalar_view p;          //!< pressure
    scalar_view density;    //!< relative density rho_i / rho0_i (1 at rest)
    index_view phase;       //!< phase id (index into the phase table)

    FluidParticles() = default;
    explicit FluidParticles( int n, const std::string& label = "fluid" ) { allocate( n, label ); }

    void allocate( int n, const std::string& label = "fluid" )
    {
        count = n;
        x = vector_view( label + "::x", n );
        v = vector_view( label + "::v", n );
        a_pressure = vector_view( label + "::a_pressure", n );
        p = scalar_view( label + "::p", n );
        density = scalar_view( label + "::density", n );
        phase = index_view( label + "::phase", n );
    }

    int capacity() const { return static_cast<int>( x.extent( 0 ) ); }

    //! dst(i) = src(perm(i)) for every field, i in [0, n).
    template <class ExecutionSpace, class PermView>
    static void gather( const ExecutionSpace& space, const FluidParticles& src,
                        const FluidParticles& dst, const PermView& perm, int n )
    {
        auto sx = src.x, sv = src.v, sa = src.a_pressure;
        auto sp = src.p, sd = src.density;
        auto sph = src.phase;
        auto dx = dst.x, dv = dst.v, da = dst.a_pressure;
        auto dp = dst.p, dd = dst.density;
        auto dph = dst.phase;
        Kokkos::parallel_for(
            "pfsph::FluidParticles::gather", Kokkos::RangePolicy<ExecutionSpace>( space, 0, n ),
            KOKKOS_LAMBDA( const int i ) {
                const int k = perm( i );
                dx( i ) = sx( k );
                dv( i ) = sv( k );
                da( i ) = sa( k );
                dp( i ) = sp( k );
                dd( i ) = sd( k );
                dph( i ) = sph( k );
            } );
    }
};

//! Solid (boundary) particles: position, boundary volume V_b (Akinci et al. 2012) and phase.
//! \see N. Akinci et al., "Versatile rigid-fluid coupling for incompressible SPH", ACM TOG 31
//! (2012).
template <int Dim, class Scalar, class MemorySpace>
struct SolidParticles
{
    using vec_type = Vec<Dim, Scalar>;
    using memory_space = MemorySpace;
    using vector_view = Kokkos::View<vec_type*, Kokkos::LayoutRight, MemorySpace>;
    using scalar_view = Kokkos::View<Scalar*, Kokkos::LayoutRight, MemorySpace>;
    using index_view = Kokkos::View<int*, Kokkos::LayoutRight, MemorySpace>;

    int count = 0;
    vector_view x;      //!< position
    scalar_view volume; //!< V_b = 1 / sum_k W(x_b - x_k) over solid neighbours
    index_view phase;   //!< phase id
    //! initial position, the reference of a prescribed motion (allocated only on request:
    //! with_reference; empty otherwise)
    vector_view x0;

    SolidParticles() = default;
    explicit SolidParticles( int n, const std::string& label = "solid",
                             bool with_reference = false )
    {
        allocate( n, label, with_reference );
    }

    void allocate( int n, const std::string& label = "solid", bool with_reference = false )
    {
        count = n;
        x = vector_view( label + "::x", n );
        volume = scalar_view( label + "::volume", n );
        phase = index_view( label + "::phase", n );
        x0 = vector_view( label + "::x0", with_reference ? n : 0 );
    }

    template <class ExecutionSpace, class PermView>
    static void gather( const ExecutionSpace& space, const SolidParticles& src,
                        const SolidParticles& dst, const PermView& perm, int n )
    {
        auto sx = src.x;
        auto sv = src.volume;
        auto sp = src.phase;
        auto dx = dst.x;
        auto dv = dst.volume;
        auto dp = dst.phase;
        // the reference positions travel along where both ends hold them
        const bool reference = src.x0.extent( 0 ) > 0 && dst.x0.extent( 0 ) > 0;
        auto s0 = src.x0;
        auto d0 = dst.x0;
        Kokkos::parallel_for(
            "pfsph::SolidParticles::gather", Kokkos::RangePolicy<ExecutionSpace>( space, 0, n ),
            KOKKOS_LAMBDA( const int i ) {
                const int k = perm( i );
                dx( i ) = sx( k );
                dv( i ) = sv( k );
                dp( i ) = sp( k );
                if ( reference )
                    d0( i ) = s0( k );
            } );
    }
};

} // namespace pfsph
