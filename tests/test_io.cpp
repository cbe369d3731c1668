//! Tests of the output layer: atomic writes, run directories, diagnostics, VTK XML (.vtu/.pvd) read
//! back, CSV, PNG decoded with zlib (signature, chunk CRCs, pixels), and the rasteriser, in 2D and
//! 3D.

#include "pfsph/io/atomic_file.hpp"
#include "pfsph/io/base64.hpp"
#include "pfsph/io/colormap.hpp"
#include "pfsph/io/csv.hpp"
#include "pfsph/io/diagnostics.hpp"
#include "pfsph/io/output_directory.hpp"
#include "pfsph/io/png.hpp"
#include "pfsph/io/render.hpp"
#include "pfsph/io/vtk.hpp"

#include "test_files.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{

namespace fs = std::filesystem;
using namespace pfsph::io;

using pfsph_test::read_text;

//! A fresh, empty directory for one test.
fs::path scratch( const std::string& name )
{
    return pfsph_test::scratch_directory( "io", name );
}

std::uint32_t get_u32( const std::uint8_t* p )
{
    return ( std::uint32_t( p[0] ) << 24 ) | ( std::uint32_t( p[1] ) << 16 ) |
           ( std::uint32_t( p[2] ) << 8 ) | p[3];
}

// ---- atomic files --------------------------------------------------------------------------

TEST( AtomicFile, ReplacesOnSuccess )
{
    fs::path dir = scratch( "atomic_ok" );
    write_file_atomic( dir / "a.txt", std::string( "old" ) );
    write_file_atomic( dir / "a.txt", std::string( "new content" ) );
    EXPECT_EQ( read_text( dir / "a.txt" ), "new content" );
    EXPECT_FALSE( fs::exists( temporary_path( dir / "a.txt" ) ) );
}

TEST( AtomicFile, ThrowingWriterLeavesOldFileIntact )
{
    fs::path dir = scratch( "atomic_throw" );
    write_file_atomic( dir / "a.txt", std::string( "good old data" ) );
    EXPECT_THROW( write_file_atomic( dir / "a.txt",
                                     []( std::ostream& out ) {
                                         out << "half-writ";
                                         out.flush();
                                         throw std::runtime_error( "crash midway" );
                                     } ),
                  std::runtime_error );
    EXPECT_EQ( read_text( dir / "a.txt" ), "good old data" );
    EXPECT_FALSE( fs::exists( temporary_path( dir / "a.txt" ) ) );
}

TEST( AtomicFile, UnwritableDirectoryThrowsNamingPath )
{
    fs::path dir = scratch( "atomic_missing" ) / "no" / "such" / "dir";
    try
    {
        write_file_atomic( dir / "a.txt", std::string( "x" ) );
        ADD_FAILURE() << "no IoError";
    }
    catch ( const IoError& error )
    {
        EXPECT_NE( std::string( error.what() ).find( "a.txt" ), std::string::npos );
    }
}

TEST( AtomicFile, PrepareOutputDirectory )
{
    fs::path dir = scratch( "prepare" );
    fs::path nested = dir / "out" / "run" / "frames";
    EXPECT_EQ( prepare_output_directory( nested ), nested );
    EXPECT_TRUE( fs::is_directory( nested ) );
    EXPECT_NO_THROW( prepare_output_directory( nested ) ); // exists already
    write_file_atomic( dir / "file", std::string( "x" ) );
    EXPECT_THROW( prepare_output_directory( dir / "file" ), IoError );
}

// ---- base64 --------------------------------------------------------------------------------

TEST( Base64, RoundTripsAllLengths )
{
    std::string encoded;
    base64_append( encoded, "Man", 3 );
    EXPECT_EQ( encoded, "TWFu" );
    encoded.clear();
    base64_append( encoded, "Ma", 2 );
    EXPECT_EQ( encoded, "TWE=" );
    for ( std::size_t n = 0; n < 20; ++n )
    {
        std::vector<std::uint8_t> data( n );
        for ( std::size_t i = 0; i < n; ++i )
            data[i] = static_cast<std::uint8_t>( 37 * i + 11 );
        std::string text;
        base64_append( text, data.data(), n );
        EXPECT_EQ( base64_decode( text ), data ) << n;
    }
}

// ---- VTK -----------------------------------------------------------------------------------

