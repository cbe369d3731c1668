#pragma once

//! \file diagnostics.hpp
//! Run diagnostics computed on the host from host arrays: kinetic energy, maximum density
//! error and per-phase statistics (count, volume, centre of mass, mean velocity, bounding box),
//! and the column layout of the runner's `diagnostics.csv`. Shared by the runner, benchmarks
//! and tests; no Kokkos, no solver types.
//!
//! Arrays are interleaved, `dim` components per particle (`x0 y0 [z0] x1 y1 ...`), of float or
//! double (`Real`). Phases are indices into the scene's phase table; every particle has the
//! same rest volume `V0`, so the mass of particle i is `rest_density[phase_i] * V0`.
//!
//! `diagnostics.csv` columns (`diagnostics_columns`), one row per output time and one at the end:
//! - `time` simulated time (s), `step` steps taken, `dt` the last step's time step (0 before the
//!   first step);
//! - `kinetic_energy` sum 0.5 m |v|^2 over the fluid (J; J/m in 2D);
//! - `max_density_error` max over the fluid of rho_i / rho0_i - 1 (positive: compressed);
//! - `pcisph_iterations`, `density_error` the last step's correction iterations and the
//!   solver's mean relative compression after them;
//! - `removed` fluid particles removed so far (they left the domain);
//! - per fluid phase N: `N_count`, `N_volume` (count V0; m^2 in 2D), `N_com_x/y[/z]`,
//!   `N_mean_vx/vy[/vz]`, `N_bbox_min_x/y[/z]`, `N_bbox_max_x/y[/z]`; NaN for statistics of a
//!   phase without particles;
//! - with two or more fluid phases, for each pair A, B (in phase order): `contact_A_B`, the
//!   contact length (2D, m) or area (3D, m^2) between them from `contact_lengths`
//!   (docs/MULTIPHASE.md);
//! - per tracked body T (the scene's `diagnostics.track`, in order): `track_T_count`,
//!   `track_T_volume` (count V0), `track_T_com_x/y[/z]` (centre of mass; all particles have V0,
//!   so it is also the volume-weighted mean position), `track_T_rise_velocity` (mean velocity
//!   along "up", against gravity; the last axis without gravity), `track_T_contour_area` (2D) /
//!   `track_T_contour_volume` (3D) and `track_T_circularity` (2D) / `track_T_sphericity` (3D)
//!   of the colour-field iso-contour, `track_T_clusters` (connected pieces) (shape_metrics.hpp);
//!   NaN for a body without particles (clusters 0);
//! - per bubble in air (the scene's `bubbles_in_air.bubbles`, S its surface phase):
//!   `film_S_fraction` (a), `film_S_surface_count` (N_s), `film_S_liquid_volume` (a N_s V0) and
//!   `film_S_gas_volume` (N V0 - a N_s V0; N includes particles an emitter added since the
//!   last relabelling) (models/bubbles_in_air.hpp);
//! - with emitters: `emitted` (particles added so far) and `not_emitted` (left out because the
//!   fluid capacity was full);
//! - with the scene's `output.interaction_energy`: `interaction_energy`, the interaction
//!   forces' potential energy (J; J/m in 2D; PcisphSolver::interaction_energy), so that
//!   kinetic_energy + interaction_energy (+ the gravity potential) is the run's mechanical
//!   energy budget.

#include "pfsph/io/shape_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

