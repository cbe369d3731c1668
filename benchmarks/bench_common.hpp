#pragma once
//! \file bench_common.hpp
//! Shared parts of the benchmark programs (host code only; every parallel loop runs inside the
//! solver): command line, machine description, memory accounting, lattice scenes, the timing
//! loop with its pair-visit count, and table/CSV/JSON output.
//! See docs/BENCHMARKS.md for what each number means.

#include <pfsph/pfsph.hpp>

#include <Kokkos_Core.hpp>

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <time.h>
#include <vector>

#ifdef KOKKOS_ENABLE_CUDA
#include <cuda_runtime_api.h>
#endif

namespace pfsph_bench
{

// ---------------------------------------------------------------------------------------------
// Command line
// ---------------------------------------------------------------------------------------------

//! `--key value`, `--key=value` and bare `--flag` options. Unknown options are an error
//! (`check_all_used`); options that start with `--kokkos` are left to Kokkos.
class Options
{
  public:
    Options( int argc, char* argv[], const std::set<std::string>& flags )
    {
        for ( int i = 1; i < argc; ++i )
        {
            std::string a = argv[i];
            if ( a.rfind( "--kokkos", 0 ) == 0 )
                continue;
            if ( a.rfind( "--", 0 ) != 0 )
                throw std::invalid_argument( "unexpected argument '" + a + "'" );
            a = a.substr( 2 );
            const auto eq = a.find( '=' );
            if ( eq != std::string::npos )
                _values[a.substr( 0, eq )] = a.substr( eq + 1 );
            else if ( flags.count( a ) )
                _values[a] = "1";
            else if ( i + 1 < argc )
                _values[a] = argv[++i];
            else
                throw std::invalid_argument( "option --" + a + " needs a value" );
        }
    }

    bool has( const std::string& key ) const
    {
        _used.insert( key );
        return _values.count( key ) > 0;
    }
    std::string get( const std::string& key, const std::string& fallback ) const
    {
        _used.insert( key );
        const auto it = _values.find( key );
        return it == _values.end() ? fallback : it->second;
    }
    long get_int( const std::string& key, long fallback ) const
    {
        const std::string s = get( key, "" );
        if ( s.empty() )
            return fallback;
        std::size_t pos = 0;
        const long v = std::stol( s, &pos );
        if ( pos != s.size() )
            throw std::invalid_argument( "--" + key + " expects an integer, got '" + s + "'" );
        return v;
    }
    double get_double( const std::string& key, double fallback ) const
    {
        const std::string s = get( key, "" );
        if ( s.empty() )
            return fallback;
        std::size_t pos = 0;
        const double v = std::stod( s, &pos );
        if ( pos != s.size() )
            throw std::invalid_argument( "--" + key + " expects a number, got '" + s + "'" );
        return v;
    }
    //! A comma-separated list of counts; accepts 1e5 style and k/M suffixes.
    std::vector<long> get_counts( const std::string& key, const std::vector<long>& fallback ) const
    {
        const std::string s = get( key, "" );
        if ( s.empty() )
            return fallback;
        std::vector<long> out;
        std::stringstream ss( s );
        std::string item;
        while ( std::getline( ss, item, ',' ) )
        {
            double scale = 1;
            if ( !item.empty() && ( item.back() == 'k' || item.back() == 'K' ) )
                scale = 1e3, item.pop_back();
            else if ( !item.empty() && ( item.back() == 'm' || item.back() == 'M' ) )
                scale = 1e6, item.pop_back();
            std::size_t pos = 0;
            const double v = std::stod( item, &pos );
            if ( pos != item.size() || !( v * scale >= 1 ) )
                throw std::invalid_argument( "--" + key + ": bad count '" + item + "'" );
            out.push_back( static_cast<long>( std::llround( v * scale ) ) );
        }
        return out;
    }
    void check_all_used() const
    {
        for ( const auto& kv : _values )
            if ( !_used.count( kv.first ) )
                throw std::invalid_argument( "unknown option --" + kv.first + " (see --help)" );
    }

  private:
    std::map<std::string, std::string> _values;
    mutable std::set<std::string> _used;
};

//! Kokkos' own arguments plus `--threads N` turned into Kokkos' thread option.
class KokkosArguments
{
  public:
    KokkosArguments( int argc, char* argv[] )
    {
        for ( int i = 0; i < argc; ++i )
        {
            std::string a = argv[i];
            std::string n;
            if ( a == "--threads" && i + 1 < argc )
                n = argv[++i];
            else if ( a.rfind( "--threads=", 0 ) == 0 )
                n = a.substr( 10 );
            else
            {
                _storage.push_back( a );
                continue;
            }
#if KOKKOS_VERSION >= 40000
            _storage.push_back( "--kokkos-num-threads=" + n );
#else
            _storage.push_back( "--kokkos-threads=" + n );
#endif
            threads = std::atoi( n.c_str() );
        }
        for ( auto& s : _storage )
            _argv.push_back( &s[0] );
        _argv.push_back( nullptr );
        argc_ = static_cast<int>( _storage.size() );
    }
    int argc_ = 0;
    int threads = 0; //!< 0: Kokkos' default (OMP_NUM_THREADS or all cores)
    char** argv()
    {
        return _argv.data();
    }