//! Minimal XML reader for the tests: the attribute `name` of the first element `tag` at or
//! after `from`, and the text content of that element.
struct XmlElement
{
    std::size_t end = std::string::npos;
    std::string attributes;
    std::string content;

    std::string attribute( const std::string& name ) const
    {
        std::size_t at = attributes.find( " " + name + "=\"" );
        if ( at == std::string::npos )
            return "";
        at += name.size() + 3;
        return attributes.substr( at, attributes.find( '"', at ) - at );
    }
};

XmlElement find_element( const std::string& xml, const std::string& tag, std::size_t from = 0 )
{
    XmlElement element;
    std::size_t open = xml.find( "<" + tag + " ", from );
    if ( open == std::string::npos )
        return element;
    std::size_t close = xml.find( '>', open );
    element.attributes = xml.substr( open + tag.size() + 1, close - open - tag.size() - 1 );
    std::size_t end = xml.find( "</" + tag + ">", close );
    element.content = xml.substr( close + 1, end - close - 1 );
    element.end = end;
    return element;
}

//! Checks that start and end tags nest properly.
bool tags_balanced( const std::string& xml )
{
    std::vector<std::string> stack;
    for ( std::size_t at = xml.find( '<' ); at != std::string::npos; at = xml.find( '<', at + 1 ) )
    {
        if ( xml.compare( at, 2, "<?" ) == 0 )
            continue;
        std::size_t close = xml.find( '>', at );
        std::string tag = xml.substr( at + 1, close - at - 1 );
        bool self_closing = !tag.empty() && tag.back() == '/';
        std::string name = tag.substr( 0, tag.find_first_of( " /" ) );
        if ( tag[0] == '/' )
        {
            if ( stack.empty() || stack.back() != tag.substr( 1 ) )
                return false;
            stack.pop_back();
        }
        else if ( !self_closing )
            stack.push_back( name );
    }
    return stack.empty();
}

//! Decodes the content of a binary DataArray (either layout) into raw bytes.
std::vector<std::uint8_t> decode_array( const std::string& content, bool compressed )
{
    std::string text;
    for ( char c : content )
        if ( !std::isspace( static_cast<unsigned char>( c ) ) )
            text += c;
    if ( !compressed )
    {
        std::vector<std::uint8_t> bytes = base64_decode( text );
        std::uint64_t count;
        std::memcpy( &count, bytes.data(), 8 );
        EXPECT_EQ( count, bytes.size() - 8 );
        return std::vector<std::uint8_t>( bytes.begin() + 8, bytes.end() );
    }
    // Header first (its own base64 chunk): 8 * (3 + blocks) bytes.
    std::vector<std::uint8_t> first = base64_decode( text.substr( 0, 16 ) );
    std::uint64_t blocks;
    std::memcpy( &blocks, first.data(), 8 );
    std::size_t header_bytes = 8 * ( 3 + blocks );
    std::size_t header_chars = ( header_bytes + 2 ) / 3 * 4;
    std::vector<std::uint8_t> header = base64_decode( text.substr( 0, header_chars ) );
    std::vector<std::uint64_t> h( 3 + blocks );
    std::memcpy( h.data(), header.data(), header_bytes );
    std::vector<std::uint8_t> data = base64_decode( text.substr( header_chars ) );
    std::vector<std::uint8_t> out;
    std::size_t offset = 0;
    for ( std::uint64_t b = 0; b < blocks; ++b )
    {
        uLongf size = b + 1 == blocks && h[2] != 0 ? h[2] : h[1];
        std::vector<std::uint8_t> block( size );
        EXPECT_EQ( uncompress( block.data(), &size, data.data() + offset, h[3 + b] ), Z_OK );
        out.insert( out.end(), block.begin(), block.begin() + size );
        offset += h[3 + b];
    }
    EXPECT_EQ( offset, data.size() );
    return out;
}

template <class T>
std::vector<T> as( const std::vector<std::uint8_t>& bytes )
{
    std::vector<T> values( bytes.size() / sizeof( T ) );
    std::memcpy( values.data(), bytes.data(), values.size() * sizeof( T ) );
    return values;
}

class VtkTest : public ::testing::TestWithParam<std::tuple<int, bool>>
{};

INSTANTIATE_TEST_SUITE_P( DimsAndCompression, VtkTest,
                          ::testing::Combine( ::testing::Values( 2, 3 ), ::testing::Bool() ),
                          []( const auto& info ) {
                              return std::to_string( std::get<0>( info.param ) ) + "D_" +
                                     ( std::get<1>( info.param ) ? "zlib" : "raw" );
                          } );

