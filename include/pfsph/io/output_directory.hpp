#pragma once

//! \file output_directory.hpp
//! A run's output directory that never exposes partial results.
//!
//! A run writes into a fresh sibling `<dir>.partial-XXXXXX`; `commit()` moves it into place
//! as `<dir>` (an existing `<dir>` is first renamed aside to `<dir>.old-XXXXXX`, then removed),
//! so `<dir>` holds either the old results or the complete new ones, never a mixture. A run
//! that is abandoned (an exception, an interrupt) removes its partial directory and leaves
//! `<dir>` as it was.
//!
//! An existing `<dir>` is replaced only if it is empty or holds a runner's `summary.json`
//! (`"generator": "pfsph_run"`): a mistyped `--output` must never delete someone's files.
//! `check_replaceable` says so before a run starts.

#include "pfsph/io/atomic_file.hpp"

#include <nlohmann/json.hpp>

#include <stdlib.h> // mkdtemp (POSIX)

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

namespace pfsph
{
namespace io
{

//! The file by which the runner recognises its own output directories.
constexpr const char* run_summary_file = "summary.json";

//! Whether `directory` (existing) holds a runner's summary.json.
inline bool is_run_directory( const std::filesystem::path& directory )
{
    std::ifstream file( directory / run_summary_file );
    if ( !file )
        return false;
    nlohmann::json summary = nlohmann::json::parse( file, nullptr, false );
    return summary.is_object() && summary.value( "generator", std::string() ) == "pfsph_run";
}

//! Throws `IoError` unless `directory` may receive a run's results: it does not exist, or it is
//! an empty directory or one written by the runner; and it is neither the current directory,
//! one of its ancestors, nor a file-system root.
inline void check_replaceable( const std::filesystem::path& directory )
{
    namespace fs = std::filesystem;
    std::error_code error;
    if ( directory.empty() )
        throw IoError( "output directory: empty path" );
    fs::path target = fs::weakly_canonical( fs::absolute( directory, error ), error );
    const fs::path cwd = fs::current_path( error );
    if ( !target.has_filename() )
        target = target.parent_path();
    if ( !error && !target.empty() )
    {
        if ( target == target.root_path() )
            throw IoError( directory.string() +
                           ": refusing to use a file-system root as the output directory" );
        const fs::path inside = cwd.lexically_relative( target );
        if ( !inside.empty() && *inside.begin() != ".." )
            throw IoError( directory.string() + ": refusing to replace the current directory or "
                                                "one of its parents with the run's output" );
    }
    const fs::file_status status = fs::symlink_status( directory, error );
    if ( !fs::exists( status ) )
        return;
    if ( !fs::is_directory( status ) )
        throw IoError( directory.string() +
                       ": exists and is not a directory (choose another --output)" );
    if ( fs::is_empty( directory, error ) || is_run_directory( directory ) )
        return;
    throw IoError( directory.string() +
                   ": refusing to replace a non-empty directory that was not written by "
                   "pfsph_run (it has no summary.json from the runner); remove it or choose "
                   "another --output" );
}

//! The partial directory of one run and its move into place.
class OutputDirectory
{
  public:
    //! Checks `target` (`check_replaceable`), creates its parent directories and a fresh
    //! `<target>.partial-XXXXXX` beside it.
    explicit OutputDirectory( const std::filesystem::path& target )
        : _target( target.lexically_normal() )
    {
        if ( !_target.has_filename() )
            _target = _target.parent_path();
        check_replaceable( _target );
        std::filesystem::path parent = _target.parent_path();
        if ( parent.empty() )
            parent = ".";
        prepare_output_directory( parent );
        _partial = make_unique_directory( _target.filename().string() + ".partial-" );
    }

    OutputDirectory( const OutputDirectory& ) = delete;
    OutputDirectory& operator=( const OutputDirectory& ) = delete;

    //! Removes the partial directory unless the run was committed.
    ~OutputDirectory()
    {
        if ( !_committed && !_partial.empty() )
        {
            std::error_code ignored;
            std::filesystem::remove_all( _partial, ignored );
        }
    }

    //! Where the run writes now.
    const std::filesystem::path& path() const { return _committed ? _target : _partial; }
    //! Where the results go.
    const std::filesystem::path& target() const { return _target; }

    //! Moves the partial directory into place as `target()`, replacing an old one.
    void commit()
    {
        namespace fs = std::filesystem;
        check_replaceable( _target );
        std::error_code error;
        fs::path old;
        if ( fs::exists( fs::symlink_status( _target, error ) ) )
        {
            old = make_unique_directory( _target.filename().string() + ".old-" );
            fs::rename( _target, old, error );
            if ( error )
            {
                fs::remove( old, error );
                throw IoError( _target.string() + ": cannot move the old results aside (" +
                               error.message() + ")" );
            }
        }
        fs::rename( _partial, _target, error );
        if ( error )
        {
            std::error_code ignored;
            if ( !old.empty() )
                fs::rename( old, _target, ignored );
            throw IoError( _target.string() + ": cannot move " + _partial.string() +
                           " into place (" + error.message() + ")" );
        }
        _committed = true;
        if ( !old.empty() )
            fs::remove_all( old, error );
    }

  private:
    //! A new empty directory `<parent of target>/<prefix>XXXXXX`.
    std::filesystem::path make_unique_directory( const std::string& prefix ) const
    {
        std::filesystem::path pattern = _target.parent_path() / ( prefix + "XXXXXX" );
        std::string text = pattern.string();
        std::vector<char> buffer( text.begin(), text.end() );
        buffer.push_back( '\0' );
        if ( mkdtemp( buffer.data() ) == nullptr )
            throw IoError( text + ": cannot create directory (" + std::strerror( errno ) + ")" );
        return std::filesystem::path( buffer.data() );
    }

    std::filesystem::path _target;
    std::filesystem::path _partial;
    bool _committed = false;
};

} // namespace io
} // namespace pfsph