  private:
    std::vector<std::string> _storage;
    std::vector<char*> _argv;
};

// ---------------------------------------------------------------------------------------------
// Machine
// ---------------------------------------------------------------------------------------------

//! CPU time of the process (all threads), s: with one thread it is close to the wall time
//! an idle machine would give, whatever the load.
inline double process_cpu_seconds()
{
    timespec t{};
    clock_gettime( CLOCK_PROCESS_CPUTIME_ID, &t );
    return double( t.tv_sec ) + 1e-9 * double( t.tv_nsec );
}

inline std::array<double, 3> load_average()
{
    std::array<double, 3> l{ -1, -1, -1 };
    std::ifstream f( "/proc/loadavg" );
    f >> l[0] >> l[1] >> l[2];
    return l;
}

inline std::string run_command( const std::string& cmd )
{
    std::string out;
    if ( FILE* p = popen( cmd.c_str(), "r" ) )
    {
        char buf[256];
        while ( std::fgets( buf, sizeof buf, p ) )
            out += buf;
        pclose( p );
    }
    while ( !out.empty() && ( out.back() == '\n' || out.back() == ' ' ) )
        out.pop_back();
    return out;
}

struct Machine
{
    std::string cpu = "unknown";
    int cores = 0;          //!< online logical CPUs
    std::string exec_space; //!< Kokkos::DefaultExecutionSpace::name()
    int concurrency = 0;    //!< of the default execution space
    int host_threads = 0;   //!< of the default host execution space
    std::string device;     //!< GPU name on CUDA builds
    std::string kokkos_version;
    std::string omp_env;  //!< OMP_NUM_THREADS / OMP_PROC_BIND as set
    std::string date;     //!< UTC, ISO 8601
    std::string revision; //!< git describe of the source tree (+ "-dirty" if include/ edited)
    std::string compiler;

    static Machine describe()
    {
        Machine m;
        {
            std::ifstream f( "/proc/cpuinfo" );
            std::string line;
            while ( std::getline( f, line ) )
                if ( line.rfind( "model name", 0 ) == 0 )
                {
                    const auto c = line.find( ':' );
                    if ( c != std::string::npos )
                        m.cpu = line.substr( c + 2 );
                    break;
                }
        }
        m.cores = static_cast<int>( sysconf( _SC_NPROCESSORS_ONLN ) );
        m.exec_space = Kokkos::DefaultExecutionSpace::name();
        m.concurrency = Kokkos::DefaultExecutionSpace().concurrency();
        m.host_threads = Kokkos::DefaultHostExecutionSpace().concurrency();
        m.kokkos_version = std::to_string( KOKKOS_VERSION / 10000 ) + "." +
                           std::to_string( KOKKOS_VERSION / 100 % 100 ) + "." +
                           std::to_string( KOKKOS_VERSION % 100 );
        const char* omp_n = std::getenv( "OMP_NUM_THREADS" );
        const char* omp_b = std::getenv( "OMP_PROC_BIND" );
        m.omp_env = std::string( "OMP_NUM_THREADS=" ) + ( omp_n ? omp_n : "(unset)" ) +
                    " OMP_PROC_BIND=" + ( omp_b ? omp_b : "(unset)" );
        char buf[64];
        const std::time_t now = std::time( nullptr );
        std::strftime( buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime( &now ) );
        m.date = buf;
#ifdef PFSPH_SOURCE_DIR
        const std::string dir = PFSPH_SOURCE_DIR;
        m.revision = run_command( "git -C '" + dir + "' rev-parse --short HEAD 2>/dev/null" );
        if ( m.revision.empty() )
            m.revision = "unknown";
        else if ( !run_command( "git -C '" + dir +
                                "' status --porcelain --untracked-files=no -- include 2>/dev/null" )
                       .empty() )
            m.revision += "-dirty";
#endif
#if defined( __clang__ )
        m.compiler = "clang " __clang_version__;
#elif defined( __GNUC__ )
        m.compiler = "gcc " __VERSION__;
#endif
#ifdef PFSPH_BENCHMARK_FLAGS
        m.compiler += " " PFSPH_BENCHMARK_FLAGS;
#endif
#ifdef KOKKOS_ENABLE_CUDA
        int dev = 0;
        cudaDeviceProp prop;
        if ( cudaGetDevice( &dev ) == cudaSuccess &&
             cudaGetDeviceProperties( &prop, dev ) == cudaSuccess )
            m.device = prop.name;
#endif
        return m;
    }

    void print( std::ostream& os ) const
    {
        os << "# date " << date << ", pfsph " << revision << ", Kokkos " << kokkos_version << " ("
           << exec_space << ", concurrency " << concurrency << ", host threads " << host_threads
           << "), " << compiler << "\n";
        os << "# CPU " << cpu << ", " << cores << " logical CPUs, " << omp_env;
        if ( !device.empty() )
            os << ", GPU " << device;
        const auto l = load_average();
        os << ", load average " << l[0] << " " << l[1] << " " << l[2] << "\n";
    }
};

// ---------------------------------------------------------------------------------------------
// Memory: Kokkos allocations per memory space (through the Kokkos Tools allocation
// callbacks), process peak RSS, and device memory in use on CUDA.
// ---------------------------------------------------------------------------------------------

class MemoryTracker
{
  public:
    struct Usage
    {
        std::uint64_t current = 0;
        std::uint64_t peak = 0;
    };

