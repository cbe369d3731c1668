#pragma once

//! \file render.hpp
//! A tiny rasteriser for 2D pictures of particles: anti-aliased filled discs, fluid coloured by
//! a scalar through `sequential_color`, solid particles in grey, on a white background.
//! 3D data can be drawn as a side projection by choosing `stride` and the two axes; in such a
//! view a container's front and back walls cover the picture, so pass only the solids to show
//! (fluid is drawn over solids).

#include "pfsph/io/colormap.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

namespace pfsph
{
namespace io
{

//! An 8-bit RGB image, rows top to bottom, 3 bytes per pixel.
struct Image
{
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgb;

    Image() = default;
    Image( int w, int h, Rgb background = Rgb{ 255, 255, 255 } )
        : width( w ), height( h ), rgb( static_cast<std::size_t>( w ) * h * 3 )
    {
        for ( std::size_t p = 0; p < rgb.size(); p += 3 )
        {
            rgb[p] = background.r;
            rgb[p + 1] = background.g;
            rgb[p + 2] = background.b;
        }
    }

    Rgb pixel( int x, int y ) const
    {
        const std::uint8_t* p = &rgb[( static_cast<std::size_t>( y ) * width + x ) * 3];
        return Rgb{ p[0], p[1], p[2] };
    }

    //! Blends `color` over pixel (x, y) with opacity `alpha` in [0, 1]; ignores outside pixels.
    void blend( int x, int y, Rgb color, double alpha )
    {
        if ( x < 0 || y < 0 || x >= width || y >= height )
            return;
        std::uint8_t* p = &rgb[( static_cast<std::size_t>( y ) * width + x ) * 3];
        const std::uint8_t c[3] = { color.r, color.g, color.b };
        for ( int k = 0; k < 3; ++k )
            p[k] = static_cast<std::uint8_t>( std::lround( p[k] + alpha * ( c[k] - p[k] ) ) );
    }

    //! Draws a filled disc of `radius` pixels centred at (cx, cy) in pixel coordinates (pixel
    //! centres at half-integers), with a one-pixel anti-aliased rim.
    void fill_disc( double cx, double cy, double radius, Rgb color )
    {
        const int x0 = static_cast<int>( std::floor( cx - radius - 1.0 ) );
        const int x1 = static_cast<int>( std::ceil( cx + radius + 1.0 ) );
        const int y0 = static_cast<int>( std::floor( cy - radius - 1.0 ) );
        const int y1 = static_cast<int>( std::ceil( cy + radius + 1.0 ) );
        for ( int y = std::max( y0, 0 ); y <= std::min( y1, height - 1 ); ++y )
            for ( int x = std::max( x0, 0 ); x <= std::min( x1, width - 1 ); ++x )
            {
                const double d = std::hypot( x + 0.5 - cx, y + 0.5 - cy );
                const double coverage = std::min( 1.0, std::max( 0.0, radius + 0.5 - d ) );
                if ( coverage > 0.0 )
                    blend( x, y, color, coverage );
            }
    }
};

//! Options of `render_particles_2d`.
struct RenderOptions
{
    double value_min = 0.0;       //!< value drawn darkest; with value_max, auto range if min >= max
    double value_max = 0.0;       //!< value drawn brightest
    double particle_radius = 0.0; //!< disc radius in world units; <= 0: 1.5 pixels
    double margin = 0.0;          //!< world-unit border around the box (to show walls outside it)
    int stride = 2;               //!< components per position (and per box corner): 2, or 3 for 3D
    int axis_x = 0;               //!< component drawn left to right
    int axis_y = 1;               //!< component drawn bottom to top
    const double* solid_positions = nullptr; //!< solid particles (drawn grey), `stride` each
    std::size_t solid_count = 0;
    Rgb solid_color = Rgb{ 150, 150, 150 };
};

//! Draws `n` particles (`positions`: `options.stride` components each) coloured by `values`
//! (nullptr: one colour) into an image `width` pixels wide showing the box [box_min, box_max]
//! (`stride` components each) plus `options.margin`; the height keeps the aspect ratio.
inline Image render_particles_2d( const double* positions, const double* values, std::size_t n,
                                  const double* box_min, const double* box_max, int width,
                                  const RenderOptions& options = {} )
{
    const int ax = options.axis_x;
    const int ay = options.axis_y;
    if ( width < 1 || options.stride < 2 || ax < 0 || ay < 0 || ax >= options.stride ||
         ay >= options.stride )
        throw std::invalid_argument( "render_particles_2d: bad width, stride or axes" );
    const double x0 = box_min[ax] - options.margin;
    const double y0 = box_min[ay] - options.margin;
    const double x1 = box_max[ax] + options.margin;
    const double y1 = box_max[ay] + options.margin;
    if ( !( x1 > x0 && y1 > y0 ) )
        throw std::invalid_argument( "render_particles_2d: empty box" );
    const double scale = width / ( x1 - x0 ); // pixels per world unit
    const int height = std::max( 1, static_cast<int>( std::lround( ( y1 - y0 ) * scale ) ) );
    Image image( width, height );
    const double radius = options.particle_radius > 0.0 ? options.particle_radius * scale : 1.5;

    auto draw = [&]( const double* p, Rgb color ) {
        image.fill_disc( ( p[ax] - x0 ) * scale, ( y1 - p[ay] ) * scale, radius, color );
    };
    for ( std::size_t i = 0; i < options.solid_count; ++i )
        draw( options.solid_positions + i * options.stride, options.solid_color );

    double lo = options.value_min;
    double hi = options.value_max;
    if ( values != nullptr && !( lo < hi ) )
    {
        lo = std::numeric_limits<double>::infinity();
        hi = -lo;
        for ( std::size_t i = 0; i < n; ++i )
            if ( std::isfinite( values[i] ) )
            {
                lo = std::min( lo, values[i] );
                hi = std::max( hi, values[i] );
            }
    }
    for ( std::size_t i = 0; i < n; ++i )
    {
        double t = 0.35;
        if ( values != nullptr )
            t = hi > lo ? ( values[i] - lo ) / ( hi - lo ) : 0.5;
        draw( positions + i * options.stride, sequential_color( t ) );
    }
    return image;
}

} // namespace io
} // namespace pfsph
