#pragma once

//! \file colormap.hpp
//! A perceptual sequential colormap, dark violet through blue, teal and green to yellow, in the
//! spirit of matplotlib's viridis (own control points: lightness rises monotonically, so the
//! order of values reads correctly in greyscale and for colour-blind viewers).

#include <cmath>
#include <cstdint>

namespace pfsph
{
namespace io
{

//! An 8-bit RGB colour.
struct Rgb
{
    std::uint8_t r = 0;
    std::uint8_t g = 0;
    std::uint8_t b = 0;
};

//! Colour of `t` in [0, 1] (clamped; NaN gives grey), piecewise linear between 9 control
//! points.
inline Rgb sequential_color( double t )
{
    static const std::uint8_t points[9][3] = {
        { 72, 12, 92 },   { 72, 42, 122 },  { 62, 72, 138 },  { 50, 100, 142 }, { 36, 128, 140 },
        { 34, 156, 132 }, { 78, 184, 106 }, { 158, 208, 62 }, { 248, 228, 40 } };
    if ( std::isnan( t ) )
        return Rgb{ 128, 128, 128 };
    t = t < 0.0 ? 0.0 : ( t > 1.0 ? 1.0 : t );
    const double x = t * 8.0;
    int i = static_cast<int>( x );
    if ( i > 7 )
        i = 7;
    const double f = x - i;
    auto mix = [&]( int c ) {
        return static_cast<std::uint8_t>(
            std::lround( points[i][c] + f * ( points[i + 1][c] - points[i][c] ) ) );
    };
    return Rgb{ mix( 0 ), mix( 1 ), mix( 2 ) };
}

} // namespace io
} // namespace pfsph