    static void install()
    {
        Kokkos::Tools::Experimental::set_allocate_data_callback( &on_allocate );
        Kokkos::Tools::Experimental::set_deallocate_data_callback( &on_deallocate );
    }
    static void reset_peaks()
    {
        for ( auto& kv : usage() )
            kv.second.peak = kv.second.current;
    }
    //! Peak bytes per memory space since the last reset, "Host:12.3 MB Cuda:45.6 MB".
    static std::map<std::string, Usage>& usage()
    {
        static std::map<std::string, Usage> u;
        return u;
    }
    static double peak_mb_total()
    {
        double s = 0;
        for ( const auto& kv : usage() )
            s += double( kv.second.peak );
        return s / 1048576.0;
    }
    static std::string summary()
    {
        std::ostringstream os;
        os << std::fixed << std::setprecision( 1 );
        bool first = true;
        for ( const auto& kv : usage() )
        {
            if ( kv.second.peak == 0 )
                continue;
            os << ( first ? "" : " " ) << kv.first << ":" << double( kv.second.peak ) / 1048576.0
               << "MB";
            first = false;
        }
        return first ? "n/a" : os.str();
    }

  private:
    static void on_allocate( const Kokkos_Profiling_SpaceHandle space, const char*, const void*,
                             const std::uint64_t bytes )
    {
        Usage& u = usage()[space.name];
        u.current += bytes;
        u.peak = std::max( u.peak, u.current );
    }
    static void on_deallocate( const Kokkos_Profiling_SpaceHandle space, const char*, const void*,
                               const std::uint64_t bytes )
    {
        Usage& u = usage()[space.name];
        u.current = u.current >= bytes ? u.current - bytes : 0;
    }
};

//! Wall time per kernel label, through the Kokkos Tools begin/end callbacks of parallel_for,
//! parallel_reduce and parallel_scan. Each callback fences the default execution space, so
//! on a GPU the times are those of serialised kernels (use it in a pass of its own).
class KernelTimer
{
  public:
    struct Entry
    {
        double seconds = 0;
        long long calls = 0;
    };
    static void start()
    {
        totals().clear();
        open().clear();
        namespace E = Kokkos::Tools::Experimental;
        E::set_begin_parallel_for_callback( &begin );
        E::set_end_parallel_for_callback( &end );
        E::set_begin_parallel_reduce_callback( &begin );
        E::set_end_parallel_reduce_callback( &end );
        E::set_begin_parallel_scan_callback( &begin );
        E::set_end_parallel_scan_callback( &end );
    }
    static void stop()
    {
        namespace E = Kokkos::Tools::Experimental;
        E::set_begin_parallel_for_callback( nullptr );
        E::set_end_parallel_for_callback( nullptr );
        E::set_begin_parallel_reduce_callback( nullptr );
        E::set_end_parallel_reduce_callback( nullptr );
        E::set_begin_parallel_scan_callback( nullptr );
        E::set_end_parallel_scan_callback( nullptr );
    }
    static std::map<std::string, Entry>& totals()
    {
        static std::map<std::string, Entry> t;
        return t;
    }

  private:
    using clock = std::chrono::steady_clock;
    static std::vector<std::pair<std::string, clock::time_point>>& open()
    {
        static std::vector<std::pair<std::string, clock::time_point>> o;
        return o;
    }
    static void begin( const char* name, const std::uint32_t, std::uint64_t* id )
    {
        Kokkos::DefaultExecutionSpace().fence();
        open().emplace_back( name, clock::now() );
        *id = open().size() - 1;
    }
    static void end( const std::uint64_t id )
    {
        Kokkos::DefaultExecutionSpace().fence();
        const auto now = clock::now();
        if ( id >= open().size() )
            return;
        Entry& e = totals()[open()[id].first];
        e.seconds += std::chrono::duration<double>( now - open()[id].second ).count();
        e.calls += 1;
        open().resize( id );
    }
};

//! Peak resident set size of the process (monotone over the run), MB.
inline double peak_rss_mb()
{
    struct rusage r;
    getrusage( RUSAGE_SELF, &r );
    return double( r.ru_maxrss ) / 1024.0; // ru_maxrss is in KiB on Linux
}

//! Device memory in use (all processes), MB; -1 without CUDA.
inline double device_used_mb()
{
#ifdef KOKKOS_ENABLE_CUDA
    std::size_t free_b = 0, total_b = 0;
    if ( cudaMemGetInfo( &free_b, &total_b ) == cudaSuccess )
        return double( total_b - free_b ) / 1048576.0;
#endif
    return -1;
}

// ---------------------------------------------------------------------------------------------
// Scenes on the fluid lattice: particle centres at (i + 1/2) dx, i an integer index.
// ---------------------------------------------------------------------------------------------

template <int Dim, class Scalar>
struct Scene
{
    using vec_type = pfsph::Vec<Dim, Scalar>;
    std::string name;
    double dx = 0;
    std::vector<vec_type> fluid_x, fluid_v, solid_x;
    std::vector<int> fluid_phase, solid_phase;
    vec_type domain_lo = vec_type::zero(), domain_hi = vec_type::zero();