TEST_P( VtkTest, VtuReadsBack )
{
    const int dim = std::get<0>( GetParam() );
    const bool compress = std::get<1>( GetParam() );
    const std::size_t n = 1000;
    std::vector<double> x( dim * n ), v( dim * n ), rho( n );
    std::vector<std::int32_t> phase( n );
    for ( std::size_t i = 0; i < n; ++i )
    {
        for ( int d = 0; d < dim; ++d )
        {
            x[i * dim + d] = 0.01 * i + d;
            v[i * dim + d] = -1.0 * i - d;
        }
        rho[i] = 1000.0 + i;
        phase[i] = static_cast<std::int32_t>( i % 3 );
    }
    fs::path dir = scratch( "vtu_" + std::to_string( dim ) + ( compress ? "z" : "r" ) );
    VtuOptions options;
    options.compress = compress;
    options.time = 0.25;
    write_vtu( dir / "frame.vtu", dim, n, PointArray( "Points", x.data(), dim ),
               { PointArray( "velocity", v.data(), dim ), PointArray( "density", rho.data() ),
                 PointArray( "phase", phase.data() ) },
               options );
    const std::string xml = read_text( dir / "frame.vtu" );
    ASSERT_EQ( xml.rfind( "<?xml", 0 ), 0u );
    EXPECT_TRUE( tags_balanced( xml ) );
    XmlElement file = find_element( xml, "VTKFile" );
    EXPECT_EQ( file.attribute( "type" ), "UnstructuredGrid" );
    EXPECT_EQ( file.attribute( "header_type" ), "UInt64" );
    EXPECT_EQ( file.attribute( "compressor" ), compress ? "vtkZLibDataCompressor" : "" );
    XmlElement piece = find_element( xml, "Piece" );
    EXPECT_EQ( piece.attribute( "NumberOfPoints" ), std::to_string( n ) );
    EXPECT_EQ( piece.attribute( "NumberOfCells" ), std::to_string( n ) );

    std::size_t at = 0;
    int arrays = 0;
    for ( XmlElement array = find_element( xml, "DataArray" ); array.end != std::string::npos;
          array = find_element( xml, "DataArray", at ) )
    {
        at = array.end;
        ++arrays;
        const std::string name = array.attribute( "Name" );
        std::vector<std::uint8_t> bytes = decode_array( array.content, compress );
        SCOPED_TRACE( name );
        if ( name == "TimeValue" )
            EXPECT_EQ( as<double>( bytes ), std::vector<double>{ 0.25 } );
        else if ( name == "Points" || name == "velocity" )
        {
            EXPECT_EQ( array.attribute( "NumberOfComponents" ), "3" ); // padded in 2D
            std::vector<double> values = as<double>( bytes );
            ASSERT_EQ( values.size(), 3 * n );
            const std::vector<double>& in = name == "Points" ? x : v;
            for ( std::size_t i = 0; i < n; ++i )
                for ( int d = 0; d < 3; ++d )
                    ASSERT_EQ( values[3 * i + d], d < dim ? in[i * dim + d] : 0.0 );
        }
        else if ( name == "density" )
            EXPECT_EQ( as<double>( bytes ), rho );
        else if ( name == "phase" )
        {
            EXPECT_EQ( array.attribute( "type" ), "Int32" );
            EXPECT_EQ( as<std::int32_t>( bytes ), phase );
        }
        else if ( name == "connectivity" || name == "offsets" )
        {
            std::vector<std::int64_t> values = as<std::int64_t>( bytes );
            ASSERT_EQ( values.size(), n );
            EXPECT_EQ( values.back(),
                       name == "offsets" ? std::int64_t( n ) : std::int64_t( n - 1 ) );
        }
        else if ( name == "types" )
            EXPECT_EQ( bytes, std::vector<std::uint8_t>( n, 1 ) );
        else
            ADD_FAILURE() << "unexpected array " << name;
    }
    EXPECT_EQ( arrays, 8 );
}

