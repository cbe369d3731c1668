#pragma once

//! \file vtk.hpp
//! Particle snapshots as VTK XML UnstructuredGrid files (`.vtu`) and time series (`.pvd`), for
//! ParaView and other VTK readers. Host only: data come as plain pointers and counts.
//!
//! Data arrays are inline binary (`format="binary"`: base64 of a UInt64 byte-count header and
//! the raw array), zlib-compressed by default (`vtkZLibDataCompressor`, 1 MiB blocks). Points
//! get one VTK_VERTEX cell each, so every ParaView representation shows them. In 2D, points and
//! arrays of `dim` components (vectors) are padded with a zero third component.
//! \see https://docs.vtk.org/en/latest/design_documents/VTKFileFormats.html

#include "pfsph/io/atomic_file.hpp"
#include "pfsph/io/base64.hpp"

#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace pfsph
{
namespace io
{

//! Element types of VTK data arrays.
enum class VtkType
{
    Float32,
    Float64,
    Int32,
    Int64,
    UInt8
};

//! VTK's name of an element type.
inline const char* vtk_type_name( VtkType type )
{
    switch ( type )
    {
        case VtkType::Float32:
            return "Float32";
        case VtkType::Float64:
            return "Float64";
        case VtkType::Int32:
            return "Int32";
        case VtkType::Int64:
            return "Int64";
        case VtkType::UInt8:
            return "UInt8";
    }
    return "";
}

//! Size in bytes of one element.
inline std::size_t vtk_type_size( VtkType type )
{
    switch ( type )
    {
        case VtkType::Float32:
            return 4;
        case VtkType::Float64:
            return 8;
        case VtkType::Int32:
            return 4;
        case VtkType::Int64:
            return 8;
        case VtkType::UInt8:
            return 1;
    }
    return 0;
}

//! A named per-point array: `components` values per point, interleaved, not owned.
struct PointArray
{
    std::string name;
    const void* data = nullptr;
    VtkType type = VtkType::Float64;
    int components = 1;

    PointArray( std::string array_name, const double* values, int array_components = 1 )
        : name( std::move( array_name ) ),
          data( values ),
          type( VtkType::Float64 ),
          components( array_components )
    {}
    PointArray( std::string array_name, const float* values, int array_components = 1 )
        : name( std::move( array_name ) ),
          data( values ),
          type( VtkType::Float32 ),
          components( array_components )
    {}
    PointArray( std::string array_name, const std::int32_t* values, int array_components = 1 )
        : name( std::move( array_name ) ),
          data( values ),
          type( VtkType::Int32 ),
          components( array_components )
    {}
    PointArray( std::string array_name, const std::int64_t* values, int array_components = 1 )
        : name( std::move( array_name ) ),
          data( values ),
          type( VtkType::Int64 ),
          components( array_components )
    {}
};

//! Options of `write_vtu`.
struct VtuOptions
{
    bool compress = true;       //!< zlib-compress the arrays
    int compression_level = 6;  //!< zlib level, 1 (fast) .. 9 (small)
    std::optional<double> time; //!< written as the field `TimeValue` when given
};

namespace impl
{

//! `text` with the XML special characters escaped, for attribute values.
inline std::string xml_escape( const std::string& text )
{
    std::string out;
    for ( char c : text )
    {
        switch ( c )
        {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

inline bool host_is_little_endian()
{
    const std::uint16_t probe = 1;
    std::uint8_t first;
    std::memcpy( &first, &probe, 1 );
    return first == 1;
}

//! Appends one `<DataArray>` element with inline binary data.
inline void append_data_array( std::string& xml, const char* type, const std::string& name,
                               int components, std::size_t tuples, const void* bytes_ptr,
                               std::size_t bytes, const VtuOptions& options )
{
    xml += "        <DataArray type=\"";
    xml += type;
    xml += "\" Name=\"" + xml_escape( name ) + "\" NumberOfComponents=\"" +
           std::to_string( components ) + "\" NumberOfTuples=\"" + std::to_string( tuples ) +
           "\" format=\"binary\">\n          ";
    const auto* data = static_cast<const std::uint8_t*>( bytes_ptr );
    if ( !options.compress || bytes == 0 )
    {
        // One base64 stream: UInt64 byte count, then the data.
        std::vector<std::uint8_t> block( sizeof( std::uint64_t ) + bytes );
        const std::uint64_t count = bytes;
        std::memcpy( block.data(), &count, sizeof( count ) );
        if ( bytes > 0 )
            std::memcpy( block.data() + sizeof( count ), data, bytes );
        base64_append( xml, block.data(), block.size() );
    }
    else
    {
        // Header [blocks, block size, last partial block size, compressed sizes...], encoded
        // separately from the concatenated compressed blocks.
        const std::size_t block_size = std::size_t( 1 ) << 20;
        const std::size_t blocks = ( bytes + block_size - 1 ) / block_size;
        std::vector<std::uint64_t> header( 3 + blocks );
        header[0] = blocks;
        header[1] = block_size;
        header[2] = bytes % block_size;
        std::vector<std::uint8_t> compressed;
        for ( std::size_t b = 0; b < blocks; ++b )
        {
            const std::size_t begin = b * block_size;
            const std::size_t size = bytes - begin < block_size ? bytes - begin : block_size;
            uLongf length = compressBound( static_cast<uLong>( size ) );
            std::size_t offset = compressed.size();
            compressed.resize( offset + length );
            if ( compress2( compressed.data() + offset, &length, data + begin,
                            static_cast<uLong>( size ), options.compression_level ) != Z_OK )
                throw IoError( "vtk: zlib compression failed for array " + name );
            compressed.resize( offset + length );
            header[3 + b] = length;
        }
        base64_append( xml, header.data(), header.size() * sizeof( std::uint64_t ) );
        base64_append( xml, compressed.data(), compressed.size() );
    }
    xml += "\n        </DataArray>\n";
}

//! The bytes of `array` for `n` points, padded to 3 components if it is a 2D vector.
inline std::vector<std::uint8_t> array_bytes( const PointArray& array, std::size_t n, int dim,
                                              int& components )
{
    const std::size_t size = vtk_type_size( array.type );
    const std::size_t in_components = static_cast<std::size_t>( array.components );
    components = dim == 2 && array.components == 2 ? 3 : array.components;
    std::vector<std::uint8_t> bytes( n * static_cast<std::size_t>( components ) * size, 0 );
    const auto* in = static_cast<const std::uint8_t*>( array.data );
    if ( n == 0 )
        return bytes;
    if ( in == nullptr )
        throw IoError( "vtk: array " + array.name + " has no data" );
    if ( static_cast<std::size_t>( components ) == in_components )
        std::memcpy( bytes.data(), in, bytes.size() );
    else
        for ( std::size_t i = 0; i < n; ++i )
            std::memcpy( bytes.data() + i * 3 * size, in + i * in_components * size,
                         in_components * size );
    return bytes;
}

} // namespace impl

//! Writes `n` points of dimension `dim` (positions: `dim` interleaved components, float or
//! double through `PointArray`) and their `arrays` to the `.vtu` file `path`, atomically.
inline void write_vtu( const std::filesystem::path& path, int dim, std::size_t n,
                       const PointArray& positions, const std::vector<PointArray>& arrays,
                       const VtuOptions& options = {} )
{
    if ( dim != 2 && dim != 3 )
        throw IoError( path.string() + ": vtk: dim must be 2 or 3" );
    if ( positions.components != dim ||
         ( positions.type != VtkType::Float32 && positions.type != VtkType::Float64 ) )
        throw IoError( path.string() + ": vtk: positions must be dim floating-point components" );

    std::string xml;
    xml += "<?xml version=\"1.0\"?>\n";
    xml += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"";
    xml += impl::host_is_little_endian() ? "LittleEndian" : "BigEndian";
    xml += "\" header_type=\"UInt64\"";
    if ( options.compress )
        xml += " compressor=\"vtkZLibDataCompressor\"";
    xml += ">\n  <UnstructuredGrid>\n";
    if ( options.time )
    {
        const double time = *options.time;
        xml += "    <FieldData>\n";
        impl::append_data_array( xml, "Float64", "TimeValue", 1, 1, &time, sizeof( time ),
                                 options );
        xml += "    </FieldData>\n";
    }
    xml += "    <Piece NumberOfPoints=\"" + std::to_string( n ) + "\" NumberOfCells=\"" +
           std::to_string( n ) + "\">\n";

    xml += "      <PointData>\n";
    for ( const PointArray& array : arrays )
    {
        int components = 0;
        std::vector<std::uint8_t> bytes = impl::array_bytes( array, n, dim, components );
        impl::append_data_array( xml, vtk_type_name( array.type ), array.name, components, n,
                                 bytes.data(), bytes.size(), options );
    }
    xml += "      </PointData>\n";

    xml += "      <Points>\n";
    {
        int components = 0;
        PointArray points = positions;
        std::vector<std::uint8_t> bytes = impl::array_bytes( points, n, dim, components );
        impl::append_data_array( xml, vtk_type_name( positions.type ), "Points", 3, n, bytes.data(),
                                 bytes.size(), options );
    }
    xml += "      </Points>\n";

    // One vertex cell per point.
    xml += "      <Cells>\n";
    {
        std::vector<std::int64_t> connectivity( n );
        std::vector<std::int64_t> offsets( n );
        std::vector<std::uint8_t> types( n, 1 ); // VTK_VERTEX
        for ( std::size_t i = 0; i < n; ++i )
        {
            connectivity[i] = static_cast<std::int64_t>( i );
            offsets[i] = static_cast<std::int64_t>( i + 1 );
        }
        impl::append_data_array( xml, "Int64", "connectivity", 1, n, connectivity.data(),
                                 n * sizeof( std::int64_t ), options );
        impl::append_data_array( xml, "Int64", "offsets", 1, n, offsets.data(),
                                 n * sizeof( std::int64_t ), options );
        impl::append_data_array( xml, "UInt8", "types", 1, n, types.data(), n, options );
    }
    xml += "      </Cells>\n";
    xml += "    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
    write_file_atomic( path, xml );
}

//! A `.pvd` collection: the list of (time, part, file) entries of a time series, rewritten
//! atomically on every `add`, so ParaView can open it while the run goes on.
class PvdSeries
{
  public:
    struct Entry
    {
        double time;
        int part;
        std::string file; //!< relative to the .pvd file's directory
    };

    explicit PvdSeries( std::filesystem::path pvd_path ) : _path( std::move( pvd_path ) ) {}

    const std::filesystem::path& path() const { return _path; }
    const std::vector<Entry>& entries() const { return _entries; }

    //! Adds `file` (relative to the .pvd's directory) at `time` as block `part`, and rewrites.
    void add( double time, const std::string& file, int part = 0 )
    {
        _entries.push_back( Entry{ time, part, file } );
        write();
    }

    //! Writes the collection file.
    void write() const
    {
        std::string xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n"
                          "  <Collection>\n";
        char time[64];
        for ( const Entry& entry : _entries )
        {
            std::snprintf( time, sizeof( time ), "%.17g", entry.time );
            xml += "    <DataSet timestep=\"" + std::string( time ) + "\" group=\"\" part=\"" +
                   std::to_string( entry.part ) + "\" file=\"" + impl::xml_escape( entry.file ) +
                   "\"/>\n";
        }
        xml += "  </Collection>\n</VTKFile>\n";
        write_file_atomic( _path, xml );
    }

  private:
    std::filesystem::path _path;
    std::vector<Entry> _entries;
};

//! A numbered series of `.vtu` snapshots with its `.pvd`: frame `f` goes to
//! `<directory>/<basename>_<f, 6 digits>.vtu`, the collection to `<directory>/<basename>.pvd`.
class VtkSeries
{
  public:
    VtkSeries( const std::filesystem::path& directory, const std::string& basename,
               VtuOptions options = {} )
        : _directory( prepare_output_directory( directory ) ),
          _basename( basename ),
          _options( options ),
          _pvd( _directory / ( basename + ".pvd" ) )
    {}

    //! Writes the next frame at `time`; returns the path of the `.vtu` written.
    std::filesystem::path write_frame( double time, int dim, std::size_t n,
                                       const PointArray& positions,
                                       const std::vector<PointArray>& arrays )
    {
        char name[32];
        std::snprintf( name, sizeof( name ), "_%06zu.vtu", _pvd.entries().size() );
        const std::string file = _basename + name;
        VtuOptions options = _options;
        options.time = time;
        write_vtu( _directory / file, dim, n, positions, arrays, options );
        _pvd.add( time, file );
        return _directory / file;
    }

    const PvdSeries& pvd() const { return _pvd; }

  private:
    std::filesystem::path _directory;
    std::string _basename;
    VtuOptions _options;
    PvdSeries _pvd;
};

} // namespace io
} // namespace pfsph