    vec_type point( const std::array<long, 3>& i ) const
    {
        vec_type x;
        for ( int d = 0; d < Dim; ++d )
            x[d] = Scalar( ( double( i[d] ) + 0.5 ) * dx );
        return x;
    }

    //! Fluid on the lattice cells [lo, hi) (per axis; only the first Dim entries are used).
    void add_fluid_block( const std::array<long, 3>& lo, const std::array<long, 3>& hi,
                          int phase = 0 )
    {
        std::array<long, 3> i{ 0, 0, 0 };
        for ( i[2] = Dim == 3 ? lo[2] : 0; i[2] < ( Dim == 3 ? hi[2] : 1 ); ++i[2] )
            for ( i[1] = lo[1]; i[1] < hi[1]; ++i[1] )
                for ( i[0] = lo[0]; i[0] < hi[0]; ++i[0] )
                {
                    fluid_x.push_back( point( i ) );
                    fluid_v.push_back( vec_type::zero() );
                    fluid_phase.push_back( phase );
                }
    }

    //! An open-top container around the inner cells [0, n) (last axis up), `layers` thick on
    //! the fluid lattice; its side walls reach the inner height n[Dim-1].
    void add_container( const std::array<long, 3>& n, int layers, int phase = 1 )
    {
        std::array<long, 3> lo{ -layers, -layers, -layers },
            hi{ n[0] + layers, n[1] + layers, n[2] + layers };
        hi[Dim - 1] = n[Dim - 1];
        std::array<long, 3> i{ 0, 0, 0 };
        for ( i[2] = Dim == 3 ? lo[2] : 0; i[2] < ( Dim == 3 ? hi[2] : 1 ); ++i[2] )
            for ( i[1] = lo[1]; i[1] < hi[1]; ++i[1] )
                for ( i[0] = lo[0]; i[0] < hi[0]; ++i[0] )
                {
                    bool inner = true;
                    for ( int d = 0; d < Dim; ++d )
                        inner = inner && i[d] >= 0 && i[d] < n[d];
                    if ( inner )
                        continue;
                    solid_x.push_back( point( i ) );
                    solid_phase.push_back( phase );
                }
    }
};

inline std::vector<pfsph::Phase> water_and_wall()
{
    std::vector<pfsph::Phase> phases( 2 );
    phases[0] = { "water", true, 1000.0 };
    phases[1] = { "wall", false, 0.0 };
    return phases;
}

//! c_ab in SI units from a dimensionless strength: c = strength / (rho0 dx^Dim), so that one
//! neighbour at r -> 0 contributes about `strength` m/s^2 (c m_j f(0) with m_j = rho0 V0).
template <int Dim>
pfsph::CoefficientMatrix water_wall_coefficients( double dx, double strength, double wall_ratio )
{
    const double s = strength / ( 1000.0 * std::pow( dx, Dim ) );
    return pfsph::CoefficientMatrix( 2, { s, wall_ratio * s, wall_ratio * s, 0.0 } );
}

// ---------------------------------------------------------------------------------------------
// Models: the --model choices as template arguments.
// ---------------------------------------------------------------------------------------------

enum class Model
{
    base,   //!< no interaction force, no filter
    cosine, //!< CosineForce, no filter
    full    //!< CosineForce + AnisotropicFilter, per-iteration, >= 3 iterations
};

inline Model parse_model( const std::string& s )
{
    if ( s == "base" )
        return Model::base;
    if ( s == "cosine" )
        return Model::cosine;
    if ( s == "full" )
        return Model::full;
    throw std::invalid_argument( "--model must be base, cosine or full, not '" + s + "'" );
}

inline const char* model_name( Model m )
{
    return m == Model::base ? "base" : m == Model::cosine ? "cosine" : "full";
}

inline pfsph::InteractionEvaluation parse_evaluation( const std::string& s )
{
    if ( s == "per_iteration" || s == "per-iteration" )
        return pfsph::InteractionEvaluation::per_iteration;
    if ( s == "once_per_step" || s == "once-per-step" || s == "once" )
        return pfsph::InteractionEvaluation::once_per_step;
    throw std::invalid_argument( "--evaluation must be per_iteration or once_per_step" );
}

// ---------------------------------------------------------------------------------------------
// Timing loop and its result
// ---------------------------------------------------------------------------------------------

struct Stats
{
    double median = 0, mean = 0, min = 0, max = 0;
    static Stats of( std::vector<double> v )
    {
        Stats s;
        if ( v.empty() )
            return s;
        std::sort( v.begin(), v.end() );
        const std::size_t n = v.size();
        s.median = n % 2 ? v[n / 2] : 0.5 * ( v[n / 2 - 1] + v[n / 2] );
        s.mean = std::accumulate( v.begin(), v.end(), 0.0 ) / double( n );
        s.min = v.front();
        s.max = v.back();
        return s;
    }
};

//! What one measured case produced.
struct CaseResult
{
    std::string label; //!< free text: scene / feature name
    int dim = 0;
    std::string scalar, model, evaluation;
    int min_iterations = 0;
    int grid_reach = 0;
    bool gradient_cache = false; //!< PcisphConfig::cache_kernel_gradients
    long fluid = 0, solid = 0;
    double dx = 0;
    int warmup = 0, steps = 0;
    std::string stage_timing;         //!< inline | separate | off
    Stats step_ms;                    //!< wall time per step (fenced at the end of each step)
    Stats cpu_ms;                     //!< process CPU time per step (all host threads)
    double particle_steps_per_s = 0;  //!< fluid / median step time
    double pair_visits_per_step = 0;  //!< mean over the measured steps (formula in the doc)
    double pair_visits_per_s = 0;     //!< pair_visits_per_step / median step time
    double pairs_h = 0, pairs_kh = 0; //!< mean listed pairs within h and within k h
    double iterations = 0;            //!< mean PCISPH iterations per step
    double density_error = 0;         //!< mean over steps of the mean relative compression
    double dt = 0;                    //!< mean time step, s
    pfsph::StageTimes stages;         //!< accumulated over the timed steps
    double stage_wall_s = 0;          //!< wall time of the steps the stages were timed over
    double kokkos_peak_mb = 0;
    std::string kokkos_peak;
    double rss_peak_mb = 0;
    double device_used_mb = -1;
    std::array<double, 3> load_begin{}, load_end{};
    bool blown_up = false;
    //! per-kernel wall time (ms/step) and calls/step from a pass of `kernel_steps` steps
    struct KernelRow
    {
        std::string name;
        double ms_per_step = 0, calls_per_step = 0;
    };
    std::vector<KernelRow> kernels;
    int kernel_steps = 0;
    double kernel_wall_ms_per_step = 0;
    // accuracy mode
    std::vector<std::pair<double, double>> extra; //!< named numbers, see extra_names
    std::vector<std::string> extra_names;
};

//! Options of the timing loop.
struct TimingOptions
{
    int warmup = 20;
    int steps = 50;
    std::string stage_timing = "inline"; //!< inline: timers on during the measured steps
                                         //!< separate: a second run of `steps` with timers on
                                         //!< off: no breakdown
    bool kernels = false;                //!< a further pass of `steps` steps timing every kernel
};

inline std::string default_stage_timing()
{
#ifdef KOKKOS_ENABLE_CUDA
    // Stage timers fence after every stage: on a GPU that adds a synchronisation per stage,
    // so the wall time is measured without them and the breakdown in a second run.
    if ( std::string( Kokkos::DefaultExecutionSpace::name() ) == "Cuda" )
        return "separate";
#endif
    return "inline";
}

//! Fraction of the listed pairs within h that are fluid-solid pairs (host copy of the rows'
//! counts; not timed).
template <class Solver>
double solid_share_near( const Solver& s )
{
    const int n = s.fluid().count;
    if ( n == 0 )
        return 0;
    auto fn = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), s.fluid_rows().near );
    auto sn = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), s.solid_rows().near );
    double f = 0, b = 0;
    for ( int i = 0; i < n; ++i )
        f += fn( i ), b += sn( i );
    return f + b > 0 ? b / ( f + b ) : 0;
}