TEST_P( VtkTest, EmptyFrameIsWellFormed )
{
    const int dim = std::get<0>( GetParam() );
    fs::path dir = scratch( "vtu_empty" + std::to_string( dim ) );
    VtuOptions options;
    options.compress = std::get<1>( GetParam() );
    write_vtu( dir / "empty.vtu", dim, 0,
               PointArray( "Points", static_cast<const float*>( nullptr ), dim ), {}, options );
    const std::string xml = read_text( dir / "empty.vtu" );
    EXPECT_TRUE( tags_balanced( xml ) );
    EXPECT_EQ( find_element( xml, "Piece" ).attribute( "NumberOfPoints" ), "0" );
    XmlElement points = find_element( xml, "DataArray", xml.find( "<Points>" ) );
    EXPECT_EQ( points.attribute( "Name" ), "Points" );
    EXPECT_EQ( points.attribute( "type" ), "Float32" );
}

TEST_P( VtkTest, SeriesWritesFramesAndCollection )
{
    const int dim = std::get<0>( GetParam() );
    fs::path dir = scratch( "series" + std::to_string( dim ) ) / "out";
    std::vector<float> x( dim * 4, 0.5f );
    VtuOptions options;
    options.compress = std::get<1>( GetParam() );
    VtkSeries series( dir, "fluid", options );
    for ( int frame = 0; frame < 3; ++frame )
    {
        fs::path file =
            series.write_frame( 0.1 * frame, dim, 4, PointArray( "Points", x.data(), dim ), {} );
        EXPECT_TRUE( fs::exists( file ) );
        // The collection is complete after every frame.
        const std::string pvd = read_text( dir / "fluid.pvd" );
        EXPECT_TRUE( tags_balanced( pvd ) );
        std::size_t entries = 0;
        for ( std::size_t at = pvd.find( "<DataSet" ); at != std::string::npos;
              at = pvd.find( "<DataSet", at + 1 ) )
            ++entries;
        EXPECT_EQ( entries, static_cast<std::size_t>( frame + 1 ) );
    }
    const std::string pvd = read_text( dir / "fluid.pvd" );
    EXPECT_NE( pvd.find( "type=\"Collection\"" ), std::string::npos );
    EXPECT_NE( pvd.find( "timestep=\"0.20000000000000001\"" ), std::string::npos ) << pvd;
    EXPECT_NE( pvd.find( "file=\"fluid_000002.vtu\"" ), std::string::npos ) << pvd;
    EXPECT_TRUE( fs::exists( dir / "fluid_000000.vtu" ) );
    EXPECT_FALSE( fs::exists( temporary_path( dir / "fluid.pvd" ) ) );
}

// ---- CSV -----------------------------------------------------------------------------------

TEST( Csv, HeaderRowsAndFlush )
{
    fs::path dir = scratch( "csv" );
    CsvWriter csv( dir / "diagnostics.csv", { "time", "steps", "kinetic_energy" } );
    EXPECT_EQ( read_text( dir / "diagnostics.csv" ), "time,steps,kinetic_energy\n" );
    csv.write_row( { 0.0, 1.0, 0.5 } );
    // Flushed at once: readable while the writer is still open.
    EXPECT_EQ( read_text( dir / "diagnostics.csv" ), "time,steps,kinetic_energy\n0,1,0.5\n" );
    csv.write_row( { 0.125, 12345678.0, std::nan( "" ) } );
    EXPECT_EQ( csv.rows(), 2u );
    EXPECT_EQ( read_text( dir / "diagnostics.csv" ),
               "time,steps,kinetic_energy\n0,1,0.5\n0.125,12345678,nan\n" );
    EXPECT_THROW( csv.write_row( { 1.0, 2.0 } ), std::invalid_argument );
}

TEST( Csv, RejectsBadColumnsAndPaths )
{
    fs::path dir = scratch( "csv_bad" );
    EXPECT_THROW( CsvWriter( dir / "a.csv", { "a,b" } ), std::invalid_argument );
    EXPECT_THROW( CsvWriter( dir / "a.csv", { "a", "a" } ), std::invalid_argument );
    EXPECT_THROW( CsvWriter( dir / "a.csv", {} ), std::invalid_argument );
    EXPECT_THROW( CsvWriter( dir / "missing" / "a.csv", { "a" } ), IoError );
}

// ---- PNG -----------------------------------------------------------------------------------

//! A decoded PNG: checks signature, chunk order and every CRC; returns the RGB pixels.
struct DecodedPng
{
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgb;
};

