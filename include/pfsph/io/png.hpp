#pragma once

//! \file png.hpp
//! A minimal PNG encoder (8-bit RGB, no interlace, filter type 0 on every row): IHDR, one
//! IDAT compressed with zlib's `compress2`, IEND; chunk CRCs from zlib's `crc32`. Includes the
//! rasteriser (render.hpp), so `write_png( path, render_particles_2d( ... ) )` is one line.
//! \see https://www.w3.org/TR/png/

#include "pfsph/io/atomic_file.hpp"
#include "pfsph/io/render.hpp"

#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace pfsph
{
namespace io
{

namespace impl
{

inline void put_u32( std::vector<std::uint8_t>& out, std::uint32_t value )
{
    out.push_back( static_cast<std::uint8_t>( value >> 24 ) );
    out.push_back( static_cast<std::uint8_t>( value >> 16 ) );
    out.push_back( static_cast<std::uint8_t>( value >> 8 ) );
    out.push_back( static_cast<std::uint8_t>( value ) );
}

//! Appends a chunk: length, type, data, CRC-32 of type and data.
inline void put_chunk( std::vector<std::uint8_t>& out, const char type[4],
                       const std::vector<std::uint8_t>& data )
{
    put_u32( out, static_cast<std::uint32_t>( data.size() ) );
    const std::size_t start = out.size();
    out.insert( out.end(), type, type + 4 );
    out.insert( out.end(), data.begin(), data.end() );
    uLong crc = crc32( 0L, Z_NULL, 0 );
    crc = crc32( crc, out.data() + start, static_cast<uInt>( out.size() - start ) );
    put_u32( out, static_cast<std::uint32_t>( crc ) );
}

} // namespace impl

//! Encodes a `width` x `height` RGB8 image (`rgb`: rows top to bottom, 3 bytes per pixel) as a
//! PNG file in memory.
inline std::vector<std::uint8_t> encode_png( int width, int height, const std::uint8_t* rgb,
                                             int compression_level = 6 )
{
    if ( width < 1 || height < 1 || rgb == nullptr )
        throw IoError( "png: empty image" );
    std::vector<std::uint8_t> out = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };

    std::vector<std::uint8_t> header;
    impl::put_u32( header, static_cast<std::uint32_t>( width ) );
    impl::put_u32( header, static_cast<std::uint32_t>( height ) );
    header.insert( header.end(),
                   { 8, 2, 0, 0, 0 } ); // depth 8, RGB, deflate, filter 0, no interlace
    impl::put_chunk( out, "IHDR", header );

    const std::size_t row = static_cast<std::size_t>( width ) * 3;
    std::vector<std::uint8_t> raw( ( row + 1 ) * static_cast<std::size_t>( height ) );
    for ( int y = 0; y < height; ++y )
    {
        std::uint8_t* line = &raw[y * ( row + 1 )];
        line[0] = 0; // filter type None
        std::copy( rgb + y * row, rgb + ( y + 1 ) * row, line + 1 );
    }
    uLongf length = compressBound( static_cast<uLong>( raw.size() ) );
    std::vector<std::uint8_t> compressed( length );
    if ( compress2( compressed.data(), &length, raw.data(), static_cast<uLong>( raw.size() ),
                    compression_level ) != Z_OK )
        throw IoError( "png: zlib compression failed" );
    compressed.resize( length );
    impl::put_chunk( out, "IDAT", compressed );
    impl::put_chunk( out, "IEND", {} );
    return out;
}

//! Writes `image` as a PNG file at `path`, atomically.
inline void write_png( const std::filesystem::path& path, const Image& image )
{
    const std::vector<std::uint8_t> png = encode_png( image.width, image.height, image.rgb.data() );
    write_file_atomic( path, [&]( std::ostream& out ) {
        out.write( reinterpret_cast<const char*>( png.data() ),
                   static_cast<std::streamsize>( png.size() ) );
    } );
}

} // namespace io
} // namespace pfsph