//! Neighbour pair visits of one step (each listed row entry read once per loop):
//!   [nu > 0] P_h,fluid + [nu_b > 0] P_h,solid     (viscosity)
//! + P_h                                          (PCISPH diagonal, non-pressure stage)
//! + [force] P_kh + [filter] P_kh                  (interaction force, covariance)
//! + L (2 P_h + [force per-iteration] P_kh)        (density, pressure (+ interaction) loops)
//! with P_h, P_kh the listed pairs within h and within k h (fluid + solid neighbours) and
//! L the step's iterations.
template <class Solver>
double pair_visits( const Solver& s, double p_h, double p_kh, double solid_share, int iterations )
{
    using force = typename Solver::force_type;
    using filter = typename Solver::filter_type;
    const auto& c = s.config();
    double v = 0;
    if ( c.viscosity > 0 )
        v += p_h * ( 1 - solid_share );
    if ( c.boundary_viscosity > 0 )
        v += p_h * solid_share;
    v += p_h;
    if ( force::enabled )
        v += p_kh;
    if ( filter::enabled )
        v += p_kh;
    const bool per_iteration =
        force::enabled && c.evaluation == pfsph::InteractionEvaluation::per_iteration;
    v += iterations * ( 2 * p_h + ( per_iteration ? p_kh : 0 ) );
    return v;
}