DecodedPng decode_png( const std::vector<std::uint8_t>& png )
{
    DecodedPng image;
    const std::uint8_t signature[8] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };
    EXPECT_EQ( std::memcmp( png.data(), signature, 8 ), 0 );
    std::size_t at = 8;
    std::vector<std::string> types;
    std::vector<std::uint8_t> idat;
    while ( at + 12 <= png.size() )
    {
        std::uint32_t length = get_u32( &png[at] );
        std::string type( reinterpret_cast<const char*>( &png[at + 4] ), 4 );
        uLong crc = crc32( crc32( 0L, Z_NULL, 0 ), &png[at + 4], length + 4 );
        EXPECT_EQ( get_u32( &png[at + 8 + length] ), crc ) << type;
        const std::uint8_t* data = &png[at + 8];
        if ( type == "IHDR" )
        {
            EXPECT_EQ( length, 13u );
            image.width = static_cast<int>( get_u32( data ) );
            image.height = static_cast<int>( get_u32( data + 4 ) );
            EXPECT_EQ( data[8], 8 );  // bit depth
            EXPECT_EQ( data[9], 2 );  // RGB
            EXPECT_EQ( data[12], 0 ); // no interlace
        }
        if ( type == "IDAT" )
            idat.insert( idat.end(), data, data + length );
        types.push_back( type );
        at += 12 + length;
    }
    EXPECT_EQ( at, png.size() );
    EXPECT_GE( types.size(), 3u );
    EXPECT_EQ( types.front(), "IHDR" );
    EXPECT_EQ( types.back(), "IEND" );
    const std::size_t row = static_cast<std::size_t>( image.width ) * 3 + 1;
    std::vector<std::uint8_t> raw( row * image.height );
    uLongf size = raw.size();
    EXPECT_EQ( uncompress( raw.data(), &size, idat.data(), idat.size() ), Z_OK );
    EXPECT_EQ( size, raw.size() );
    for ( int y = 0; y < image.height; ++y )
    {
        EXPECT_EQ( raw[y * row], 0 ); // filter None
        image.rgb.insert( image.rgb.end(), raw.begin() + y * row + 1,
                          raw.begin() + ( y + 1 ) * row );
    }
    return image;
}

TEST( Png, EncodesPixelsExactly )
{
    Image image( 7, 5 );
    image.blend( 3, 2, Rgb{ 10, 20, 30 }, 1.0 );
    image.blend( 6, 4, Rgb{ 255, 0, 0 }, 1.0 );
    DecodedPng png = decode_png( encode_png( image.width, image.height, image.rgb.data() ) );
    EXPECT_EQ( png.width, 7 );
    EXPECT_EQ( png.height, 5 );
    EXPECT_EQ( png.rgb, image.rgb );
    const std::uint8_t* p = &png.rgb[( 2 * 7 + 3 ) * 3];
    EXPECT_EQ( p[0], 10 );
    EXPECT_EQ( p[1], 20 );
    EXPECT_EQ( p[2], 30 );
    EXPECT_EQ( png.rgb[0], 255 ); // white background
}

TEST( Png, WritesFileAtomically )
{
    fs::path dir = scratch( "png" );
    Image image( 16, 9, Rgb{ 1, 2, 3 } );
    write_png( dir / "a.png", image );
    std::string bytes = read_text( dir / "a.png" );
    DecodedPng png = decode_png( std::vector<std::uint8_t>( bytes.begin(), bytes.end() ) );
    EXPECT_EQ( png.rgb, image.rgb );
    EXPECT_FALSE( fs::exists( temporary_path( dir / "a.png" ) ) );
}

// ---- rasteriser and colormap ---------------------------------------------------------------

TEST( Colormap, LightnessRisesMonotonically )
{
    double previous = -1.0;
    for ( int i = 0; i <= 100; ++i )
    {
        Rgb c = sequential_color( i / 100.0 );
        double luma = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
        EXPECT_GT( luma, previous ) << i;
        previous = luma;
    }
    Rgb low = sequential_color( -5.0 );
    Rgb zero = sequential_color( 0.0 );
    EXPECT_EQ( low.r, zero.r );
    Rgb nan = sequential_color( std::nan( "" ) );
    EXPECT_EQ( nan.r, nan.g );
}

class RenderTest : public ::testing::TestWithParam<int>
{};

INSTANTIATE_TEST_SUITE_P( Dims, RenderTest, ::testing::Values( 2, 3 ),
                          []( const auto& info ) { return std::to_string( info.param ) + "D"; } );

