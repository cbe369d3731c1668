#pragma once

//! \file base64.hpp
//! Base64 (RFC 4648, with '=' padding), as VTK XML files use for inline binary data.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace pfsph
{
namespace io
{

//! Appends the base64 encoding of `bytes` bytes at `data` to `out`.
inline void base64_append( std::string& out, const void* data, std::size_t bytes )
{
    static const char alphabet[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const auto* in = static_cast<const std::uint8_t*>( data );
    out.reserve( out.size() + ( bytes + 2 ) / 3 * 4 );
    std::size_t i = 0;
    for ( ; i + 3 <= bytes; i += 3 )
    {
        std::uint32_t word =
            ( std::uint32_t( in[i] ) << 16 ) | ( std::uint32_t( in[i + 1] ) << 8 ) | in[i + 2];
        out += alphabet[( word >> 18 ) & 63];
        out += alphabet[( word >> 12 ) & 63];
        out += alphabet[( word >> 6 ) & 63];
        out += alphabet[word & 63];
    }
    if ( i < bytes )
    {
        std::uint32_t word = std::uint32_t( in[i] ) << 16;
        if ( i + 1 < bytes )
            word |= std::uint32_t( in[i + 1] ) << 8;
        out += alphabet[( word >> 18 ) & 63];
        out += alphabet[( word >> 12 ) & 63];
        out += i + 1 < bytes ? alphabet[( word >> 6 ) & 63] : '=';
        out += '=';
    }
}

//! Decodes base64 text (whitespace ignored); throws `std::invalid_argument` on other characters.
inline std::vector<std::uint8_t> base64_decode( const std::string& text )
{
    std::vector<std::uint8_t> out;
    std::uint32_t word = 0;
    int bits = 0;
    for ( char c : text )
    {
        int value;
        if ( c >= 'A' && c <= 'Z' )
            value = c - 'A';
        else if ( c >= 'a' && c <= 'z' )
            value = c - 'a' + 26;
        else if ( c >= '0' && c <= '9' )
            value = c - '0' + 52;
        else if ( c == '+' )
            value = 62;
        else if ( c == '/' )
            value = 63;
        else if ( c == '=' )
        {
            // Padding ends one encoded chunk; VTK may concatenate several.
            word = 0;
            bits = 0;
            continue;
        }
        else if ( c == ' ' || c == '\n' || c == '\r' || c == '\t' )
            continue;
        else
            throw std::invalid_argument( std::string( "base64: invalid character '" ) + c + "'" );
        word = ( word << 6 ) | static_cast<std::uint32_t>( value );
        bits += 6;
        if ( bits >= 8 )
        {
            bits -= 8;
            out.push_back( static_cast<std::uint8_t>( ( word >> bits ) & 0xff ) );
        }
    }
    return out;
}

} // namespace io
} // namespace pfsph