//! Warm-up steps, then `steps` measured steps. Fills the timing part of `r`.
template <class Solver>
void time_steps( Solver& s, const TimingOptions& o, CaseResult& r )
{
    using clock = std::chrono::steady_clock;
    r.warmup = o.warmup;
    r.steps = o.steps;
    r.stage_timing = o.stage_timing;
    r.fluid = s.fluid().count;
    r.solid = s.solid().count;
    r.load_begin = load_average();
    s.enable_timing( false );
    for ( int k = 0; k < o.warmup && !r.blown_up; ++k )
        r.blown_up = s.step().status != pfsph::StepReport::Status::ok;

    const double solid_share = solid_share_near( s );
    s.reset_stage_times();
    s.enable_timing( o.stage_timing == "inline" );
    std::vector<double> ms, cpu;
    double visits = 0, ph = 0, pkh = 0, iters = 0, err = 0, dt = 0, wall = 0;
    for ( int k = 0; k < o.steps && !r.blown_up; ++k )
    {
        Kokkos::fence();
        const double c0 = process_cpu_seconds();
        const auto t0 = clock::now();
        const pfsph::StepReport rep = s.step();
        Kokkos::fence();
        const double sec = std::chrono::duration<double>( clock::now() - t0 ).count();
        cpu.push_back( 1e3 * ( process_cpu_seconds() - c0 ) );
        ms.push_back( 1e3 * sec );
        wall += sec;
        r.blown_up = rep.status != pfsph::StepReport::Status::ok;
        const auto pairs = s.neighbour_pairs(); // rows built at the start of this step
        ph += double( pairs.first );
        pkh += double( pairs.second );
        visits += pair_visits( s, double( pairs.first ), double( pairs.second ), solid_share,
                               rep.iterations );
        iters += rep.iterations;
        err += rep.density_error;
        dt += rep.dt;
    }
    const double n = double( std::max<std::size_t>( ms.size(), 1 ) );
    r.step_ms = Stats::of( ms );
    r.cpu_ms = Stats::of( cpu );
    r.pairs_h = ph / n;
    r.pairs_kh = pkh / n;
    r.pair_visits_per_step = visits / n;
    r.iterations = iters / n;
    r.density_error = err / n;
    r.dt = dt / n;
    if ( r.step_ms.median > 0 )
    {
        r.particle_steps_per_s = double( r.fluid ) / ( 1e-3 * r.step_ms.median );
        r.pair_visits_per_s = r.pair_visits_per_step / ( 1e-3 * r.step_ms.median );
    }
    if ( o.stage_timing == "inline" )
    {
        r.stages = s.stage_times();
        r.stage_wall_s = wall;
    }
    else if ( o.stage_timing == "separate" && !r.blown_up )
    {
        s.reset_stage_times();
        s.enable_timing( true );
        const auto t0 = clock::now();
        for ( int k = 0; k < o.steps && !r.blown_up; ++k )
            r.blown_up = s.step().status != pfsph::StepReport::Status::ok;
        Kokkos::fence();
        r.stage_wall_s = std::chrono::duration<double>( clock::now() - t0 ).count();
        r.stages = s.stage_times();
    }
    s.enable_timing( false );
    if ( o.kernels && !r.blown_up )
    {
        KernelTimer::start();
        const auto t0 = clock::now();
        for ( int k = 0; k < o.steps && !r.blown_up; ++k )
            r.blown_up = s.step().status != pfsph::StepReport::Status::ok;
        Kokkos::fence();
        const double wall = std::chrono::duration<double>( clock::now() - t0 ).count();
        KernelTimer::stop();
        r.kernel_steps = o.steps;
        r.kernel_wall_ms_per_step = 1e3 * wall / o.steps;
        for ( const auto& kv : KernelTimer::totals() )
            r.kernels.push_back( { kv.first, 1e3 * kv.second.seconds / o.steps,
                                   double( kv.second.calls ) / o.steps } );
        std::sort( r.kernels.begin(), r.kernels.end(),
                   []( const CaseResult::KernelRow& a, const CaseResult::KernelRow& b ) {
                       return a.ms_per_step > b.ms_per_step;
                   } );
    }
    r.load_end = load_average();
    r.kokkos_peak_mb = MemoryTracker::peak_mb_total();
    r.kokkos_peak = MemoryTracker::summary();
    r.rss_peak_mb = peak_rss_mb();
    r.device_used_mb = device_used_mb();
}

template <class Solver>
void describe_solver( const Solver& s, CaseResult& r )
{
    r.dim = Solver::dim;
    r.scalar = std::is_same<typename Solver::scalar_type, float>::value ? "float" : "double";
    r.dx = double( s.config().spacing );
    r.min_iterations = s.config().min_iterations;
    r.grid_reach = s.config().grid_reach;
    r.gradient_cache = s.caches_kernel_gradients();
    r.evaluation = !Solver::force_type::enabled ? "-"
                   : s.config().evaluation == pfsph::InteractionEvaluation::per_iteration
                       ? "per_iteration"
                       : "once_per_step";
}

// ---------------------------------------------------------------------------------------------
// Output
// ---------------------------------------------------------------------------------------------

inline std::string fmt( double v, int precision = 3 )
{
    std::ostringstream os;
    os << std::setprecision( precision ) << v;
    return os.str();
}
inline std::string fixed( double v, int digits )
{
    std::ostringstream os;
    os << std::fixed << std::setprecision( digits ) << v;
    return os.str();
}

//! A text table with right-aligned columns.
class Table
{
  public:
    explicit Table( std::vector<std::string> header ) { _rows.push_back( std::move( header ) ); }
    void add( std::vector<std::string> row ) { _rows.push_back( std::move( row ) ); }
    void print( std::ostream& os ) const
    {
        std::vector<std::size_t> w;
        for ( const auto& r : _rows )
            for ( std::size_t c = 0; c < r.size(); ++c )
            {
                if ( w.size() <= c )
                    w.push_back( 0 );
                w[c] = std::max( w[c], r[c].size() );
            }
        for ( std::size_t k = 0; k < _rows.size(); ++k )
        {
            os << "|";
            for ( std::size_t c = 0; c < _rows[k].size(); ++c )
                os << " " << std::setw( int( w[c] ) ) << _rows[k][c] << " |";
            os << "\n";
            if ( k == 0 )
            {
                os << "|";
                for ( std::size_t c = 0; c < w.size(); ++c )
                    os << std::string( w[c] + 1, '-' ) << ":|";
                os << "\n";
            }
        }
    }

