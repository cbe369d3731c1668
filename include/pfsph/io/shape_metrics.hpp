#pragma once

//! \file shape_metrics.hpp
//! Shape of a group of particles (a bubble) from host arrays: the iso-contour of a smoothed
//! colour field, its size and its roundness, and the number of connected pieces. Shared by the
//! runner's tracked bodies (diagnostics.hpp, `"diagnostics": { "track": ... }`), the examples
//! and the tests; no Kokkos, no solver types.
//!
//! Colour field (shared/VALIDATION.md item 9): `c(x) = sum_member V0 W(x - x_j) / max(1,
//! sum_all V0 W(x - x_j))` over the fluid particles, W of support h. Inside a liquid the
//! denominator is the relative density (about 1), so c is the Shepard-normalised colour of the
//! member particles; at a free surface (a bubble in air) it is not normalised, so c falls from
//! 1 to 0 across the surface instead of jumping at the edge of the kernel support. The member
//! region is `{c > 1/2}`, sampled on a grid of spacing dx / 2 (coarser if the region's box would
//! need more than `max_samples` samples) and contoured by
//! - 2D: marching squares with linear interpolation on the cell edges: area A and perimeter P;
//!   circularity `2 sqrt(pi A) / P` (the perimeter of the circle of the same area over the
//!   contour's perimeter: 1 for a circle, 1/sqrt(2) for two separate equal circles);
//! - 3D: marching tetrahedra (each sample cube split into the six tetrahedra of the Kuhn
//!   triangulation along its main diagonal, consistent across neighbouring cubes, so the surface
//!   is closed and needs no case tables): surface area S from the triangles and enclosed volume
//!   V by the divergence theorem over the outward-oriented triangles; sphericity (Wadell)
//!   `pi^(1/3) (6 V)^(2/3) / S`, the surface of the sphere of the same volume over the contour's
//!   surface. Chosen over a principal-axes ratio because it is the 3D analogue of the 2D
//!   circularity (both ratios of boundary measures at equal content), so 2D and 3D numbers read
//!   alike, and it sees surface wrinkles that second moments miss.
//! Clusters: connected components of the member particles with links shorter than 1.5 dx.
//!
//! Arrays are interleaved, `dim` components per particle, of float or double (`Real`).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <unordered_map>
#include <utility>
#include <vector>