namespace pfsph
{
namespace io
{

//! Statistics of the particles of one phase; `dim` components used of each 3-array.
struct PhaseStatistics
{
    std::size_t count = 0;
    double volume = 0.0;           //!< count * V0
    double mass = 0.0;             //!< count * rest_density * V0
    double center_of_mass[3] = {}; //!< NaN when count == 0
    double mean_velocity[3] = {};  //!< NaN when count == 0
    double bbox_min[3] = {};       //!< NaN when count == 0
    double bbox_max[3] = {};       //!< NaN when count == 0
};

//! Kinetic energy sum_i 0.5 m_i |v_i|^2 of `n` particles with velocities `velocities` (`dim`
//! each), phases `phase` and masses `rest_density[phase_i] * rest_volume`.
template <class Real>
double kinetic_energy( int dim, std::size_t n, const Real* velocities, const int* phase,
                       const std::vector<double>& rest_density, double rest_volume )
{
    double energy = 0.0;
    for ( std::size_t i = 0; i < n; ++i )
    {
        double v2 = 0.0;
        for ( int d = 0; d < dim; ++d )
        {
            const double v = static_cast<double>( velocities[i * dim + d] );
            v2 += v * v;
        }
        energy += 0.5 * rest_density[static_cast<std::size_t>( phase[i] )] * v2;
    }
    return energy * rest_volume;
}

//! max_i ( relative_density_i - 1 ) over `n` relative densities rho_i / rho0_i; 0 when n == 0.
//! A non-finite density makes the result NaN (so that it is noticed).
template <class Real>
double max_density_error( std::size_t n, const Real* relative_density )
{
    if ( n == 0 )
        return 0.0;
    double worst = -std::numeric_limits<double>::infinity();
    for ( std::size_t i = 0; i < n; ++i )
    {
        const double e = static_cast<double>( relative_density[i] ) - 1.0;
        if ( !std::isfinite( e ) )
            return std::numeric_limits<double>::quiet_NaN();
        worst = std::max( worst, e );
    }
    return worst;
}

//! Statistics of each of `phases` phases over `n` particles (`positions`, `velocities`: `dim`
//! each; `phase`: index per particle); `rest_density[p] * rest_volume` is a particle's mass.
template <class Real>
std::vector<PhaseStatistics>
phase_statistics( int dim, std::size_t n, const Real* positions, const Real* velocities,
                  const int* phase, const std::vector<double>& rest_density, double rest_volume )
{
    const double inf = std::numeric_limits<double>::infinity();
    const std::size_t phases = rest_density.size();
    std::vector<PhaseStatistics> stats( phases );
    for ( PhaseStatistics& s : stats )
        for ( int d = 0; d < 3; ++d )
        {
            s.bbox_min[d] = inf;
            s.bbox_max[d] = -inf;
        }
    for ( std::size_t i = 0; i < n; ++i )
    {
        PhaseStatistics& s = stats[static_cast<std::size_t>( phase[i] )];
        ++s.count;
        for ( int d = 0; d < dim; ++d )
        {
            const double x = static_cast<double>( positions[i * dim + d] );
            s.center_of_mass[d] += x;
            s.mean_velocity[d] += static_cast<double>( velocities[i * dim + d] );
            s.bbox_min[d] = std::min( s.bbox_min[d], x );
            s.bbox_max[d] = std::max( s.bbox_max[d], x );
        }
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for ( std::size_t p = 0; p < phases; ++p )
    {
        PhaseStatistics& s = stats[p];
        s.volume = static_cast<double>( s.count ) * rest_volume;
        s.mass = s.volume * rest_density[p];
        for ( int d = 0; d < 3; ++d )
        {
            if ( s.count == 0 || d >= dim )
            {
                const double fill = s.count == 0 ? nan : 0.0;
                s.center_of_mass[d] = s.mean_velocity[d] = s.bbox_min[d] = s.bbox_max[d] = fill;
                continue;
            }
            // One mass per phase: the centre of mass is the mean position.
            s.center_of_mass[d] /= static_cast<double>( s.count );
            s.mean_velocity[d] /= static_cast<double>( s.count );
        }
    }
    return stats;
}

//! Contact between phases from neighbour pairs: for every pair of phases (a, b), a != b, the
//! particles of a with a particle of b closer than `radius_factor * dx`, and those of b with
//! one of a; their mean count times dx^(dim-1) is the contact length (2D, m) or area (3D, m^2).
//! With the default 1.5 dx only the first particle row on each side of a lattice interface
//! counts, so a flat interface of length L gives L exactly; a disordered one slightly more.
//! Returns a phases x phases row-major matrix, symmetric, zero diagonal. `phase[i]` must be
//! in [0, phases).
template <class Real>
std::vector<double> contact_lengths( int dim, std::size_t n, const Real* positions,
                                     const int* phase, std::size_t phases, double dx,
                                     double radius_factor = 1.5 )
{
    std::vector<double> out( phases * phases, 0.0 );
    if ( n == 0 || phases < 2 )
        return out;
    const double radius = radius_factor * dx, r2 = radius * radius;
    auto coord = [&]( std::size_t i, int d ) {
        return static_cast<long long>(
            std::floor( static_cast<double>( positions[i * dim + d] ) / radius ) );
    };
    auto key = [&]( long long a, long long b, long long c ) {
        return ( a * 73856093LL ) ^ ( b * 19349663LL ) ^ ( c * 83492791LL );
    };
    std::unordered_map<long long, std::vector<std::size_t>> cells;
    for ( std::size_t i = 0; i < n; ++i )
        cells[key( coord( i, 0 ), coord( i, 1 ), dim == 3 ? coord( i, 2 ) : 0 )].push_back( i );
    // touching[i * phases + b]: particle i has a neighbour of phase b
    std::vector<char> touching( n * phases, 0 );
    const long long kz = dim == 3 ? 1 : 0;
    for ( std::size_t i = 0; i < n; ++i )
    {
        const long long c[3] = { coord( i, 0 ), coord( i, 1 ), dim == 3 ? coord( i, 2 ) : 0 };
        for ( long long e = -kz; e <= kz; ++e )
            for ( long long b = -1; b <= 1; ++b )
                for ( long long a = -1; a <= 1; ++a )
                {
                    const auto it = cells.find( key( c[0] + a, c[1] + b, c[2] + e ) );
                    if ( it == cells.end() )
                        continue;
                    for ( std::size_t j : it->second )
                    {
                        if ( phase[j] == phase[i] )
                            continue;
                        double d2 = 0.0;
                        for ( int d = 0; d < dim; ++d )
                        {
                            const double x = static_cast<double>( positions[i * dim + d] ) -
                                             static_cast<double>( positions[j * dim + d] );
                            d2 += x * x;
                        }
                        if ( d2 < r2 )
                            touching[i * phases + static_cast<std::size_t>( phase[j] )] = 1;
                    }
                }
    }
    std::vector<double> count( phases * phases, 0.0 );
    for ( std::size_t i = 0; i < n; ++i )
        for ( std::size_t b = 0; b < phases; ++b )
            if ( touching[i * phases + b] )
                count[static_cast<std::size_t>( phase[i] ) * phases + b] += 1.0;
    const double unit = std::pow( dx, dim - 1 );
    for ( std::size_t a = 0; a < phases; ++a )
        for ( std::size_t b = 0; b < phases; ++b )
            if ( a != b )
                out[a * phases + b] =
                    0.5 * ( count[a * phases + b] + count[b * phases + a] ) * unit;
    return out;
}

//! Statistics of a tracked body (a bubble): the particles of a set of phases.
struct TrackedStatistics
{
    std::size_t count = 0;
    double volume = 0.0;           //!< count * V0
    double center_of_mass[3] = {}; //!< NaN when count == 0
    double rise_velocity = 0.0;    //!< mean velocity along `up`; NaN when count == 0
    ShapeMetrics shape;            //!< contour content, boundary, roundness; NaN when count == 0
};

//! Statistics of the particles whose phase has `in_body[phase] != 0` among `n` fluid particles.
//! `up` (`dim` components, unit length) is the rise direction; `weight`, `h`, `dx`, `rest_volume`
//! as in `shape_metrics`. All particles have the same volume, so every mean is volume-weighted.
template <class Real, class Weight>
TrackedStatistics tracked_statistics( int dim, std::size_t n, const Real* positions,
                                      const Real* velocities, const int* phase,
                                      const std::vector<char>& in_body, const double* up, double dx,
                                      double h, double rest_volume, const Weight& weight )
{
    TrackedStatistics t;
    std::vector<char> member( n, 0 );
    for ( std::size_t i = 0; i < n; ++i )
    {
        if ( !in_body[static_cast<std::size_t>( phase[i] )] )
            continue;
        member[i] = 1;
        ++t.count;
        for ( int d = 0; d < dim; ++d )
        {
            t.center_of_mass[d] += static_cast<double>( positions[i * dim + d] );
            t.rise_velocity += static_cast<double>( velocities[i * dim + d] ) * up[d];
        }
    }
    t.volume = static_cast<double>( t.count ) * rest_volume;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if ( t.count == 0 )
    {
        for ( double& c : t.center_of_mass )
            c = nan;
        t.rise_velocity = t.shape.content = t.shape.boundary = t.shape.roundness = nan;
        return t;
    }
    for ( int d = 0; d < dim; ++d )
        t.center_of_mass[d] /= static_cast<double>( t.count );
    t.rise_velocity /= static_cast<double>( t.count );
    t.shape = shape_metrics( dim, n, positions, member.data(), dx, h, rest_volume, weight );
    return t;
}

//! The film of one bubble in air (models/bubbles_in_air.hpp) as diagnostics.csv columns.
struct FilmColumns
{
    double fraction = 0.0;
    double surface_count = 0.0;
    double liquid_volume = 0.0;
    double gas_volume = 0.0;
};

//! Whether every statistic of a phase with particles is finite.
inline bool finite( const PhaseStatistics& s, int dim )
{
    if ( s.count == 0 )
        return true;
    for ( int d = 0; d < dim; ++d )
        if ( !std::isfinite( s.center_of_mass[d] ) || !std::isfinite( s.mean_velocity[d] ) ||
             !std::isfinite( s.bbox_min[d] ) || !std::isfinite( s.bbox_max[d] ) )
            return false;
    return true;
}

//! Everything one row of `diagnostics.csv` holds.
struct DiagnosticsRow
{
    double time = 0.0;
    long long step = 0;
    double dt = 0.0;
    double kinetic_energy = 0.0;
    double max_density_error = 0.0;
    int pcisph_iterations = 0;
    double density_error = 0.0;
    long long removed = 0;
    std::vector<PhaseStatistics> phases; //!< of the fluid phases named in the columns, in order
    //! contact_lengths of the fluid phases' pairs (a, b), a < b, in the columns' order
    std::vector<double> contacts;
    std::vector<TrackedStatistics> tracked; //!< of the tracked bodies named in the columns
    std::vector<FilmColumns> films;         //!< of the bubbles in air named in the columns
    long long emitted = 0;                  //!< particles added by emitters so far
    long long not_emitted = 0;              //!< emitters' particles left out (capacity full)
    double interaction_energy = 0.0;        //!< pair forces' potential energy (if asked for)

    //! Name of the first non-finite value ("kinetic_energy", "water_com_x", ...), or "".
    std::string first_non_finite( int dim, const std::vector<std::string>& phase_names ) const
    {
        if ( !std::isfinite( time ) || !std::isfinite( dt ) )
            return "time";
        if ( !std::isfinite( kinetic_energy ) )
            return "kinetic_energy";
        if ( !std::isfinite( interaction_energy ) )
            return "interaction_energy";
        if ( !std::isfinite( max_density_error ) )
            return "max_density_error";
        if ( !std::isfinite( density_error ) )
            return "density_error";
        for ( std::size_t p = 0; p < phases.size() && p < phase_names.size(); ++p )
            if ( !finite( phases[p], dim ) )
                return phase_names[p] + " statistics";
        for ( std::size_t t = 0; t < tracked.size(); ++t )
        {
            bool ok = tracked[t].count == 0 || std::isfinite( tracked[t].rise_velocity );
            for ( int d = 0; d < dim; ++d )
                ok = ok &&
                     ( tracked[t].count == 0 || std::isfinite( tracked[t].center_of_mass[d] ) );
            if ( !ok )
                return "statistics of tracked body " + std::to_string( t );
        }
        return "";
    }
};

namespace impl
{
inline const char* axis_name( int d )
{
    return d == 0 ? "x" : d == 1 ? "y" : "z";
}
} // namespace impl

//! Column names of `diagnostics.csv` for a run in `dim` dimensions with fluid phases
//! `phase_names` and tracked bodies `tracked_names` (see the file comment).
inline std::vector<std::string>
diagnostics_columns( int dim, const std::vector<std::string>& phase_names,
                     const std::vector<std::string>& tracked_names = {},
                     const std::vector<std::string>& film_names = {}, bool emitters = false,
                     bool interaction_energy = false )
{
    std::vector<std::string> columns = {
        "time",          "step",   "dt", "kinetic_energy", "max_density_error", "pcisph_iterations",
        "density_error", "removed" };
    for ( const std::string& name : phase_names )
    {
        columns.push_back( name + "_count" );
        columns.push_back( name + "_volume" );
        for ( int d = 0; d < dim; ++d )
            columns.push_back( name + "_com_" + impl::axis_name( d ) );
        for ( int d = 0; d < dim; ++d )
            columns.push_back( name + "_mean_v" + impl::axis_name( d ) );
        for ( int d = 0; d < dim; ++d )
            columns.push_back( name + "_bbox_min_" + impl::axis_name( d ) );
        for ( int d = 0; d < dim; ++d )
            columns.push_back( name + "_bbox_max_" + impl::axis_name( d ) );
    }
    for ( std::size_t a = 0; a < phase_names.size(); ++a )
        for ( std::size_t b = a + 1; b < phase_names.size(); ++b )
            columns.push_back( "contact_" + phase_names[a] + "_" + phase_names[b] );
    for ( const std::string& name : tracked_names )
    {
        const std::string t = "track_" + name + "_";
        columns.push_back( t + "count" );
        columns.push_back( t + "volume" );
        for ( int d = 0; d < dim; ++d )
            columns.push_back( t + "com_" + impl::axis_name( d ) );
        columns.push_back( t + "rise_velocity" );
        columns.push_back( t + ( dim == 2 ? "contour_area" : "contour_volume" ) );
        columns.push_back( t + ( dim == 2 ? "circularity" : "sphericity" ) );
        columns.push_back( t + "clusters" );
    }
    for ( const std::string& name : film_names )
        for ( const char* column :
              { "_fraction", "_surface_count", "_liquid_volume", "_gas_volume" } )
            columns.push_back( "film_" + name + column );
    if ( emitters )
    {
        columns.push_back( "emitted" );
        columns.push_back( "not_emitted" );
    }
    if ( interaction_energy )
        columns.push_back( "interaction_energy" );
    return columns;
}

//! The values of `row` in the order of `diagnostics_columns( dim, ... )` (`emitters` and
//! `interaction_energy` as there).
inline std::vector<double> diagnostics_values( int dim, const DiagnosticsRow& row,
                                               bool emitters = false,
                                               bool interaction_energy = false )
{
    std::vector<double> values = { row.time,
                                   static_cast<double>( row.step ),
                                   row.dt,
                                   row.kinetic_energy,
                                   row.max_density_error,
                                   static_cast<double>( row.pcisph_iterations ),
                                   row.density_error,
                                   static_cast<double>( row.removed ) };
    for ( const PhaseStatistics& s : row.phases )
    {
        values.push_back( static_cast<double>( s.count ) );
        values.push_back( s.volume );
        for ( const double* field : { s.center_of_mass, s.mean_velocity, s.bbox_min, s.bbox_max } )
            for ( int d = 0; d < dim; ++d )
                values.push_back( field[d] );
    }
    const std::size_t n = row.phases.size();
    const std::size_t pairs = n * ( n - ( n > 0 ? 1 : 0 ) ) / 2;
    for ( std::size_t k = 0; k < pairs; ++k )
        values.push_back( k < row.contacts.size() ? row.contacts[k]
                                                  : std::numeric_limits<double>::quiet_NaN() );
    for ( const TrackedStatistics& t : row.tracked )
    {
        values.push_back( static_cast<double>( t.count ) );
        values.push_back( t.volume );
        for ( int d = 0; d < dim; ++d )
            values.push_back( t.center_of_mass[d] );
        values.push_back( t.rise_velocity );
        values.push_back( t.shape.content );
        values.push_back( t.shape.roundness );
        values.push_back( static_cast<double>( t.shape.clusters ) );
    }
    for ( const FilmColumns& f : row.films )
        for ( double v : { f.fraction, f.surface_count, f.liquid_volume, f.gas_volume } )
            values.push_back( v );
    if ( emitters )
    {
        values.push_back( static_cast<double>( row.emitted ) );
        values.push_back( static_cast<double>( row.not_emitted ) );
    }
    if ( interaction_energy )
        values.push_back( row.interaction_energy );
    return values;
}

} // namespace io
} // namespace pfsph