TEST_P( RenderTest, DrawsColouredDiscsAndGreySolids )
{
    // A 2D domain [0,2]x[0,1]; in 3D the same picture as the x-z projection.
    const int dim = GetParam();
    const int up = dim - 1;
    std::vector<double> lo( dim, 0.0 ), hi( dim, 1.0 );
    hi[0] = 2.0;
    std::vector<double> fluid( 2 * dim, 0.3 ), solid( dim, 0.5 );
    fluid[0] = 0.5;
    fluid[up] = 0.5; // low value, left
    fluid[dim] = 1.5;
    fluid[dim + up] = 0.5; // high value, right
    solid[0] = 1.0;
    solid[up] = 0.9;
    std::vector<double> values = { 1.0, 3.0 };
    RenderOptions options;
    options.stride = dim;
    options.axis_y = up;
    options.particle_radius = 0.1;
    options.solid_positions = solid.data();
    options.solid_count = 1;
    Image image =
        render_particles_2d( fluid.data(), values.data(), 2, lo.data(), hi.data(), 200, options );
    EXPECT_EQ( image.width, 200 );
    EXPECT_EQ( image.height, 100 );
    Rgb white = image.pixel( 0, 0 );
    EXPECT_EQ( white.r + white.g + white.b, 3 * 255 );
    Rgb left = image.pixel( 50, 50 );
    Rgb right = image.pixel( 150, 50 );
    Rgb expected_left = sequential_color( 0.0 );
    Rgb expected_right = sequential_color( 1.0 );
    EXPECT_EQ( left.r, expected_left.r );
    EXPECT_EQ( left.g, expected_left.g );
    EXPECT_EQ( right.b, expected_right.b );
    Rgb grey = image.pixel( 100, 10 ); // y = 0.9 is near the top
    EXPECT_EQ( grey.r, options.solid_color.r );
    EXPECT_EQ( grey.r, grey.b );
    EXPECT_EQ( image.pixel( 100, 90 ).r, 255 ); // nothing drawn low in the middle

    fs::path dir = scratch( "render" + std::to_string( dim ) );
    write_png( dir / "render.png", image );
    std::string bytes = read_text( dir / "render.png" );
    EXPECT_EQ( decode_png( std::vector<std::uint8_t>( bytes.begin(), bytes.end() ) ).rgb,
               image.rgb );
}

// ---- diagnostics ---------------------------------------------------------------------------

class DiagnosticsTest : public ::testing::TestWithParam<int>
{};

INSTANTIATE_TEST_SUITE_P( Dims, DiagnosticsTest, ::testing::Values( 2, 3 ),
                          []( const auto& info ) { return std::to_string( info.param ) + "D"; } );

TEST_P( DiagnosticsTest, KineticEnergyAndPhaseStatistics )
{
    const int dim = GetParam();
    // Three particles of phase 0 (rest density 1000), one of phase 2 (500); phase 1 is empty.
    std::vector<double> x, v;
    const double px[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 2, 3, 1 }, { 5, 5, 5 } };
    const double pv[4][3] = { { 1, 0, 0 }, { 0, 2, 0 }, { 0, 0, 3 }, { 1, 1, 1 } };
    for ( int i = 0; i < 4; ++i )
        for ( int d = 0; d < dim; ++d )
        {
            x.push_back( px[i][d] );
            v.push_back( pv[i][d] );
        }
    const std::vector<int> phase = { 0, 0, 0, 2 };
    const std::vector<double> rho = { 1000.0, 0.0, 500.0 };
    const double v0 = 0.01;
    const double v2_last = dim == 3 ? 3.0 : 2.0;
    const double v2_third = dim == 3 ? 9.0 : 0.0;
    EXPECT_DOUBLE_EQ( kinetic_energy( dim, 4, v.data(), phase.data(), rho, v0 ),
                      0.5 * 1000 * v0 * ( 1 + 4 + v2_third ) + 0.5 * 500 * v0 * v2_last );
    // float input gives the same sums
    std::vector<float> vf( v.begin(), v.end() );
    EXPECT_NEAR( kinetic_energy( dim, 4, vf.data(), phase.data(), rho, v0 ),
                 kinetic_energy( dim, 4, v.data(), phase.data(), rho, v0 ), 1e-9 );

    const std::vector<PhaseStatistics> stats =
        phase_statistics( dim, 4, x.data(), v.data(), phase.data(), rho, v0 );
    ASSERT_EQ( stats.size(), 3u );
    EXPECT_EQ( stats[0].count, 3u );
    EXPECT_DOUBLE_EQ( stats[0].volume, 3 * v0 );
    EXPECT_DOUBLE_EQ( stats[0].mass, 3 * v0 * 1000 );
    EXPECT_DOUBLE_EQ( stats[0].center_of_mass[0], 1.0 );
    EXPECT_DOUBLE_EQ( stats[0].center_of_mass[1], 1.0 );
    EXPECT_DOUBLE_EQ( stats[0].mean_velocity[1], 2.0 / 3.0 );
    EXPECT_DOUBLE_EQ( stats[0].bbox_min[0], 0.0 );
    EXPECT_DOUBLE_EQ( stats[0].bbox_max[0], 2.0 );
    EXPECT_DOUBLE_EQ( stats[0].bbox_max[1], 3.0 );
    if ( dim == 3 )
        EXPECT_DOUBLE_EQ( stats[0].bbox_max[2], 1.0 );
    else
        EXPECT_EQ( stats[0].bbox_max[2], 0.0 ); // unused component
    EXPECT_EQ( stats[1].count, 0u );
    EXPECT_TRUE( std::isnan( stats[1].center_of_mass[0] ) );
    EXPECT_TRUE( finite( stats[1], dim ) ); // empty phases are not a blow-up
    EXPECT_EQ( stats[2].count, 1u );
    EXPECT_DOUBLE_EQ( stats[2].center_of_mass[dim - 1], 5.0 );
    EXPECT_TRUE( finite( stats[0], dim ) );

    // A NaN velocity is caught.
    v[1] = std::nan( "" );
    const auto bad = phase_statistics( dim, 4, x.data(), v.data(), phase.data(), rho, v0 );
    EXPECT_FALSE( finite( bad[0], dim ) );
}

