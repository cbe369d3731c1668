#pragma once

//! \file atomic_file.hpp
//! Crash-safe file writing for the output layer, and creation of output directories.
//!
//! `write_file_atomic` writes to `<path>.tmp` and renames it over `path` only once everything
//! was written, so an interrupted run or a writer that throws never leaves a half-written file
//! where a good one was (rename within a directory is atomic on POSIX file systems).

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <type_traits>

namespace pfsph
{
namespace io
{

//! An output file or directory that cannot be written. The message names the path.
class IoError : public std::runtime_error
{
  public:
    using std::runtime_error::runtime_error;
};

//! The temporary file `write_file_atomic` writes before renaming: `<path>.tmp`.
inline std::filesystem::path temporary_path( const std::filesystem::path& path )
{
    std::filesystem::path tmp = path;
    tmp += ".tmp";
    return tmp;
}

//! Calls `writer( std::ostream& )` on `<path>.tmp` (binary mode), then renames it to `path`.
//! If `writer` throws or a write fails, the temporary file is removed, `path` is left as it
//! was, and the exception (or an `IoError`) propagates.
template <class Writer, class = std::enable_if_t<std::is_invocable_v<Writer&, std::ostream&>>>
void write_file_atomic( const std::filesystem::path& path, Writer&& writer )
{
    const std::filesystem::path tmp = temporary_path( path );
    std::ofstream out( tmp, std::ios::binary | std::ios::trunc );
    if ( !out )
        throw IoError( tmp.string() + ": cannot open for writing (" + std::strerror( errno ) +
                       ")" );
    std::error_code ignored;
    try
    {
        writer( static_cast<std::ostream&>( out ) );
        out.flush();
        if ( !out )
            throw IoError( tmp.string() + ": write failed (" + std::strerror( errno ) + ")" );
        out.close();
        if ( out.fail() )
            throw IoError( tmp.string() + ": close failed (" + std::strerror( errno ) + ")" );
    }
    catch ( ... )
    {
        out.close();
        std::filesystem::remove( tmp, ignored );
        throw;
    }
    std::error_code error;
    std::filesystem::rename( tmp, path, error );
    if ( error )
    {
        std::filesystem::remove( tmp, ignored );
        throw IoError( path.string() + ": cannot replace with " + tmp.string() + " (" +
                       error.message() + ")" );
    }
}

//! Writes `content` to `path` atomically.
inline void write_file_atomic( const std::filesystem::path& path, const std::string& content )
{
    write_file_atomic( path, [&]( std::ostream& out ) {
        out.write( content.data(), static_cast<std::streamsize>( content.size() ) );
    } );
}

//! Creates the directory `directory` (and its parents) if needed; throws `IoError` if it cannot
//! be created or is not a directory. Returns `directory`.
inline std::filesystem::path prepare_output_directory( const std::filesystem::path& directory )
{
    std::error_code error;
    std::filesystem::create_directories( directory, error );
    if ( error || !std::filesystem::is_directory( directory ) )
        throw IoError(
            directory.string() + ": cannot create output directory (" +
            ( error ? error.message() : std::string( "exists and is not a directory" ) ) + ")" );
    return directory;
}

} // namespace io
} // namespace pfsph
