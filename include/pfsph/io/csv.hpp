#pragma once

//! \file csv.hpp
//! The diagnostics CSV of a run: a header line of column names, then one row of numbers per
//! call, flushed at once so the file can be followed (`tail -f`, a plotting script) while the
//! run goes on and keeps every row written before a crash.

#include "pfsph/io/atomic_file.hpp"

#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace pfsph
{
namespace io
{

//! Writes a CSV file of named columns of doubles.
class CsvWriter
{
  public:
    //! Creates (truncates) `path` and writes the header. Column names must be unique, non-empty
    //! and free of commas, quotes and line breaks (`std::invalid_argument` otherwise). Values
    //! are written with `precision` significant digits (non-finite values as nan, inf, -inf).
    CsvWriter( const std::filesystem::path& path, std::vector<std::string> columns,
               int precision = 12 )
        : _path( path ), _columns( std::move( columns ) ), _precision( precision )
    {
        std::set<std::string> seen;
        for ( const std::string& column : _columns )
        {
            if ( column.empty() || column.find_first_of( ",\"\r\n" ) != std::string::npos )
                throw std::invalid_argument( "csv: invalid column name \"" + column + "\"" );
            if ( !seen.insert( column ).second )
                throw std::invalid_argument( "csv: duplicate column name \"" + column + "\"" );
        }
        if ( _columns.empty() )
            throw std::invalid_argument( "csv: no columns" );
        _file = std::fopen( _path.string().c_str(), "w" );
        if ( _file == nullptr )
            throw IoError( _path.string() + ": cannot open for writing (" + std::strerror( errno ) +
                           ")" );
        std::string header;
        for ( std::size_t c = 0; c < _columns.size(); ++c )
            header += ( c ? "," : "" ) + _columns[c];
        put( header );
    }

    CsvWriter( const CsvWriter& ) = delete;
    CsvWriter& operator=( const CsvWriter& ) = delete;

    ~CsvWriter()
    {
        if ( _file != nullptr )
            std::fclose( _file );
    }

    const std::filesystem::path& path() const { return _path; }
    const std::vector<std::string>& columns() const { return _columns; }
    std::size_t rows() const { return _rows; }

    //! Writes one row of `count` values; `count` must equal the number of columns.
    void write_row( const double* values, std::size_t count )
    {
        if ( count != _columns.size() )
            throw std::invalid_argument( "csv: row of " + std::to_string( count ) + " values for " +
                                         std::to_string( _columns.size() ) + " columns in " +
                                         _path.string() );
        std::string line;
        char number[64];
        for ( std::size_t c = 0; c < count; ++c )
        {
            std::snprintf( number, sizeof( number ), "%.*g", _precision, values[c] );
            line += ( c ? "," : "" ) + std::string( number );
        }
        put( line );
        ++_rows;
    }

    //! Writes one row.
    void write_row( const std::vector<double>& values )
    {
        write_row( values.data(), values.size() );
    }

  private:
    void put( const std::string& line )
    {
        if ( std::fputs( line.c_str(), _file ) < 0 || std::fputc( '\n', _file ) == EOF ||
             std::fflush( _file ) != 0 )
            throw IoError( _path.string() + ": write failed (" + std::strerror( errno ) + ")" );
    }

    std::filesystem::path _path;
    std::vector<std::string> _columns;
    int _precision;
    std::FILE* _file = nullptr;
    std::size_t _rows = 0;
};

} // namespace io
} // namespace pfsph