TEST( Diagnostics, MaxDensityError )
{
    const std::vector<double> theta = { 0.98, 1.004, 1.012, 0.9 };
    EXPECT_DOUBLE_EQ( max_density_error( theta.size(), theta.data() ), 1.012 - 1.0 );
    const std::vector<float> below = { 0.9f, 0.95f };
    EXPECT_NEAR( max_density_error( below.size(), below.data() ), -0.05, 1e-6 );
    EXPECT_EQ( max_density_error( 0, theta.data() ), 0.0 );
    const std::vector<double> bad = { 1.0, std::nan( "" ) };
    EXPECT_TRUE( std::isnan( max_density_error( bad.size(), bad.data() ) ) );
}

TEST_P( DiagnosticsTest, ColumnsMatchValues )
{
    const int dim = GetParam();
    const std::vector<std::string> columns = diagnostics_columns( dim, { "water", "oil" } );
    const std::size_t per_phase = 2 + 4 * static_cast<std::size_t>( dim );
    ASSERT_EQ( columns.size(), 8 + 2 * per_phase + 1 );
    EXPECT_EQ( columns.back(), "contact_water_oil" );
    EXPECT_EQ( diagnostics_columns( dim, { "water" } ).size(), 8 + per_phase )
        << "one fluid phase: no contact column";
    EXPECT_EQ( columns[0], "time" );
    EXPECT_EQ( columns[4], "max_density_error" );
    EXPECT_EQ( columns[7], "removed" );
    EXPECT_EQ( columns[8], "water_count" );
    EXPECT_EQ( columns[9], "water_volume" );
    EXPECT_EQ( columns[10], "water_com_x" );
    EXPECT_EQ( columns[10 + dim], "water_mean_vx" );
    EXPECT_EQ( columns[10 + 2 * dim], "water_bbox_min_x" );
    EXPECT_EQ( columns[10 + 4 * dim - 1], dim == 3 ? "water_bbox_max_z" : "water_bbox_max_y" );
    EXPECT_EQ( columns[8 + per_phase], "oil_count" );

    DiagnosticsRow row;
    row.time = 0.5;
    row.step = 7;
    row.phases.resize( 2 );
    row.phases[1].count = 3;
    row.phases[1].bbox_max[dim - 1] = 2.5;
    row.contacts = { 0.25 };
    const std::vector<double> values = diagnostics_values( dim, row );
    ASSERT_EQ( values.size(), columns.size() );
    EXPECT_EQ( values[0], 0.5 );
    EXPECT_EQ( values[1], 7.0 );
    EXPECT_EQ( values[8 + per_phase], 3.0 );
    EXPECT_EQ( values[values.size() - 2], 2.5 );
    EXPECT_EQ( values.back(), 0.25 );
    EXPECT_EQ( row.first_non_finite( dim, { "water", "oil" } ), "" );
    row.kinetic_energy = std::nan( "" );
    EXPECT_EQ( row.first_non_finite( dim, { "water", "oil" } ), "kinetic_energy" );

    // with interaction forces: their potential energy, the last column
    const auto with_energy = diagnostics_columns( dim, { "water", "oil" }, {}, {}, false, true );
    ASSERT_EQ( with_energy.size(), columns.size() + 1 );
    EXPECT_EQ( with_energy.back(), "interaction_energy" );
    row.kinetic_energy = 0.0;
    row.interaction_energy = -3.5;
    const auto energy_values = diagnostics_values( dim, row, false, true );
    ASSERT_EQ( energy_values.size(), with_energy.size() );
    EXPECT_EQ( energy_values.back(), -3.5 );
    row.interaction_energy = std::nan( "" );
    EXPECT_EQ( row.first_non_finite( dim, { "water", "oil" } ), "interaction_energy" );
}