namespace pfsph
{
namespace io
{

//! Contour measures of a group of particles; `content` and `boundary` are area and perimeter
//! (2D) or volume and surface area (3D).
struct ShapeMetrics
{
    double content = 0.0;   //!< area (2D, m^2) / volume (3D, m^3) inside the contour
    double boundary = 0.0;  //!< perimeter (2D, m) / surface area (3D, m^2) of the contour
    double roundness = 0.0; //!< circularity (2D) / sphericity (3D); 0 without a contour
    int clusters = 0;       //!< connected pieces of the member particles
};

namespace impl
{

//! Hash of an integer cell (three coordinates).
inline long long cell_key( long long a, long long b, long long c )
{
    return ( a * 73856093LL ) ^ ( b * 19349663LL ) ^ ( c * 83492791LL );
}

//! Area and perimeter of {c > 1/2} of a field sampled on an nx x ny grid of spacing `cell`
//! (marching squares, linear interpolation on the cell edges; a saddle is resolved by the mean
//! of the four corners).
inline void contour_2d( const std::vector<double>& c, int nx, int ny, double cell, double& area,
                        double& perimeter )
{
    area = perimeter = 0.0;
    auto at = [&]( int i, int j ) { return c[static_cast<std::size_t>( j ) * nx + i]; };
    for ( int j = 0; j + 1 < ny; ++j )
        for ( int i = 0; i + 1 < nx; ++i )
        {
            // corners counter-clockwise: (i,j) (i+1,j) (i+1,j+1) (i,j+1)
            const double v[4] = { at( i, j ), at( i + 1, j ), at( i + 1, j + 1 ), at( i, j + 1 ) };
            const double px[4] = { 0, 1, 1, 0 }, py[4] = { 0, 0, 1, 1 };
            double poly[8][2];
            int np = 0;
            double cross[4][2];
            int nc = 0;
            for ( int k = 0; k < 4; ++k )
            {
                const int l = ( k + 1 ) % 4;
                if ( v[k] > 0.5 )
                {
                    poly[np][0] = px[k];
                    poly[np][1] = py[k];
                    ++np;
                }
                if ( ( v[k] > 0.5 ) != ( v[l] > 0.5 ) )
                {
                    const double t = ( 0.5 - v[k] ) / ( v[l] - v[k] );
                    poly[np][0] = cross[nc][0] = px[k] + t * ( px[l] - px[k] );
                    poly[np][1] = cross[nc][1] = py[k] + t * ( py[l] - py[k] );
                    ++np;
                    ++nc;
                }
            }
            double a = 0.0;
            for ( int k = 0; k < np; ++k )
            {
                const int l = ( k + 1 ) % np;
                a += poly[k][0] * poly[l][1] - poly[l][0] * poly[k][1];
            }
            area += 0.5 * std::fabs( a ) * cell * cell;
            auto segment = [&]( int p, int q ) {
                return std::hypot( cross[p][0] - cross[q][0], cross[p][1] - cross[q][1] ) * cell;
            };
            if ( nc == 2 )
                perimeter += segment( 0, 1 );
            else if ( nc == 4 )
            {
                const double centre = 0.25 * ( v[0] + v[1] + v[2] + v[3] );
                const bool joined = ( centre > 0.5 ) == ( v[0] > 0.5 );
                perimeter +=
                    joined ? segment( 0, 1 ) + segment( 2, 3 ) : segment( 0, 3 ) + segment( 1, 2 );
            }
        }
}

//! Volume and surface area of {c > 1/2} of a field sampled on an nx x ny x nz grid of spacing
//! `cell` (marching tetrahedra, see the file comment).
inline void contour_3d( const std::vector<double>& c, int nx, int ny, int nz, double cell,
                        double& volume, double& surface )
{
    volume = surface = 0.0;
    auto at = [&]( int i, int j, int k ) {
        return c[( static_cast<std::size_t>( k ) * ny + j ) * nx + i];
    };
    // Cube corner b (bit 0: +x, bit 1: +y, bit 2: +z). The six Kuhn tetrahedra run from corner
    // 0 to corner 7 adding one axis at a time, in each of the six orders.
    static const int orders[6][3] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 },
                                      { 1, 2, 0 }, { 2, 0, 1 }, { 2, 1, 0 } };
    using P = std::array<double, 3>;
    auto sub = []( const P& a, const P& b ) { return P{ a[0] - b[0], a[1] - b[1], a[2] - b[2] }; };
    auto cross = []( const P& a, const P& b ) {
        return P{ a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
    };
    auto dot = []( const P& a, const P& b ) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
    for ( int k = 0; k + 1 < nz; ++k )
        for ( int j = 0; j + 1 < ny; ++j )
            for ( int i = 0; i + 1 < nx; ++i )
            {
                double corner[8];
                int inside = 0;
                for ( int b = 0; b < 8; ++b )
                {
                    corner[b] = at( i + ( b & 1 ), j + ( ( b >> 1 ) & 1 ), k + ( ( b >> 2 ) & 1 ) );
                    inside += corner[b] > 0.5 ? 1 : 0;
                }
                if ( inside == 0 || inside == 8 )
                    continue;
                for ( const auto& order : orders )
                {
                    int ids[4] = { 0, 0, 0, 0 };
                    for ( int s = 0; s < 3; ++s )
                        ids[s + 1] = ids[s] | ( 1 << order[s] );
                    P p[4];
                    double v[4];
                    std::vector<int> in, out;
                    for ( int s = 0; s < 4; ++s )
                    {
                        // coordinates in cells relative to the grid origin
                        p[s] =
                            P{ double( i + ( ids[s] & 1 ) ), double( j + ( ( ids[s] >> 1 ) & 1 ) ),
                               double( k + ( ( ids[s] >> 2 ) & 1 ) ) };
                        v[s] = corner[ids[s]];
                        ( v[s] > 0.5 ? in : out ).push_back( s );
                    }
                    if ( in.empty() || out.empty() )
                        continue;
                    auto crossing = [&]( int a, int b ) {
                        const double t = ( 0.5 - v[a] ) / ( v[b] - v[a] );
                        return P{ p[a][0] + t * ( p[b][0] - p[a][0] ),
                                  p[a][1] + t * ( p[b][1] - p[a][1] ),
                                  p[a][2] + t * ( p[b][2] - p[a][2] ) };
                    };
                    // outward: from the inside corners towards the outside ones
                    P towards = { 0, 0, 0 };
                    for ( int s : out )
                        for ( int d = 0; d < 3; ++d )
                            towards[d] += p[s][d] / double( out.size() );
                    for ( int s : in )
                        for ( int d = 0; d < 3; ++d )
                            towards[d] -= p[s][d] / double( in.size() );
                    auto triangle = [&]( P a, P b, P q ) {
                        P n = cross( sub( b, a ), sub( q, a ) );
                        if ( dot( n, towards ) < 0.0 )
                        {
                            std::swap( b, q );
                            n = P{ -n[0], -n[1], -n[2] };
                        }
                        surface += 0.5 * std::sqrt( dot( n, n ) ) * cell * cell;
                        volume += dot( a, cross( b, q ) ) / 6.0 * cell * cell * cell;
                    };
                    if ( in.size() == 1 || out.size() == 1 )
                    {
                        const bool lone_in = in.size() == 1;
                        const int lone = lone_in ? in[0] : out[0];
                        const std::vector<int>& rest = lone_in ? out : in;
                        triangle( crossing( lone, rest[0] ), crossing( lone, rest[1] ),
                                  crossing( lone, rest[2] ) );
                    }
                    else
                    {
                        // a quad: crossings on in0-out0, in0-out1, in1-out1, in1-out0 in order
                        const P q0 = crossing( in[0], out[0] ), q1 = crossing( in[0], out[1] );
                        const P q2 = crossing( in[1], out[1] ), q3 = crossing( in[1], out[0] );
                        triangle( q0, q1, q2 );
                        triangle( q0, q2, q3 );
                    }
                }
            }
    volume = std::fabs( volume );
}

} // namespace impl

//! Connected pieces of the particles with `member[i] != 0` (links shorter than `radius`).
template <class Real>
int count_clusters( int dim, std::size_t n, const Real* positions, const char* member,
                    double radius )
{
    std::vector<std::size_t> ids;
    for ( std::size_t i = 0; i < n; ++i )
        if ( member[i] )
            ids.push_back( i );
    if ( ids.empty() )
        return 0;
    auto coord = [&]( std::size_t i, int d ) {
        return d < dim ? static_cast<long long>(
                             std::floor( static_cast<double>( positions[i * dim + d] ) / radius ) )
                       : 0LL;
    };
    std::unordered_map<long long, std::vector<std::size_t>> cells;
    for ( std::size_t k = 0; k < ids.size(); ++k )
        cells[impl::cell_key( coord( ids[k], 0 ), coord( ids[k], 1 ), coord( ids[k], 2 ) )]
            .push_back( k );
    std::vector<int> label( ids.size(), -1 );
    std::vector<std::size_t> stack;
    const long long kz = dim == 3 ? 1 : 0;
    int count = 0;
    for ( std::size_t seed = 0; seed < ids.size(); ++seed )
    {
        if ( label[seed] >= 0 )
            continue;
        label[seed] = count;
        stack.assign( 1, seed );
        while ( !stack.empty() )
        {
            const std::size_t k = stack.back();
            stack.pop_back();
            const std::size_t i = ids[k];
            const long long c[3] = { coord( i, 0 ), coord( i, 1 ), coord( i, 2 ) };
            for ( long long e = -kz; e <= kz; ++e )
                for ( long long b = -1; b <= 1; ++b )
                    for ( long long a = -1; a <= 1; ++a )
                    {
                        const auto it =
                            cells.find( impl::cell_key( c[0] + a, c[1] + b, c[2] + e ) );
                        if ( it == cells.end() )
                            continue;
                        for ( std::size_t m : it->second )
                        {
                            if ( label[m] >= 0 )
                                continue;
                            double d2 = 0.0;
                            for ( int d = 0; d < dim; ++d )
                            {
                                const double x = static_cast<double>( positions[i * dim + d] ) -
                                                 static_cast<double>( positions[ids[m] * dim + d] );
                                d2 += x * x;
                            }
                            if ( d2 < radius * radius )
                            {
                                label[m] = count;
                                stack.push_back( m );
                            }
                        }
                    }
        }
        ++count;
    }
    return count;
}

//! Contour measures and clusters of the particles with `member[i] != 0` among `n` fluid
//! particles (see the file comment). `weight( r )` is the kernel W of support `h` (any radial
//! kernel: the runner passes the solver's), `rest_volume` the particles' V0, `dx` the spacing.
template <class Real, class Weight>
ShapeMetrics shape_metrics( int dim, std::size_t n, const Real* positions, const char* member,
                            double dx, double h, double rest_volume, const Weight& weight,
                            std::size_t max_samples = std::size_t( 1 ) << 22 )
{
    ShapeMetrics m;
    m.clusters = count_clusters( dim, n, positions, member, 1.5 * dx );
    if ( m.clusters == 0 )
        return m;
    double lo[3] = { 0, 0, 0 }, hi[3] = { 0, 0, 0 };
    bool first = true;
    for ( std::size_t i = 0; i < n; ++i )
    {
        if ( !member[i] )
            continue;
        for ( int d = 0; d < dim; ++d )
        {
            const double x = static_cast<double>( positions[i * dim + d] );
            lo[d] = first ? x : std::min( lo[d], x );
            hi[d] = first ? x : std::max( hi[d], x );
        }
        first = false;
    }
    // Samples from lo - 2h to hi + 2h: the contour lies within h of the members.
    double cell = 0.5 * dx;
    int size[3] = { 1, 1, 1 };
    for ( ;; )
    {
        double samples = 1.0;
        for ( int d = 0; d < dim; ++d )
        {
            size[d] = static_cast<int>( std::ceil( ( hi[d] - lo[d] + 4.0 * h ) / cell ) ) + 1;
            samples *= size[d];
        }
        if ( samples <= static_cast<double>( max_samples ) )
            break;
        cell *= 1.25;
    }
    for ( int d = 0; d < dim; ++d )
        lo[d] -= 2.0 * h;
    const std::size_t total = static_cast<std::size_t>( size[0] ) * size[1] * size[2];
    std::vector<double> num( total, 0.0 ), den( total, 0.0 );
    const int reach = static_cast<int>( h / cell ) + 1;
    for ( std::size_t i = 0; i < n; ++i )
    {
        double x[3] = { 0, 0, 0 };
        int c[3] = { 0, 0, 0 };
        bool near = true;
        for ( int d = 0; d < dim; ++d )
        {
            x[d] = static_cast<double>( positions[i * dim + d] );
            c[d] = static_cast<int>( std::floor( ( x[d] - lo[d] ) / cell ) );
            near = near && c[d] + reach >= 0 && c[d] - reach < size[d];
        }
        if ( !near )
            continue;
        const int r2 = dim == 3 ? reach : 0;
        for ( int e = c[2] - r2; e <= c[2] + r2; ++e )
            for ( int b = c[1] - reach; b <= c[1] + reach; ++b )
                for ( int a = c[0] - reach; a <= c[0] + reach; ++a )
                {
                    if ( a < 0 || b < 0 || e < 0 || a >= size[0] || b >= size[1] || e >= size[2] )
                        continue;
                    const int g[3] = { a, b, e };
                    double q2 = 0.0;
                    for ( int d = 0; d < dim; ++d )
                    {
                        const double s = lo[d] + g[d] * cell - x[d];
                        q2 += s * s;
                    }
                    if ( q2 >= h * h )
                        continue;
                    const double w = rest_volume * weight( std::sqrt( q2 ) );
                    const std::size_t k =
                        ( static_cast<std::size_t>( e ) * size[1] + b ) * size[0] + a;
                    den[k] += w;
                    if ( member[i] )
                        num[k] += w;
                }
    }
    for ( std::size_t k = 0; k < total; ++k )
        num[k] /= std::max( 1.0, den[k] );
    const double pi = 3.14159265358979323846;
    if ( dim == 2 )
    {
        impl::contour_2d( num, size[0], size[1], cell, m.content, m.boundary );
        m.roundness = m.boundary > 0.0 ? 2.0 * std::sqrt( pi * m.content ) / m.boundary : 0.0;
    }
    else
    {
        impl::contour_3d( num, size[0], size[1], size[2], cell, m.content, m.boundary );
        m.roundness = m.boundary > 0.0
                          ? std::cbrt( pi ) * std::pow( 6.0 * m.content, 2.0 / 3.0 ) / m.boundary
                          : 0.0;
    }
    return m;
}

} // namespace io
} // namespace pfsph