  private:
    std::vector<std::vector<std::string>> _rows;
};

inline double stage_ms( const CaseResult& r, double seconds )
{
    return r.stages.steps > 0 ? 1e3 * seconds / double( r.stages.steps ) : 0;
}

//! Per-stage ms/step and share of the timed wall time; "other" is the untimed remainder of
//! the step (pressure reset, time-step control, the step's own bookkeeping).
inline void add_stage_columns( const CaseResult& r, std::vector<std::string>& row )
{
    const pfsph::StageTimes& t = r.stages;
    if ( t.steps == 0 || r.stage_wall_s <= 0 )
    {
        for ( int k = 0; k < 7; ++k )
            row.push_back( "-" );
        return;
    }
    const double wall = r.stage_wall_s;
    auto cell = [&]( double s ) {
        return fixed( stage_ms( r, s ), 2 ) + " (" + fixed( 100 * s / wall, 0 ) + "%)";
    };
    row.push_back( cell( t.neighbours ) );
    row.push_back( cell( t.non_pressure ) );
    row.push_back( cell( t.predict ) );
    row.push_back( cell( t.density ) );
    row.push_back( cell( t.pressure ) );
    row.push_back( cell( t.integrate ) );
    row.push_back( cell( std::max( 0.0, wall - t.total() ) ) );
}

inline std::vector<std::string> stage_header()
{
    return { "neighbours", "non-pressure", "predict", "density", "pressure", "integrate", "other" };
}

//! The per-kernel table of the results that have one.
inline void print_kernels( const std::vector<CaseResult>& results, std::ostream& os )
{
    for ( const auto& r : results )
    {
        if ( r.kernels.empty() )
            continue;
        os << "\nKernels, " << r.dim << "D " << r.label << " " << r.model << " fluid " << r.fluid
           << " (" << r.kernel_steps << " steps, every kernel fenced; step "
           << fixed( r.kernel_wall_ms_per_step, 2 ) << " ms):\n";
        Table t( { "kernel", "calls/step", "ms/step", "% of step" } );
        double sum = 0;
        for ( const auto& q : r.kernels )
        {
            sum += q.ms_per_step;
            t.add( { q.name, fixed( q.calls_per_step, 1 ), fixed( q.ms_per_step, 3 ),
                     fixed( 100 * q.ms_per_step / r.kernel_wall_ms_per_step, 1 ) } );
        }
        t.add( { "(outside kernels: copies, fences, host)", "-",
                 fixed( std::max( 0.0, r.kernel_wall_ms_per_step - sum ), 3 ),
                 fixed( 100 * std::max( 0.0, r.kernel_wall_ms_per_step - sum ) /
                            r.kernel_wall_ms_per_step,
                        1 ) } );
        t.print( os );
    }
}

inline std::string json_string( const std::string& s )
{
    std::string o = "\"";
    for ( char ch : s )
    {
        if ( ch == '"' || ch == '\\' )
            o += '\\';
        if ( static_cast<unsigned char>( ch ) < 0x20 )
            continue;
        o += ch;
    }
    return o + "\"";
}

inline std::string json_number( double v )
{
    if ( !std::isfinite( v ) )
        return "null";
    std::ostringstream os;
    os << std::setprecision( 10 ) << v;
    return os.str();
}

