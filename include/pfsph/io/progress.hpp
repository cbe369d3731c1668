#pragma once

//! \file progress.hpp
//! The runner's progress display: one line rewritten in place on a terminal, or (in a log, a
//! pipe, a test) one line at every tenth of the run.
//!
//!     t 0.1234/0.4000 s  step 812  dt 2.50e-04  it 3  err 0.21%  3200 particles  wall 9.1 s  ETA
//!     20 s

#include <unistd.h> // isatty (POSIX)

#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <iostream>
#include <ostream>
#include <string>

namespace pfsph
{
namespace io
{

//! How progress is shown.
enum class ProgressMode
{
    none,     //!< nothing (--quiet)
    terminal, //!< one line rewritten in place
    tenths    //!< a line every 10% of the simulated time
};

//! `terminal` if `out` is std::cerr and standard error is a terminal, else `tenths`.
inline ProgressMode automatic_progress_mode( const std::ostream& out )
{
    return &out == &std::cerr && isatty( fileno( stderr ) ) ? ProgressMode::terminal
                                                            : ProgressMode::tenths;
}

//! What one progress line shows.
struct ProgressState
{
    double time = 0.0;
    double end = 0.0;
    long long steps = 0;
    double dt = 0.0;
    int iterations = 0;
    double density_error = 0.0;
    std::size_t particles = 0;
};

//! Prints progress to a stream; the wall clock starts at construction.
class ProgressDisplay
{
  public:
    using clock = std::chrono::steady_clock;

    ProgressDisplay( std::ostream& out, ProgressMode mode )
        : _out( out ), _mode( mode ), _start( clock::now() ), _last( _start )
    {}

    double wall_seconds() const
    {
        return std::chrono::duration<double>( clock::now() - _start ).count();
    }

    //! Shows `state` if it is time to (at most 10 times a second on a terminal).
    void update( const ProgressState& state )
    {
        if ( _mode == ProgressMode::none )
            return;
        const double fraction = state.end > 0.0 ? state.time / state.end : 1.0;
        if ( _mode == ProgressMode::terminal )
        {
            const clock::time_point now = clock::now();
            if ( std::chrono::duration<double>( now - _last ).count() < 0.1 && fraction < 1.0 )
                return;
            _last = now;
            _out << '\r' << line( state ) << "\033[K" << std::flush;
            _open_line = true;
            return;
        }
        // The tenth reached, with a little slack for a last step that ends just short of it.
        const int tenth = static_cast<int>( std::floor( fraction * 10.0 + 1e-6 ) );
        if ( tenth > _tenth )
        {
            _tenth = tenth;
            _out << line( state ) << '\n' << std::flush;
        }
    }

    //! Ends the in-place line (before other messages and at the end of the run).
    void finish()
    {
        if ( _open_line )
            _out << '\n' << std::flush;
        _open_line = false;
    }

    //! The text of one progress line.
    std::string line( const ProgressState& state ) const
    {
        const double wall = wall_seconds();
        char text[256];
        std::snprintf( text, sizeof( text ),
                       "t %.4f/%.4f s  step %lld  dt %.2e  it %d  err %.2f%%  %zu particles  "
                       "wall %.1f s",
                       state.time, state.end, state.steps, state.dt, state.iterations,
                       100.0 * state.density_error, state.particles, wall );
        std::string result = text;
        if ( state.time > 0.0 && state.time < state.end * ( 1.0 - 1e-9 ) )
        {
            std::snprintf( text, sizeof( text ), "  ETA %.0f s",
                           wall * ( state.end - state.time ) / state.time );
            result += text;
        }
        return result;
    }

  private:
    std::ostream& _out;
    ProgressMode _mode;
    clock::time_point _start;
    clock::time_point _last;
    int _tenth = 0;
    bool _open_line = false;
};

} // namespace io
} // namespace pfsph