// ---- run directories -----------------------------------------------------------------------

std::vector<std::string> names_in( const fs::path& dir )
{
    std::vector<std::string> names;
    for ( const auto& entry : fs::directory_iterator( dir ) )
        names.push_back( entry.path().filename().string() );
    std::sort( names.begin(), names.end() );
    return names;
}

TEST( OutputDirectory, CommitReplacesAnEarlierRunAtOnce )
{
    fs::path dir = scratch( "rundir" );
    fs::create_directories( dir / "out" );
    write_file_atomic( dir / "out" / "summary.json",
                       std::string( R"({"generator":"pfsph_run"})" ) );
    write_file_atomic( dir / "out" / "old.txt", std::string( "old" ) );
    {
        OutputDirectory run( dir / "out/" ); // a trailing separator names the same directory
        EXPECT_EQ( run.target(), dir / "out" );
        EXPECT_EQ( run.path().parent_path(), dir );
        EXPECT_EQ( run.path().filename().string().rfind( "out.partial-", 0 ), 0u );
        write_file_atomic( run.path() / "new.txt", std::string( "new" ) );
        // Until the commit, the old results stay complete.
        EXPECT_EQ( read_text( dir / "out" / "old.txt" ), "old" );
        run.commit();
        EXPECT_EQ( run.path(), dir / "out" );
    }
    EXPECT_EQ( names_in( dir ), std::vector<std::string>{ "out" } );
    EXPECT_EQ( names_in( dir / "out" ), std::vector<std::string>{ "new.txt" } );
}

TEST( OutputDirectory, AbandonedRunLeavesNothing )
{
    fs::path dir = scratch( "rundir_abandon" );
    {
        OutputDirectory run( dir / "a" / "b" );
        write_file_atomic( run.path() / "frame.vtu", std::string( "partial" ) );
    }
    EXPECT_EQ( names_in( dir / "a" ), std::vector<std::string>{} );
}

TEST( OutputDirectory, NeverReplacesForeignFiles )
{
    fs::path dir = scratch( "rundir_foreign" );
    fs::create_directories( dir / "mine" );
    write_file_atomic( dir / "mine" / "notes.txt", std::string( "keep" ) );
    EXPECT_THROW( OutputDirectory( dir / "mine" ), IoError );
    write_file_atomic( dir / "mine" / "summary.json", std::string( R"({"generator":"other"})" ) );
    EXPECT_THROW( check_replaceable( dir / "mine" ), IoError );
    write_file_atomic( dir / "file", std::string( "x" ) );
    EXPECT_THROW( check_replaceable( dir / "file" ), IoError );
    EXPECT_THROW( check_replaceable( fs::current_path() ), IoError );
    EXPECT_THROW( check_replaceable( "." ), IoError );
    EXPECT_THROW( check_replaceable( fs::current_path().parent_path() ), IoError );
    EXPECT_THROW( check_replaceable( "/" ), IoError );
    EXPECT_NO_THROW( check_replaceable( dir / "new" ) );
    fs::create_directories( dir / "empty" );
    EXPECT_NO_THROW( check_replaceable( dir / "empty" ) );
    EXPECT_EQ( names_in( dir ), ( std::vector<std::string>{ "empty", "file", "mine" } ) );
}

} // namespace