//! Flat name/value list of one result (the CSV columns and the JSON keys).
inline std::vector<std::pair<std::string, std::string>> fields( const CaseResult& r )
{
    std::vector<std::pair<std::string, std::string>> f;
    auto s = [&]( const std::string& k, const std::string& v ) {
        f.emplace_back( k, json_string( v ) );
    };
    auto n = [&]( const std::string& k, double v ) { f.emplace_back( k, json_number( v ) ); };
    s( "label", r.label );
    n( "dim", r.dim );
    s( "scalar", r.scalar );
    s( "model", r.model );
    s( "evaluation", r.evaluation );
    n( "min_iterations", r.min_iterations );
    n( "grid_reach", r.grid_reach );
    n( "gradient_cache", r.gradient_cache ? 1 : 0 );
    n( "fluid", double( r.fluid ) );
    n( "solid", double( r.solid ) );
    n( "dx", r.dx );
    n( "warmup", r.warmup );
    n( "steps", r.steps );
    n( "step_ms_median", r.step_ms.median );
    n( "step_ms_mean", r.step_ms.mean );
    n( "step_ms_min", r.step_ms.min );
    n( "step_ms_max", r.step_ms.max );
    n( "cpu_ms_median", r.cpu_ms.median );
    n( "cpu_ms_mean", r.cpu_ms.mean );
    n( "particle_steps_per_s", r.particle_steps_per_s );
    n( "pair_visits_per_step", r.pair_visits_per_step );
    n( "pair_visits_per_s", r.pair_visits_per_s );
    n( "pairs_h", r.pairs_h );
    n( "pairs_kh", r.pairs_kh );
    n( "iterations", r.iterations );
    n( "density_error", r.density_error );
    n( "dt", r.dt );
    s( "stage_timing", r.stage_timing );
    n( "stage_steps", double( r.stages.steps ) );
    n( "stage_wall_s", r.stage_wall_s );
    n( "ms_neighbours", stage_ms( r, r.stages.neighbours ) );
    n( "ms_non_pressure", stage_ms( r, r.stages.non_pressure ) );
    n( "ms_predict", stage_ms( r, r.stages.predict ) );
    n( "ms_density", stage_ms( r, r.stages.density ) );
    n( "ms_pressure", stage_ms( r, r.stages.pressure ) );
    n( "ms_integrate", stage_ms( r, r.stages.integrate ) );
    n( "ms_other", stage_ms( r, std::max( 0.0, r.stage_wall_s - r.stages.total() ) ) );
    n( "kokkos_peak_mb", r.kokkos_peak_mb );
    s( "kokkos_peak", r.kokkos_peak );
    n( "rss_peak_mb", r.rss_peak_mb );
    n( "device_used_mb", r.device_used_mb );
    n( "load1_begin", r.load_begin[0] );
    n( "load1_end", r.load_end[0] );
    n( "blown_up", r.blown_up ? 1 : 0 );
    for ( std::size_t k = 0; k < r.extra.size(); ++k )
    {
        n( r.extra_names[k], r.extra[k].first );
        if ( !std::isnan( r.extra[k].second ) )
            n( r.extra_names[k] + "_ref", r.extra[k].second );
    }
    return f;
}

//! Writes the results as JSON (file name ending in .json) or CSV (anything else).
inline void write_results( const std::string& path, const std::string& program, const Machine& m,
                           const std::string& command, const std::vector<CaseResult>& results )
{
    std::ofstream os( path );
    if ( !os )
        throw std::runtime_error( "cannot write " + path );
    const bool json = path.size() >= 5 && path.substr( path.size() - 5 ) == ".json";
    const auto l = load_average();
    if ( json )
    {
        os << "{\n  \"program\": " << json_string( program )
           << ",\n  \"command\": " << json_string( command )
           << ",\n  \"machine\": {\"date\": " << json_string( m.date )
           << ", \"revision\": " << json_string( m.revision )
           << ", \"cpu\": " << json_string( m.cpu ) << ", \"cores\": " << m.cores
           << ", \"exec_space\": " << json_string( m.exec_space )
           << ", \"concurrency\": " << m.concurrency << ", \"host_threads\": " << m.host_threads
           << ", \"device\": " << json_string( m.device )
           << ", \"kokkos\": " << json_string( m.kokkos_version )
           << ", \"compiler\": " << json_string( m.compiler )
           << ", \"env\": " << json_string( m.omp_env ) << ", \"load_average_at_end\": [" << l[0]
           << ", " << l[1] << ", " << l[2] << "]},\n  \"results\": [\n";
        for ( std::size_t k = 0; k < results.size(); ++k )
        {
            os << "    {";
            const auto f = fields( results[k] );
            for ( std::size_t j = 0; j < f.size(); ++j )
                os << ( j ? ", " : "" ) << json_string( f[j].first ) << ": " << f[j].second;
            if ( !results[k].kernels.empty() )
            {
                os << ", \"kernels\": [";
                for ( std::size_t j = 0; j < results[k].kernels.size(); ++j )
                {
                    const auto& q = results[k].kernels[j];
                    os << ( j ? ", " : "" ) << "{\"name\": " << json_string( q.name )
                       << ", \"ms_per_step\": " << json_number( q.ms_per_step )
                       << ", \"calls_per_step\": " << json_number( q.calls_per_step ) << "}";
                }
                os << "]";
            }
            os << "}" << ( k + 1 < results.size() ? "," : "" ) << "\n";
        }
        os << "  ]\n}\n";
    }
    else
    {
        os << "# " << program << " " << command << "\n# " << m.date << " " << m.revision << " "
           << m.cpu << " (" << m.cores << " CPUs) " << m.exec_space << " concurrency "
           << m.concurrency << " " << m.device << " " << m.omp_env << "\n";
        std::vector<std::string> header;
        for ( const auto& r : results )
            for ( const auto& kv : fields( r ) )
                if ( std::find( header.begin(), header.end(), kv.first ) == header.end() )
                    header.push_back( kv.first );
        for ( std::size_t j = 0; j < header.size(); ++j )
            os << ( j ? "," : "" ) << header[j];
        os << "\n";
        for ( const auto& r : results )
        {
            const auto f = fields( r );
            for ( std::size_t j = 0; j < header.size(); ++j )
            {
                std::string v;
                for ( const auto& kv : f )
                    if ( kv.first == header[j] )
                        v = kv.second;
                os << ( j ? "," : "" ) << v;
            }
            os << "\n";
        }
    }
}

inline std::string command_line( int argc, char* argv[] )
{
    std::string s;
    for ( int i = 0; i < argc; ++i )
        s += ( i ? " " : "" ) + std::string( argv[i] );
    return s;
}

} // namespace pfsph_bench
