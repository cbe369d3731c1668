//! Tests of the scene runner (pfsph/io/runner.hpp), in-process: bad scenes write nothing, a tiny
//! 2D scene writes every output, a blow-up stops with exit code 2 and keeps only good frames,
//! foreign directories are never replaced, an interrupt leaves the old output as it was;
//! tracked bodies (shape metrics in 2D and 3D from host arrays), bubbles in air and emitters.
//! Only 2D double cubic-spline solvers are instantiated here, without a force and with the
//! cosine force (bubbles in air need one), to keep the compile time down.

#include "pfsph/io/base64.hpp"
#include "pfsph/io/diagnostics.hpp"
#include "pfsph/io/runner.hpp"
#include "pfsph/scene/emitter.hpp"

#include "test_files.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace
{

namespace fs = std::filesystem;
using nlohmann::json;
using pfsph::io::RunnerOptions;

using Choice2d =
    pfsph::io::RunChoice<2, double, pfsph::CubicSpline, pfsph::NoForce, pfsph::NoFilter>;
using Choice2dCosine =
    pfsph::io::RunChoice<2, double, pfsph::CubicSpline, pfsph::CosineForce, pfsph::NoFilter>;
// the 3D bubble jet (OnePuffOfBubbleMaterialClosesIntoOneRoundBubble)
using Choice3dCosine =
    pfsph::io::RunChoice<3, float, pfsph::CubicSpline, pfsph::CosineForce, pfsph::NoFilter>;
using TestChoices = std::tuple<Choice2d, Choice2dCosine, Choice3dCosine>;

using pfsph_test::read_text;
using pfsph_test::write_text;

//! A fresh, empty directory for one test.
fs::path scratch( const std::string& name )
{
    return pfsph_test::scratch_directory( "runner", name );
}

//! A small 2D dam break: 10 x 15 cells of water (dx = 1 cm) in a 30 x 20 cm tank, 10 ms.
json tiny_scene()
{
    return json::parse( R"({
        "name": "tiny",
        "dim": 2,
        "domain": { "min": [0.0, 0.0], "max": [0.3, 0.2] },
        "particle_spacing": 0.01,
        "gravity": [0.0, -9.81],
        "time": { "end": 0.01, "dt_max": 7e-4 },
        "solver": { "solid_volume": "rest" },
        "viscosity": { "id": "morris", "nu": 1e-4 },
        "phases": [
            { "name": "water", "kind": "fluid", "rest_density": 1000.0 },
            { "name": "wall", "kind": "solid" }
        ],
        "fluid_blocks": [ { "phase": "water", "box": { "min": [0.0, 0.0], "max": [0.1, 0.15] } } ],
        "solid_blocks": [ { "phase": "wall", "container": { "min": [0.0, 0.0], "max": [0.3, 0.2], "layers": 3 } } ],
        "output": { "interval": 0.0025, "image_width": 120 }
    })" );
}

struct RunResult
{
    int code;
    std::string messages;
};

//! Runs `scene` (written to `<dir>/scene.json`) into `output` with the 2D test solver.
RunResult run( const fs::path& dir, const json& scene, const fs::path& output,
               RunnerOptions options = {} )
{
    const fs::path file = dir / "scene.json";
    write_text( file, scene.dump( 2 ) );
    std::ostringstream messages;
    options.scene = file.string();
    options.output = output.string();
    options.messages = &messages;
    if ( !options.progress && !options.quiet )
        options.progress = pfsph::io::ProgressMode::tenths;
    const int code = pfsph::io::run_scene<TestChoices>( options );
    return { code, messages.str() };
}

//! Names in `dir` (files and directories), sorted.
std::vector<std::string> listing( const fs::path& dir )
{
    std::vector<std::string> names;
    for ( const auto& entry : fs::directory_iterator( dir ) )
        names.push_back( entry.path().filename().string() );
    std::sort( names.begin(), names.end() );
    return names;
}

//! Every floating-point value of every DataArray of a .vtu written by the runner (compressed).
std::vector<double> vtu_values( const fs::path& path, std::size_t& points )
{
    const std::string xml = read_text( path );
    std::smatch match;
    points = 0;
    if ( std::regex_search( xml, match, std::regex( "NumberOfPoints=\"([0-9]+)\"" ) ) )
        points = std::stoul( match[1] );
    std::vector<double> values;
    const std::regex array( "<DataArray type=\"(Float32|Float64)\"[^>]*>\\s*([^<]*)</DataArray>" );
    for ( auto it = std::sregex_iterator( xml.begin(), xml.end(), array );
          it != std::sregex_iterator(); ++it )
    {
        std::string text;
        for ( char c : ( *it )[2].str() )
            if ( !std::isspace( static_cast<unsigned char>( c ) ) )
                text += c;
        // Header [blocks, block size, last size, compressed sizes...] in its own base64 chunk.
        const std::vector<std::uint8_t> first = pfsph::io::base64_decode( text.substr( 0, 16 ) );
        std::uint64_t blocks = 0;
        std::memcpy( &blocks, first.data(), 8 );
        const std::size_t header_chars = ( 8 * ( 3 + blocks ) + 2 ) / 3 * 4;
        const std::vector<std::uint8_t> header =
            pfsph::io::base64_decode( text.substr( 0, header_chars ) );
        std::vector<std::uint64_t> h( 3 + blocks );
        std::memcpy( h.data(), header.data(), h.size() * 8 );
        const std::vector<std::uint8_t> data =
            pfsph::io::base64_decode( text.substr( header_chars ) );
        std::vector<std::uint8_t> raw;
        std::size_t offset = 0;
        for ( std::uint64_t b = 0; b < blocks; ++b )
        {
            uLongf size = b + 1 == blocks && h[2] != 0 ? h[2] : h[1];
            std::vector<std::uint8_t> block( size );
            EXPECT_EQ( uncompress( block.data(), &size, data.data() + offset, h[3 + b] ), Z_OK );
            raw.insert( raw.end(), block.begin(), block.begin() + size );
            offset += h[3 + b];
        }
        if ( ( *it )[1] == "Float64" )
            for ( std::size_t k = 0; k + 8 <= raw.size(); k += 8 )
            {
                double v;
                std::memcpy( &v, raw.data() + k, 8 );
                values.push_back( v );
            }
        else
            for ( std::size_t k = 0; k + 4 <= raw.size(); k += 4 )
            {
                float v;
                std::memcpy( &v, raw.data() + k, 4 );
                values.push_back( v );
            }
    }
    return values;
}

//! Rows of a CSV file of numbers (after the header).
std::vector<std::vector<double>> csv_rows( const fs::path& path, std::string& header )
{
    std::ifstream in( path );
    std::getline( in, header );
    std::vector<std::vector<double>> rows;
    std::string line;
    while ( std::getline( in, line ) )
    {
        std::vector<double> row;
        std::stringstream cells( line );
        std::string cell;
        while ( std::getline( cells, cell, ',' ) )
            row.push_back( std::strtod( cell.c_str(), nullptr ) );
        rows.push_back( row );
    }
    return rows;
}

//! Index of column `name` in a CSV header; -1 if absent.
int column_of( const std::string& header, const std::string& name )
{
    std::stringstream cells( header );
    std::string cell;
    for ( int k = 0; std::getline( cells, cell, ',' ); ++k )
        if ( cell == name )
            return k;
    return -1;
}

//! Index of column `name`, which must be there (a failure names it; 0 then).
std::size_t required_column( const std::string& header, const std::string& name )
{
    const int k = column_of( header, name );
    EXPECT_GE( k, 0 ) << "no column " << name;
    return static_cast<std::size_t>( std::max( k, 0 ) );
}

//! A quiet run of `scene` to `end` in scratch folder `name`, which must finish: the CSV rows
//! and header.
struct QuietRun
{
    fs::path dir;
    std::string header;
    std::vector<std::vector<double>> rows;
};
QuietRun run_quietly( const std::string& name, const json& scene, double end )
{
    QuietRun r{ scratch( name ), {}, {} };
    RunnerOptions options;
    options.end = end;
    options.quiet = true;
    const RunResult result = run( r.dir, scene, r.dir / "out", options );
    EXPECT_EQ( result.code, pfsph::io::exit_done ) << result.messages;
    if ( result.code == pfsph::io::exit_done )
        r.rows = csv_rows( r.dir / "out" / "diagnostics.csv", r.header );
    return r;
}

// ---- bad scenes ----------------------------------------------------------------------------

//! A scene spoiled in one field, and the field its error must name.
struct BadCase
{
    const char* what;
    std::string field;
    std::function<void( json& )> spoil;
};

//! A run that failed on a bad scene: its message names the file, the field (quoted) and what
//! was expected.
void expect_rejection_names( const RunResult& result, const fs::path& file,
                             const std::string& field )
{
    EXPECT_EQ( result.code, pfsph::io::exit_failure );
    EXPECT_NE( result.messages.find( file.string() ), std::string::npos ) << result.messages;
    EXPECT_NE( result.messages.find( "\"" + field + "\"" ), std::string::npos ) << result.messages;
    EXPECT_NE( result.messages.find( "expected" ), std::string::npos ) << result.messages;
}

//! Runs each spoiled copy of `base` in scratch folder `name`: the run fails, its message names
//! the scene file, the field (quoted) and what was expected, and no output folder appears.
void expect_rejected( const std::string& name, const json& base, const std::vector<BadCase>& cases )
{
    const fs::path dir = scratch( name );
    for ( const BadCase& c : cases )
    {
        SCOPED_TRACE( c.what );
        json scene = base;
        c.spoil( scene );
        const RunResult result = run( dir, scene, dir / "out" );
        expect_rejection_names( result, dir / "scene.json", c.field );
        EXPECT_FALSE( fs::exists( dir / "out" ) );
    }
}

TEST( Runner, BadScenesFailNamingFileAndFieldAndWriteNothing )
{
    const std::vector<BadCase> cases = {
        { "negative support", "support_factor", []( json& s ) { s["support_factor"] = -2.0; } },
        { "zero particles", "fluid_blocks", []( json& s ) { s["fluid_blocks"] = json::array(); } },
        { "fluid outside the domain", "fluid_blocks[0].box.max[0]",
          []( json& s ) { s["fluid_blocks"][0]["box"]["max"][0] = 0.5; } },
        { "unknown model id", "kernel", []( json& s ) { s["kernel"] = "gaussian"; } },
        { "NaN as a string", "particle_spacing", []( json& s ) { s["particle_spacing"] = "NaN"; } },
        { "removed warm start", "solver.warm_start",
          []( json& s ) { s["solver"]["warm_start"] = true; } },
        { "tracking an unknown phase", "diagnostics.track[0]",
          []( json& s ) {
              s["diagnostics"] = { { "track", { "air" } } };
          } },
        { "tracking a solid phase", "diagnostics.track[0].phases[0]",
          []( json& s ) {
              s["diagnostics"] =
                  json::parse( R"({ "track": [ { "name": "b", "phases": ["wall"] } ] })" );
          } },
        { "tracking a phase twice in one body", "diagnostics.track[0].phases[1]",
          []( json& s ) {
              s["diagnostics"] = json::parse(
                  R"({ "track": [ { "name": "b", "phases": ["water", "water"] } ] })" );
          } },
        { "two tracked bodies of one name", "diagnostics.track[1]",
          []( json& s ) {
              s["diagnostics"] = { { "track", { "water", "water" } } };
          } },
        { "a tracked body that is a number", "diagnostics.track[0]",
          []( json& s ) {
              s["diagnostics"] = { { "track", { 3 } } };
          } },
        { "an unknown diagnostics key", "diagnostics.bubbles",
          []( json& s ) {
              s["diagnostics"] = { { "bubbles", { "water" } } };
          } },
        { "filter without a force", "interaction.filter",
          []( json& s ) {
              s["interaction"] = { { "force", "none" }, { "filter", json::object() } };
          } },
    };
    const fs::path dir = scratch( "bad" );
    const fs::path output = dir / "out";
    fs::create_directories( output );
    write_text( output / "sentinel.txt", "old results" );
    for ( const BadCase& c : cases )
    {
        SCOPED_TRACE( c.what );
        json scene = tiny_scene();
        c.spoil( scene );
        const RunResult result = run( dir, scene, output );
        expect_rejection_names( result, dir / "scene.json", c.field );
        EXPECT_EQ( listing( output ), std::vector<std::string>{ "sentinel.txt" } );
        EXPECT_EQ( read_text( output / "sentinel.txt" ), "old results" );
        EXPECT_EQ( listing( dir ), ( std::vector<std::string>{ "out", "scene.json" } ) );
    }
}

TEST( Runner, SceneWithoutCompiledSolverWritesNothing )
{
    const fs::path dir = scratch( "no_solver" );
    json scene = tiny_scene();
    scene["kernel"] = "wendland_c2"; // valid, but not among TestChoices
    const RunResult result = run( dir, scene, dir / "out" );
    EXPECT_EQ( result.code, pfsph::io::exit_failure );
    EXPECT_NE( result.messages.find( "no solver" ), std::string::npos ) << result.messages;
    EXPECT_NE( result.messages.find( "2D double cubic_spline, force none" ), std::string::npos )
        << result.messages;
    EXPECT_EQ( listing( dir ), std::vector<std::string>{ "scene.json" } );
}

TEST( Runner, RefusesToReplaceAForeignDirectory )
{
    const fs::path dir = scratch( "foreign" );
    const fs::path output = dir / "out";
    fs::create_directories( output );
    write_text( output / "thesis.tex", "precious" );
    const RunResult result = run( dir, tiny_scene(), output );
    EXPECT_EQ( result.code, pfsph::io::exit_failure );
    EXPECT_NE( result.messages.find( "refusing" ), std::string::npos ) << result.messages;
    EXPECT_EQ( listing( output ), std::vector<std::string>{ "thesis.tex" } );
    EXPECT_EQ( listing( dir ), ( std::vector<std::string>{ "out", "scene.json" } ) );
}

// ---- a good run ----------------------------------------------------------------------------

TEST( Runner, TinySceneWritesEveryOutput )
{
    const fs::path dir = scratch( "tiny" );
    const fs::path output = dir / "out";
    // An earlier run's output is replaced as a whole.
    fs::create_directories( output );
    write_text( output / "summary.json", R"({ "generator": "pfsph_run" })" );
    write_text( output / "particles_000099.vtu", "stale" );

    const RunResult result = run( dir, tiny_scene(), output );
    ASSERT_EQ( result.code, pfsph::io::exit_done ) << result.messages;
    EXPECT_EQ( listing( dir ), ( std::vector<std::string>{ "out", "scene.json" } ) );
    EXPECT_FALSE( fs::exists( output / "particles_000099.vtu" ) );
    EXPECT_FALSE( fs::exists( output / "blowup.txt" ) );

    // Frames at 0, 2.5, 5, 7.5 and 10 ms.
    const int frames = 5;
    const std::string pvd = read_text( output / "particles.pvd" );
    for ( int f = 0; f < frames; ++f )
    {
        char name[64];
        std::snprintf( name, sizeof( name ), "particles_%06d.vtu", f );
        EXPECT_NE( pvd.find( name ), std::string::npos ) << name;
        std::size_t points = 0;
        const std::vector<double> values = vtu_values( output / name, points );
        EXPECT_EQ( points, 150u ) << name;
        EXPECT_GT( values.size(), 150u * 5 );
        for ( double v : values )
            ASSERT_TRUE( std::isfinite( v ) ) << name;
        std::snprintf( name, sizeof( name ), "frame_%06d.png", f );
        const std::string png = read_text( output / name );
        ASSERT_GT( png.size(), 24u ) << name;
        EXPECT_EQ( png.substr( 1, 3 ), "PNG" );
        const auto* ihdr = reinterpret_cast<const unsigned char*>( png.data() + 16 );
        EXPECT_EQ( ( ihdr[0] << 24 ) | ( ihdr[1] << 16 ) | ( ihdr[2] << 8 ) | ihdr[3], 120 );
    }
    EXPECT_FALSE( fs::exists( output / "particles_000005.vtu" ) );
    std::size_t solids = 0;
    vtu_values( output / "solids.vtu", solids );
    EXPECT_EQ( solids, 36u * 23u - 30u * 20u ); // 3 layers round 30 x 20 cells, open top

    std::string header;
    const auto rows = csv_rows( output / "diagnostics.csv", header );
    EXPECT_EQ( header,
               "time,step,dt,kinetic_energy,max_density_error,pcisph_iterations,density_error,"
               "removed,water_count,water_volume,water_com_x,water_com_y,water_mean_vx,"
               "water_mean_vy,water_bbox_min_x,water_bbox_min_y,water_bbox_max_x,"
               "water_bbox_max_y" );
    ASSERT_EQ( rows.size(), std::size_t( frames ) );
    for ( std::size_t r = 0; r < rows.size(); ++r )
    {
        ASSERT_EQ( rows[r].size(), 18u );
        EXPECT_NEAR( rows[r][0], 0.0025 * r, 1e-12 ); // output times hit exactly
        if ( r > 0 )
        {
            EXPECT_GT( rows[r][0], rows[r - 1][0] );
            EXPECT_GT( rows[r][1], rows[r - 1][1] ); // steps
            EXPECT_GT( rows[r][3], 0.0 );            // kinetic energy once falling
            EXPECT_GE( rows[r][5], 1.0 );            // iterations
        }
        EXPECT_EQ( rows[r][8], 150.0 );
        EXPECT_NEAR( rows[r][9], 150 * 1e-4, 150 * 1e-4 * 0.05 ); // count * V0, V0 ~ dx^2
        EXPECT_DOUBLE_EQ( rows[r][9], rows[0][9] );
        EXPECT_LT( rows[r][11], 0.075 + 1e-9 ); // centre of mass falls
    }
    EXPECT_LT( rows.back()[13], 0.0 ); // mean vertical velocity points down

    const json summary = json::parse( read_text( output / "summary.json" ) );
    EXPECT_EQ( summary["generator"], "pfsph_run" );
    EXPECT_EQ( summary["scene"], "tiny" );
    EXPECT_EQ( summary["dim"], 2 );
    EXPECT_EQ( summary["scalar"], "double" );
    EXPECT_EQ( summary["status"], "ok" );
    EXPECT_EQ( summary["surface_area_minimisation"].get<double>(), 0.0 );
    EXPECT_EQ( summary["particles"]["fluid"], 150 );
    EXPECT_EQ( summary["steps"], rows.back()[1] );
    EXPECT_NEAR( summary["final_time_s"].get<double>(), 0.01, 1e-12 );
    EXPECT_GT( summary["ms_per_step"].get<double>(), 0.0 );
    EXPECT_GT( summary["wall_time_s"].get<double>(), 0.0 );

    // Progress: a line at every tenth of the run, and the closing line.
    std::size_t lines = 0;
    std::istringstream text( result.messages );
    for ( std::string line; std::getline( text, line ); )
        lines += line.rfind( "t ", 0 ) == 0 ? 1 : 0;
    EXPECT_EQ( lines, 10u ) << result.messages;
    EXPECT_NE( result.messages.find( "done" ), std::string::npos ) << result.messages;
}

TEST( Runner, EndOptionReplacesTheScenesEndTime )
{
    const fs::path dir = scratch( "end" );
    RunnerOptions options;
    options.end = 0.004;
    options.quiet = true;
    const RunResult result = run( dir, tiny_scene(), dir / "out", options );
    ASSERT_EQ( result.code, pfsph::io::exit_done ) << result.messages;
    EXPECT_EQ( result.messages, "" ); // quiet
    std::string header;
    const auto rows = csv_rows( dir / "out" / "diagnostics.csv", header );
    ASSERT_EQ( rows.size(), 3u ); // 0, 2.5 ms, 4 ms
    EXPECT_NEAR( rows.back()[0], 0.004, 1e-12 );
}

// A gate (a solid phase with a "motion") lifted out of the tiny tank: the runner writes the
// solids at every output time (solids.pvd), the gate where the motion puts it, the walls
// where they were.
TEST( Runner, MovingSolidsAreWrittenAtEveryOutputTime )
{
    const fs::path dir = scratch( "gate" );
    json scene = tiny_scene();
    scene["phases"].push_back( json::parse(
        R"({ "name": "gate", "kind": "solid",
             "motion": { "id": "linear", "velocity": [0.0, 2.0], "distance": 0.3 } })" ) );
    scene["solid_blocks"].push_back(
        json::parse( R"({ "phase": "gate", "box": { "min": [0.1, 0.0], "max": [0.13, 0.2] } })" ) );
    const RunResult result = run( dir, scene, dir / "out" );
    ASSERT_EQ( result.code, pfsph::io::exit_done ) << result.messages;
    const fs::path output = dir / "out";
    const std::string pvd = read_text( output / "solids.pvd" );
    std::vector<std::string> frames;
    for ( const std::string& name : listing( output ) )
        if ( name.rfind( "solids_", 0 ) == 0 )
            frames.push_back( name );
    ASSERT_EQ( frames.size(), 5u ); // 0, 2.5, 5, 7.5, 10 ms
    for ( const std::string& name : frames )
        EXPECT_NE( pvd.find( name ), std::string::npos ) << name;
    // The values end with the points (x, y, 0). The gate (3 x 20 particles) is as high as the
    // walls at the start (20 cells); its top rises by 2 m/s x 10 ms.
    auto top = [&]( const std::string& name ) {
        std::size_t n = 0;
        const std::vector<double> values = vtu_values( output / name, n );
        EXPECT_EQ( n, 36u * 23u - 30u * 20u + 60u ) << name;
        double y = -1.0;
        for ( std::size_t i = 0; i < n; ++i )
            y = std::max( y, values[values.size() - 3 * n + 3 * i + 1] );
        return y;
    };
    EXPECT_NEAR( top( frames.back() ) - top( frames.front() ), 0.02, 1e-6 );
    EXPECT_NEAR( top( frames.front() ), 0.195, 1e-6 );
}

// A paddle (3 x 10 particles, x 0.1-0.13, y 0.05-0.15) turning counter-clockwise about its
// centre by a quarter turn within 5 ms and then stopping: the written solids show it lying along
// x, its left arm (x' = 0.115 - (y - 0.1), y' = 0.1 + (x - 0.115)) where no solid was at first.
TEST( Runner, RotatingSolidsAreWrittenWhereTheyTurn )
{
    const fs::path dir = scratch( "paddle" );
    json scene = tiny_scene();
    scene["phases"].push_back( json::parse(
        R"({ "name": "paddle", "kind": "solid",
             "motion": { "id": "rotation", "pivot": [0.115, 0.1], "angular_velocity": 314.159265,
                         "angle": 1.5707963 } })" ) );
    scene["solid_blocks"].push_back( json::parse(
        R"({ "phase": "paddle", "box": { "min": [0.1, 0.05], "max": [0.13, 0.15] } })" ) );
    const RunResult result = run( dir, scene, dir / "out" );
    ASSERT_EQ( result.code, pfsph::io::exit_done ) << result.messages;
    const fs::path output = dir / "out";
    std::vector<std::string> frames;
    for ( const std::string& name : listing( output ) )
        if ( name.rfind( "solids_", 0 ) == 0 )
            frames.push_back( name );
    ASSERT_EQ( frames.size(), 5u ); // 0, 2.5, 5, 7.5, 10 ms
    auto left_arm = [&]( const std::string& name ) {
        std::size_t n = 0;
        const std::vector<double> values = vtu_values( output / name, n );
        EXPECT_EQ( n, 36u * 23u - 30u * 20u + 30u ) << name;
        int inside = 0;
        for ( std::size_t i = 0; i < n; ++i )
        {
            const double x = values[values.size() - 3 * n + 3 * i];
            const double y = values[values.size() - 3 * n + 3 * i + 1];
            inside += x > 0.055 && x < 0.105 && y > 0.085 && y < 0.115;
        }
        return inside;
    };
    EXPECT_EQ( left_arm( frames.front() ), 0 );
    EXPECT_EQ( left_arm( frames[3] ), 12 ); // x' 0.07-0.10 x 3 layers, stopped at a quarter turn
    EXPECT_EQ( left_arm( frames.back() ), 12 );
}

// A floating box dropped from above the water: bodies.csv has a row per output time with the
// named columns, and the box falls freely (y = y0 - g t^2 / 2 to 1 mm) until it meets water;
// its solids are written at every output time.
TEST( Runner, FloatingBodyIsWrittenToBodiesCsv )
{
    const fs::path dir = scratch( "floating" );
    json scene = tiny_scene();
    scene["phases"].push_back(
        json::parse( R"({ "name": "box", "kind": "solid", "floating": { "density": 500.0 } })" ) );
    scene["solid_blocks"].push_back( json::parse(
        R"({ "phase": "box", "box": { "min": [0.18, 0.15], "max": [0.24, 0.18] } })" ) );
    const RunResult result = run( dir, scene, dir / "out" );
    ASSERT_EQ( result.code, pfsph::io::exit_done ) << result.messages;
    std::istringstream csv( read_text( dir / "out" / "bodies.csv" ) );
    std::string line;
    ASSERT_TRUE( std::getline( csv, line ) );
    EXPECT_EQ( line, "time,phase,centre_x,centre_y,velocity_x,velocity_y,angle,angular_velocity_z,"
                     "torque_z,force_x,force_y" );
    std::vector<std::vector<double>> rows;
    while ( std::getline( csv, line ) )
    {
        std::vector<double> row;
        std::istringstream cells( line );
        std::string cell;
        while ( std::getline( cells, cell, ',' ) )
            row.push_back( std::stod( cell ) );
        ASSERT_EQ( row.size(), 11u ) << line;
        rows.push_back( row );
    }
    ASSERT_EQ( rows.size(), 5u ); // 0, 2.5, 5, 7.5, 10 ms
    for ( const auto& row : rows )
    {
        EXPECT_EQ( row[1], 2.0 ); // the box's phase index
        EXPECT_NEAR( row[3], 0.165 - 0.5 * 9.81 * row[0] * row[0], 1e-3 ) << "t = " << row[0];
        EXPECT_NEAR( row[2], 0.21, 1e-9 );
    }
    std::size_t frames = 0;
    for ( const std::string& name : listing( dir / "out" ) )
        frames += name.rfind( "solids_", 0 ) == 0;
    EXPECT_EQ( frames, 5u );
}

//! The tiny tank with a second fluid phase `name` (rest density `density`) beside water; only
//! the water block (x in [0, 0.1], y in [0, 0.15]): the test adds the second fluid's block.
json tiny_two_fluid_scene( const std::string& name, double density )
{
    json scene = tiny_scene();
    scene["phases"] =
        json::array( { { { "name", "water" }, { "kind", "fluid" }, { "rest_density", 1000.0 } },
                       { { "name", name }, { "kind", "fluid" }, { "rest_density", density } },
                       { { "name", "wall" }, { "kind", "solid" } } } );
    scene["fluid_blocks"] = json::parse(
        R"([ { "phase": "water", "box": { "min": [0.0, 0.0], "max": [0.1, 0.15] } } ])" );
    return scene;
}

// Two fluid phases side by side: the CSV gets a contact_water_oil column, the length of their
// shared vertical face (0.15 m in the scene, about that while it settles), never NaN.
TEST( Runner, TwoFluidsGetAContactLengthColumn )
{
    json scene = tiny_two_fluid_scene( "oil", 800.0 );
    scene["fluid_blocks"].push_back(
        json::parse( R"({ "phase": "oil", "box": { "min": [0.1, 0.0], "max": [0.2, 0.15] } })" ) );
    const QuietRun ran = run_quietly( "contact", scene, 0.004 );
    const std::string& header = ran.header;
    const auto& rows = ran.rows;
    ASSERT_FALSE( rows.empty() );
    EXPECT_NE( header.find( ",contact_water_oil" ), std::string::npos ) << header;
    EXPECT_EQ( header.substr( header.rfind( ',' ) + 1 ), "contact_water_oil" ) << header;
    for ( const auto& row : rows )
    {
        EXPECT_GT( row.back(), 0.12 ) << "contact length at t = " << row[0];
        EXPECT_LT( row.back(), 0.18 ) << "contact length at t = " << row[0];
    }
}

// `output.interaction_energy` in a scene with interaction forces (scenes/sessile_drop_2d.json:
// cohesion and adhesion from targets) adds an interaction_energy column, last: their potential
// energy, finite and negative (the cohesive binding of a drop on a wetted plate) at every output;
// without the key there is no such column (the tiny tank's exact header is checked above).
TEST( Runner, InteractionForcesGetAnEnergyColumn )
{
    json scene = json::parse( read_text( PFSPH_SOURCE_DIR "/scenes/sessile_drop_2d.json" ) );
    scene["output"]["png"] = false;
    scene["output"]["vtk"] = false;
    scene["output"]["interval"] = 0.0005;
    scene["output"]["interaction_energy"] = true;
    const QuietRun ran = run_quietly( "interaction_energy", scene, 0.002 );
    ASSERT_FALSE( ran.rows.empty() );
    EXPECT_EQ( ran.header.substr( ran.header.rfind( ',' ) + 1 ), "interaction_energy" )
        << ran.header;
    for ( const auto& row : ran.rows )
    {
        EXPECT_TRUE( std::isfinite( row.back() ) ) << "t = " << row[0];
        EXPECT_LT( row.back(), 0.0 ) << "t = " << row[0];
    }
}

// ---- tracked bodies: bubble shape metrics --------------------------------------------------

//! Lattice points (spacing dx, cell centres) of the ellipsoid with semi-axes `axes` (dim of
//! them) round the origin, members; and, if `liquid`, the other points of a box reaching 4 dx
//! beyond it, non-members.
struct ShapeCase
{
    std::vector<double> x;
    std::vector<char> member;
    std::size_t members = 0;
};

ShapeCase lattice_shape( int dim, const std::vector<std::vector<double>>& centres,
                         const std::vector<double>& axes, double dx, bool liquid )
{
    ShapeCase c;
    double lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
    for ( const auto& o : centres )
        for ( int d = 0; d < dim; ++d )
        {
            lo[d] = std::min( lo[d], o[d] - axes[d] - 4 * dx );
            hi[d] = std::max( hi[d], o[d] + axes[d] + 4 * dx );
        }
    int cells[3] = { 1, 1, 1 };
    for ( int d = 0; d < dim; ++d )
        cells[d] = static_cast<int>( std::ceil( ( hi[d] - lo[d] ) / dx ) );
    for ( int k = 0; k < cells[2]; ++k )
        for ( int j = 0; j < cells[1]; ++j )
            for ( int i = 0; i < cells[0]; ++i )
            {
                const int g[3] = { i, j, k };
                double p[3] = { 0, 0, 0 };
                for ( int d = 0; d < dim; ++d )
                    p[d] = lo[d] + ( g[d] + 0.5 ) * dx;
                bool in = false;
                for ( const auto& o : centres )
                {
                    double q = 0;
                    for ( int d = 0; d < dim; ++d )
                        q += ( p[d] - o[d] ) * ( p[d] - o[d] ) / ( axes[d] * axes[d] );
                    in = in || q <= 1.0;
                }
                if ( !in && !liquid )
                    continue;
                for ( int d = 0; d < dim; ++d )
                    c.x.push_back( p[d] );
                c.member.push_back( in ? 1 : 0 );
                c.members += in ? 1 : 0;
            }
    return c;
}

//! Shape metrics of a lattice ellipse / ellipsoid, in liquid or in void, with the solver's
//! kernel (cubic spline, h = 2 dx) and V0 = 1 / (lattice kernel sum).
template <int Dim>
pfsph::io::ShapeMetrics lattice_metrics( const std::vector<std::vector<double>>& centres,
                                         const std::vector<double>& axes, bool liquid,
                                         double& lattice_content )
{
    const double dx = 0.01, h = 2 * dx;
    const auto w = pfsph::CubicSpline<Dim, double>::with_support( h );
    double sum = 0;
    for ( int k = Dim == 3 ? -3 : 0; k <= ( Dim == 3 ? 3 : 0 ); ++k )
        for ( int j = -3; j <= 3; ++j )
            for ( int i = -3; i <= 3; ++i )
                sum += w.value( dx * std::sqrt( double( i * i + j * j + k * k ) ) );
    const double v0 = 1.0 / sum;
    const ShapeCase c = lattice_shape( Dim, centres, axes, dx, liquid );
    lattice_content = c.members * std::pow( dx, Dim );
    return pfsph::io::shape_metrics( Dim, c.member.size(), c.x.data(), c.member.data(), dx, h, v0,
                                     [&]( double r ) { return w.value( r ); } );
}

// Known shapes on the particle lattice (dx = 1 cm), in liquid (the colour field is
// Shepard-normalised) and alone in void (a bubble in air). Expected roundness: circle and
// sphere 1; ellipse with axes 2:1, Ramanujan's perimeter: 2 pi sqrt(2) / (pi (9 - sqrt(35))) =
// 0.9172; prolate spheroid 2:1:1, S = 2 pi b^2 (1 + a / (b e) asin e), e = sqrt(3) / 2:
// sphericity 0.9288; two separate equal circles 1/sqrt(2). Measured: every lattice shape comes
// out 1.9-2.5% below its smooth value (disc 0.9766, ellipse 0.8998, two discs 0.6909, ball
// 0.9762, spheroid 0.9056, in liquid and in void alike): the contour follows the staircase of
// the lattice particles. Gates: within 0.035 of the smooth value, ellipse and spheroid at least
// 0.05 below the round shape of their dimension (the measure tells them apart), contour content
// within 6% of the particles' count dx^dim. The contouring alone, on smooth fields, is tested
// in ContourOfSmoothFields to 0.3%.
TEST( Runner, ShapeMetricsOfKnownShapes )
{
    struct Case
    {
        const char* what;
        int dim;
        std::vector<std::vector<double>> centres;
        std::vector<double> axes;
        double roundness, tolerance;
        int clusters;
    };
    const double pi = 3.14159265358979323846;
    const double ellipse = 2 * pi * std::sqrt( 2.0 ) / ( pi * ( 9 - std::sqrt( 35.0 ) ) );
    const double e = std::sqrt( 3.0 ) / 2;
    const double spheroid_area = 2 * pi * ( 1 + 2 / e * std::asin( e ) );
    const double spheroid =
        std::cbrt( pi ) * std::pow( 6 * 4.0 / 3 * pi * 2, 2.0 / 3 ) / spheroid_area;
    const std::vector<Case> cases = {
        { "disc R = 12 dx", 2, { { 0, 0 } }, { 0.12, 0.12 }, 1.0, 0.035, 1 },
        { "ellipse 16 x 8 dx", 2, { { 0, 0 } }, { 0.16, 0.08 }, ellipse, 0.035, 1 },
        { "two discs R = 10 dx, 4 dx apart",
          2,
          { { 0, 0 }, { 0.24, 0 } },
          { 0.1, 0.1 },
          1 / std::sqrt( 2.0 ),
          0.035,
          2 },
        { "ball R = 7 dx", 3, { { 0, 0, 0 } }, { 0.07, 0.07, 0.07 }, 1.0, 0.035, 1 },
        { "prolate spheroid 10 x 5 x 5 dx",
          3,
          { { 0, 0, 0 } },
          { 0.05, 0.05, 0.1 },
          spheroid,
          0.035,
          1 },
    };
    std::vector<double> found;
    for ( const Case& c : cases )
        for ( bool liquid : { true, false } )
        {
            SCOPED_TRACE( std::string( c.what ) + ( liquid ? " in liquid" : " in void" ) );
            double content = 0;
            const pfsph::io::ShapeMetrics m =
                c.dim == 2 ? lattice_metrics<2>( c.centres, c.axes, liquid, content )
                           : lattice_metrics<3>( c.centres, c.axes, liquid, content );
            std::printf( "  %-34s %-9s roundness %.4f (expected %.4f), content / N dx^d %.4f, "
                         "clusters %d\n",
                         c.what, liquid ? "liquid" : "void", m.roundness, c.roundness,
                         m.content / content, m.clusters );
            EXPECT_NEAR( m.roundness, c.roundness, c.tolerance );
            EXPECT_NEAR( m.content / content, 1.0, 0.06 );
            EXPECT_EQ( m.clusters, c.clusters );
            found.push_back( m.roundness );
        }
    // order of `cases`, liquid and void each: disc, ellipse, two discs, ball, spheroid
    EXPECT_LT( found[2], found[0] - 0.05 );
    EXPECT_LT( found[8], found[6] - 0.05 );
}

// The contouring on smooth fields c = 1 - q / 2 (q the ellipsoidal radius; the level 1/2 lies
// exactly on the ellipse / ellipsoid), sampled at R / 20 (2D) and R / 12 (3D): circularity and
// sphericity within 0.003 of the analytic values, content within 0.5%.
TEST( Runner, ContourOfSmoothFields )
{
    const double pi = 3.14159265358979323846;
    for ( double aspect : { 1.0, 2.0 } )
    {
        SCOPED_TRACE( "aspect " + std::to_string( aspect ) );
        // 2D: semi-axes aspect x 1 on [-3, 3] x [-1.5, 1.5], cell 0.05
        const double cell2 = 0.05;
        const int nx = 121, ny = 61;
        std::vector<double> c2( std::size_t( nx ) * ny );
        for ( int j = 0; j < ny; ++j )
            for ( int i = 0; i < nx; ++i )
            {
                const double x = -3 + i * cell2, y = -1.5 + j * cell2;
                c2[std::size_t( j ) * nx + i] = 1 - 0.5 * std::hypot( x / aspect, y );
            }
        double area = 0, perimeter = 0;
        pfsph::io::impl::contour_2d( c2, nx, ny, cell2, area, perimeter );
        const double a = aspect, b = 1;
        const double p_exact = pi * ( 3 * ( a + b ) - std::sqrt( ( 3 * a + b ) * ( a + 3 * b ) ) );
        EXPECT_NEAR( area / ( pi * a * b ), 1.0, 0.005 );
        EXPECT_NEAR( 2 * std::sqrt( pi * area ) / perimeter,
                     2 * std::sqrt( pi * pi * a * b ) / p_exact, 0.003 );
        // 3D: prolate spheroid, semi-axes 1, 1, aspect on a box of half-widths 1.5, 1.5, 3
        const double cell3 = 1.0 / 12;
        const int n3[3] = { 37, 37, 73 };
        std::vector<double> c3( std::size_t( n3[0] ) * n3[1] * n3[2] );
        for ( int k = 0; k < n3[2]; ++k )
            for ( int j = 0; j < n3[1]; ++j )
                for ( int i = 0; i < n3[0]; ++i )
                {
                    const double x = -1.5 + i * cell3, y = -1.5 + j * cell3, z = -3 + k * cell3;
                    c3[( std::size_t( k ) * n3[1] + j ) * n3[0] + i] =
                        1 - 0.5 * std::sqrt( x * x + y * y + z * z / ( aspect * aspect ) );
                }
        double volume = 0, surface = 0;
        pfsph::io::impl::contour_3d( c3, n3[0], n3[1], n3[2], cell3, volume, surface );
        const double e = std::sqrt( 1 - 1 / ( aspect * aspect ) );
        const double s_exact =
            aspect == 1.0 ? 4 * pi : 2 * pi * ( 1 + aspect / e * std::asin( e ) );
        const double v_exact = 4.0 / 3 * pi * aspect;
        EXPECT_NEAR( volume / v_exact, 1.0, 0.005 );
        EXPECT_NEAR( std::cbrt( pi ) * std::pow( 6 * volume, 2.0 / 3 ) / surface,
                     std::cbrt( pi ) * std::pow( 6 * v_exact, 2.0 / 3 ) / s_exact, 0.003 );
        std::printf( "  aspect %.0f: 2D area %.5f / %.5f, perimeter %.5f / %.5f; 3D volume %.5f / "
                     "%.5f, surface %.5f / %.5f\n",
                     aspect, area, pi * a * b, perimeter, p_exact, volume, v_exact, surface,
                     s_exact );
    }
}

// A gas disc in the tiny tank, tracked: the CSV gets the track_gas_* columns, the body's count,
// a centre at the disc's centre at t = 0 and a circularity near 1 (it hardly moves in 4 ms).
TEST( Runner, TrackedBubbleGetsCentreRiseVelocityAndCircularityColumns )
{
    json scene = tiny_two_fluid_scene( "gas", 1000.0 );
    scene["fluid_blocks"].insert(
        scene["fluid_blocks"].begin(),
        json::parse(
            R"({ "phase": "gas", "sphere": { "center": [0.05, 0.07], "radius": 0.03 } })" ) );
    scene["diagnostics"] = json::parse( R"({ "track": [ "gas",
        { "name": "all", "phases": ["water", "gas"] } ] })" );
    const QuietRun ran = run_quietly( "track", scene, 0.004 );
    const std::string& header = ran.header;
    const auto& rows = ran.rows;
    ASSERT_FALSE( rows.empty() );
    const std::string expected =
        "contact_water_gas,track_gas_count,track_gas_volume,track_gas_com_x,track_gas_com_y,"
        "track_gas_rise_velocity,track_gas_contour_area,track_gas_circularity,track_gas_clusters,"
        "track_all_count,track_all_volume,track_all_com_x,track_all_com_y,track_all_rise_velocity,"
        "track_all_contour_area,track_all_circularity,track_all_clusters";
    ASSERT_GE( header.size(), expected.size() );
    EXPECT_EQ( header.substr( header.size() - expected.size() ), expected ) << header;
    const std::size_t gas = rows[0].size() - 16;
    for ( const auto& row : rows )
    {
        SCOPED_TRACE( "t = " + std::to_string( row[0] ) );
        EXPECT_GT( row[gas], 20.0 );                           // count: a disc of 3 dx radius
        EXPECT_NEAR( row[gas + 5] / row[gas + 1], 1.0, 0.15 ); // contour area / count V0
        EXPECT_GT( row[gas + 6], 0.9 );                        // circularity
        EXPECT_EQ( row[gas + 7], 1.0 );                        // one cluster
        EXPECT_EQ( row[gas + 8], 150.0 );                      // every particle in "all"
        EXPECT_EQ( row[gas + 15], 1.0 );
    }
    EXPECT_NEAR( rows[0][gas + 2], 0.05, 1e-9 ); // centre of the disc, symmetric lattice
    EXPECT_NEAR( rows[0][gas + 3], 0.07, 1e-9 );
    EXPECT_EQ( rows[0][gas + 4], 0.0 );      // at rest
    EXPECT_LT( rows.back()[gas + 12], 0.0 ); // the whole fluid falls: negative rise velocity
}

// ---- bubbles in air ------------------------------------------------------------------------

json collide_scene()
{
    return json::parse( read_text( PFSPH_SOURCE_DIR "/scenes/bubbles_collide_air_2d.json" ) );
}

// Bad bubbles_in_air blocks: the error names the file and the field.
TEST( Runner, BadBubblesInAirFailNamingTheField )
{
    const std::vector<BadCase> cases = {
        { "no interaction force", "bubbles_in_air",
          []( json& s ) { s["interaction"]["force"] = "none"; } },
        { "a phase in two bubbles", "bubbles_in_air.bubbles[1].surface_phase",
          []( json& s ) { s["bubbles_in_air"]["bubbles"][1]["surface_phase"] = "film_a"; } },
        { "a solid phase", "bubbles_in_air.bubbles[0].interior_phase",
          []( json& s ) {
              s["phases"].push_back( { { "name", "wall" }, { "kind", "solid" } } );
              s["bubbles_in_air"]["bubbles"][0]["interior_phase"] = "wall";
          } },
        { "unequal rest densities", "bubbles_in_air.bubbles[0].interior_phase",
          []( json& s ) { s["phases"][1]["rest_density"] = 100.0; } },
        { "a fraction above 1", "bubbles_in_air.bubbles[0].liquid_fraction",
          []( json& s ) { s["bubbles_in_air"]["bubbles"][0]["liquid_fraction"] = 1.5; } },
        { "a factor between bubbles above 1", "bubbles_in_air.between_bubbles",
          []( json& s ) { s["bubbles_in_air"]["between_bubbles"] = 1.5; } },
        { "a negative factor between bubbles", "bubbles_in_air.between_bubbles",
          []( json& s ) { s["bubbles_in_air"]["between_bubbles"] = -0.1; } },
        { "a missing coefficient", "bubbles_in_air.coefficients.gas",
          []( json& s ) { s["bubbles_in_air"]["coefficients"].erase( "gas" ); } },
        { "a coefficient Eq. 24 sets", "interaction.coefficients.film_a-gas_a",
          []( json& s ) {
              s["interaction"]["coefficients"] = { { "film_a-gas_a", 1.0 } };
          } },
        { "an emitter's film fraction above 1", "emitters[0].liquid_fraction",
          []( json& s ) {
              s["emitters"] = json::parse( R"([ { "phase": "gas_a", "position": [0.0, 0.0],
                  "direction": [0.0, 1.0], "speed": 0.2, "radius": 0.0002,
                  "liquid_fraction": 1.5 } ])" );
          } },
    };
    expect_rejected( "bad_air", collide_scene(), cases );
}

// The two colliding bubbles of scenes/bubbles_collide_air_2d.json, 4 ms: the film columns are
// written; each bubble's liquid volume a N_s V0 stays at its initial value (0.5 N_s(0) V0) to
// round-off while the surface count changes (the relabelling follows the motion), liquid + gas
// = N V0, and the summary reports the largest liquid volume error and no clamped update.
TEST( Runner, BubblesInAirKeepTheirLiquidVolume )
{
    const QuietRun ran = run_quietly( "air", collide_scene(), 0.004 );
    const fs::path& dir = ran.dir;
    const std::string& header = ran.header;
    const auto& rows = ran.rows;
    ASSERT_EQ( rows.size(), 5u );
    const std::string expected =
        "film_film_a_fraction,film_film_a_surface_count,film_film_a_liquid_volume,"
        "film_film_a_gas_volume,film_film_b_fraction,film_film_b_surface_count,"
        "film_film_b_liquid_volume,film_film_b_gas_volume";
    ASSERT_GE( header.size(), expected.size() );
    EXPECT_EQ( header.substr( header.size() - expected.size() ), expected ) << header;
    const std::size_t f = rows[0].size() - 8;
    // V0 from the phase columns: film_a_volume / film_a_count (the first phase)
    const double v0 = rows[0][9] / rows[0][8];
    double count_min = 1e9, count_max = 0;
    for ( int b = 0; b < 2; ++b )
    {
        const std::size_t c = f + 4 * b;
        const double liquid0 = rows[0][c + 2];
        EXPECT_NEAR( rows[0][c], 0.5, 1e-12 );
        EXPECT_NEAR( liquid0, 0.5 * rows[0][c + 1] * v0, 1e-12 * liquid0 );
        for ( const auto& row : rows )
        {
            SCOPED_TRACE( "bubble " + std::to_string( b ) + ", t = " + std::to_string( row[0] ) );
            EXPECT_NEAR( row[c + 2], liquid0, 1e-10 * liquid0 );
            EXPECT_NEAR( row[c], row[c + 2] / ( row[c + 1] * v0 ), 1e-12 );
            // N V0 of the bubble = film_X_volume + gas_X_volume (phase columns, 10 per phase in 2D)
            const double particles = row[8 + 10 * ( 2 * b ) + 1] + row[8 + 10 * ( 2 * b + 1 ) + 1];
            EXPECT_NEAR( row[c + 2] + row[c + 3], particles, 1e-10 * particles ); // CSV: 12 digits
            EXPECT_NEAR( row[8 + 10 * ( 2 * b )], row[c + 1], 0.0 ); // film count = N_s
            count_min = std::min( count_min, row[c + 1] );
            count_max = std::max( count_max, row[c + 1] );
        }
    }
    EXPECT_GT( count_max, count_min );
    const json summary = json::parse( read_text( dir / "out" / "summary.json" ) );
    EXPECT_LT( summary["bubbles_in_air"]["max_liquid_volume_error"].get<double>(), 1e-12 );
    EXPECT_EQ( summary["bubbles_in_air"]["clamped_updates"], 0 );
}

// Gas emitted into a bubble's interior phase while the film is relabelled every step (the
// relabelling works on the rows of the step, before the emitters add particles): the run
// finishes, the bubble's particle count grows by what the emitter added, its liquid volume
// stays.
//! The colliding bubbles with a nozzle blowing gas_a (4 points a layer, a layer every 0.5 ms
//! until 2 ms), run for 4 ms; `film_fraction` < 0: the emitter's key left out. The CSV's rows.
std::vector<std::vector<double>> run_bubbles_with_emitter( const std::string& name,
                                                           double film_fraction )
{
    json scene = collide_scene();
    scene["emitters"] = json::parse( R"([ { "phase": "gas_a", "position": [-0.0013, 0.0025],
        "direction": [0.0, -1.0], "speed": 0.2, "radius": 0.0002, "stop": 0.002 } ])" );
    if ( film_fraction >= 0.0 )
        scene["emitters"][0]["liquid_fraction"] = film_fraction;
    QuietRun ran = run_quietly( name, scene, 0.004 );
    const json summary = json::parse( read_text( ran.dir / "out" / "summary.json" ) );
    EXPECT_EQ( summary["bubbles_in_air"]["clamped_updates"], 0 );
    return std::move( ran.rows );
}

TEST( Runner, BubblesInAirWithAnEmitter )
{
    const auto rows = run_bubbles_with_emitter( "air_emitter", -1.0 );
    ASSERT_EQ( rows.size(), 5u );
    const std::size_t emitted = rows[0].size() - 2, film = emitted - 8;
    // 4 particles a layer, a layer every dx / U = 0.5 ms until 2 ms: 5 layers
    EXPECT_EQ( rows.back()[emitted], 20.0 );
    EXPECT_EQ( rows.back()[emitted + 1], 0.0 );
    const double v0 = rows[0][9] / rows[0][8];
    for ( const auto& row : rows )
    {
        SCOPED_TRACE( "t = " + std::to_string( row[0] ) );
        const double bubble_a = row[8] + row[18]; // film_a_count + gas_a_count
        EXPECT_NEAR( bubble_a, rows[0][8] + rows[0][18] + row[emitted] - rows[0][emitted], 0.0 );
        EXPECT_NEAR( row[film + 2], rows[0][film + 2], 1e-10 * rows[0][film + 2] );
        EXPECT_NEAR( row[film + 2] + row[film + 3], bubble_a * v0, 1e-10 * bubble_a * v0 );
    }
}

//! The 2D double bubble of scenes/bubbles_collide_air_2d.json at CI size: R = 8 dx (dx = 0.15 mm,
//! R = 1.2 mm as in the scene, 200 particles a bubble), gap 2 dx (centres at +-1.35 mm), c_ll for
//! sigma = 0.05 N at this dx (pfsph::coefficients_for_surface_tension(0.05, 1000, 1.5e-4, 2,
//! cosine, sqrt(8/3)) = 1.873594e7), c_lg = c_gg = 0.2 c_ll, dt_max = the pair-force bound
//! 3.97e-5 s; everything else (Oh, approach speed, film fraction) as in the scene.
json ci_double_bubble_scene()
{
    json scene = collide_scene();
    const double c_ll = 1.873594e7;
    scene["particle_spacing"] = 1.5e-4;
    scene["time"]["dt_max"] = 3.97e-5;
    scene["bubbles_in_air"]["coefficients"] = {
        { "liquid", c_ll }, { "liquid_gas", 0.2 * c_ll }, { "gas", 0.2 * c_ll } };
    scene["fluid_blocks"][0]["sphere"]["center"] = { -1.35e-3, 0.0 };
    scene["fluid_blocks"][1]["sphere"]["center"] = { 1.35e-3, 0.0 };
    scene["output"]["vtk"] = false;
    scene["output"]["png"] = false;
    return scene;
}

// CI gate of the 2D double bubble (paper Fig. 10), ci_double_bubble_scene() for 12 ms (310
// steps, about 1 s): the two discs come into contact, form a shared wall of two film layers and
// stay two bubbles; liquid and gas volumes are kept; the shapes lie in bands round the values
// measured at commit time (docs/MULTIPHASE.md section 6) with the margins stated below.
// Measured: pair one cluster from 1 ms; wall (contact_film_a_film_b) 1.575 mm at 4 ms, 2.925 mm
// at 12 ms; circularity a / b 0.882 / 0.920, pair 0.980 at 12 ms; centre distance 1.649 mm;
// contour area / N V0 0.982-0.995; gas-gas contact 0 in every row; liquid volume error 0.
// The gate can fail; checked at commit time by spoiling ci_double_bubble_scene():
// - without the bubbles_in_air block (nothing relabelled: no film, the gases touch): wall 0,
//   gas-gas contact 2.4 mm, no film columns, no summary entry;
// - c_ll = c_lg = c_gg = 0 (no cohesion): pair still 2 clusters at 1 and 2 ms, wall 0.75 mm at
//   4 ms and 2.1 mm at 12 ms (1e-3 of each coefficient: the same);
// - c_lg = c_gg = c_ll (no film: one cohesion, c_ll, everywhere): circularity of each 0.827 at
//   12 ms, centres 1.264 mm apart;
// - c_ll = c_lg = c_gg = 0.2 c_ll (no film, the gas value everywhere) fails only by the pair
//   still apart at 1 ms: in 12 ms the shape barely tells the film from uniform cohesion.
TEST( Runner, BubblesInAirCollideIntoADoubleBubble )
{
    const QuietRun ran = run_quietly( "air_double", ci_double_bubble_scene(), 0.012 );
    const auto& rows = ran.rows;
    const fs::path& dir = ran.dir;
    ASSERT_EQ( rows.size(), 13u ); // every ms
    auto col = [&]( const std::string& name ) { return required_column( ran.header, name ); };
    const std::size_t wall = col( "contact_film_a_film_b" ), gas_gas = col( "contact_gas_a_gas_b" );
    const std::size_t pair_clusters = col( "track_pair_clusters" );
    const std::size_t pair_round = col( "track_pair_circularity" );
    ASSERT_FALSE( ::testing::Test::HasFailure() ) << ran.header;
    // (the volumes last: without a bubbles_in_air block the shape checks still run)

    // Contact. Apart at t = 0 (two clusters, no wall); one cluster from 1 ms on (measured), a
    // wall of more than 1 mm from 4 ms on (measured 1.575 mm at 4 ms), while each bubble stays
    // one cluster and the two gases never touch (the wall is two film layers: measured 0 in
    // every row).
    EXPECT_EQ( rows[0][pair_clusters], 2.0 );
    EXPECT_EQ( rows[0][wall], 0.0 );
    for ( const auto& row : rows )
    {
        SCOPED_TRACE( "t = " + std::to_string( row[0] ) );
        EXPECT_EQ( row[col( "track_a_clusters" )], 1.0 );
        EXPECT_EQ( row[col( "track_b_clusters" )], 1.0 );
        EXPECT_EQ( row[gas_gas], 0.0 );
        if ( row[0] > 0.001 - 1e-9 )
        {
            EXPECT_EQ( row[pair_clusters], 1.0 );
        }
        if ( row[0] > 0.004 - 1e-9 )
        {
            EXPECT_GT( row[wall], 1e-3 );
        }
    }

    // Shape at 12 ms, bands round the measured values: +-15% (wall), +-0.04 (circularity of
    // each), -0.03 (pair), +-0.2 mm (centre distance). For scale: the ideal double bubble of
    // these areas (Plateau's 120 degrees) has a wall of 1.93 R = 2.32 mm, pair circularity
    // 0.951, centres 2 x 0.749 R = 1.80 mm apart; the run's junctions are shallower.
    const auto& end = rows.back();
    EXPECT_GT( end[wall], 2.5e-3 );
    EXPECT_LT( end[wall], 3.35e-3 );
    for ( const std::string b : { "a", "b" } )
    {
        EXPECT_GT( end[col( "track_" + b + "_circularity" )], 0.84 ) << b;
        EXPECT_LT( end[col( "track_" + b + "_circularity" )], 0.96 ) << b;
    }
    EXPECT_GT( end[pair_round], 0.95 );
    EXPECT_LT( end[pair_round], 1.0 );
    const double distance = end[col( "track_b_com_x" )] - end[col( "track_a_com_x" )];
    EXPECT_GT( distance, 1.45e-3 );
    EXPECT_LT( distance, 1.85e-3 );

    // Volumes. Liquid a N_s V0 of each film and gas N V0 - a N_s V0 constant (12 digits in the
    // CSV; the model keeps both by construction while nothing clamps); the geometric content
    // of each bubble (contour area / N V0) within [0.967, 1.01] (measured 0.982-0.995: the
    // bubbles are compressed ~1.5% at contact; margin 1.5%).
    const json summary = json::parse( read_text( dir / "out" / "summary.json" ) );
    ASSERT_TRUE( summary.contains( "bubbles_in_air" ) );
    EXPECT_LT( summary["bubbles_in_air"]["max_liquid_volume_error"].get<double>(), 1e-12 );
    EXPECT_EQ( summary["bubbles_in_air"]["clamped_updates"], 0 );
    for ( const std::string b : { "a", "b" } )
    {
        const std::size_t liquid = col( "film_film_" + b + "_liquid_volume" );
        const std::size_t gas = col( "film_film_" + b + "_gas_volume" );
        const std::size_t count = col( "track_" + b + "_volume" );
        const std::size_t area = col( "track_" + b + "_contour_area" );
        for ( const auto& row : rows )
        {
            SCOPED_TRACE( "bubble " + b + ", t = " + std::to_string( row[0] ) );
            EXPECT_NEAR( row[liquid], rows[0][liquid], 1e-10 * rows[0][liquid] );
            EXPECT_NEAR( row[gas], rows[0][gas], 1e-10 * rows[0][gas] );
            EXPECT_GT( row[area] / row[count], 0.967 );
            EXPECT_LT( row[area] / row[count], 1.01 );
        }
    }
}

// bubbles_in_air.between_bubbles = 0.5 (the shared wall gets the tension of an outer film,
// bubbles_in_air.hpp) in ci_double_bubble_scene(), 24 ms (620 steps, about 2 s): the pair
// is the double bubble of Plateau's junctions in the window 12-24 ms, where it wobbles round
// its rest shape. Bands round the measured values (docs/MULTIPHASE.md section 6), the ideal
// double bubble (120 degrees) and the default (between_bubbles = 1, the paper's Eq. 24) over
// the same window for comparison (measured / band / ideal / default):
// - pair circularity 0.958-0.968 / [0.94, 0.975] / 0.951 / 0.980-0.995;
// - centre distance 1.641-1.750 mm / [1.55, 1.90] mm / 1.80 mm / 1.409-1.649 mm;
// - wall length 2.325-2.475 mm / [2.0, 2.75] mm / 2.32 mm / 2.925-3.525 mm;
// - circularity a, b 0.934-0.956 / [0.91, 0.98] / 0.952 / 0.842-0.920;
// so the default fails every one of these bands (checked at commit time with between_bubbles 1
// in this test: pair circularity above the band in 13 of 13 rows, centre distance below in 10,
// wall above in 13, circularity below in 24 of 26); the junction angle inside each bubble
// (examples/double_bubble_junction.py, not in this test) is 105-118 degrees over 12-24 ms here
// (106-128 over 12-30 ms), 85-112 with the default.
TEST( Runner, BubblesInAirWallWithFilmTensionGivesPlateauDoubleBubble )
{
    json scene = ci_double_bubble_scene();
    scene["bubbles_in_air"]["between_bubbles"] = 0.5;
    const QuietRun ran = run_quietly( "air_plateau", scene, 0.024 );
    const auto& rows = ran.rows;
    const std::string& header = ran.header;
    ASSERT_EQ( rows.size(), 25u );
    std::vector<std::size_t> c;
    for ( const char* name :
          { "track_pair_circularity", "track_a_com_x", "track_b_com_x", "contact_film_a_film_b",
            "track_a_circularity", "track_b_circularity", "contact_gas_a_gas_b", "track_a_clusters",
            "track_b_clusters", "track_pair_clusters" } )
    {
        const int k = column_of( header, name );
        ASSERT_GE( k, 0 ) << name;
        c.push_back( static_cast<std::size_t>( k ) );
    }
    for ( const auto& row : rows )
    {
        if ( row[0] < 0.012 - 1e-9 )
            continue;
        SCOPED_TRACE( "t = " + std::to_string( row[0] ) );
        EXPECT_GT( row[c[0]], 0.94 );
        EXPECT_LT( row[c[0]], 0.975 );
        EXPECT_GT( row[c[2]] - row[c[1]], 1.55e-3 );
        EXPECT_LT( row[c[2]] - row[c[1]], 1.90e-3 );
        EXPECT_GT( row[c[3]], 2.0e-3 );
        EXPECT_LT( row[c[3]], 2.75e-3 );
        for ( int b = 4; b <= 5; ++b )
        {
            EXPECT_GT( row[c[b]], 0.91 );
            EXPECT_LT( row[c[b]], 0.98 );
        }
        EXPECT_EQ( row[c[6]], 0.0 );
        for ( int b = 7; b <= 9; ++b )
            EXPECT_EQ( row[c[b]], 1.0 );
    }
}

// An emitter of bubble material (`liquid_fraction` 0.5): the nozzle of 4 points a layer has a
// rim of 2 (its ends), so every layer adds 0.5 x 2 V0 of film to the bubble's liquid volume;
// liquid + gas = N V0 throughout, and nothing is clamped.
TEST( Runner, BubbleEmitterCarriesTheFilmOfItsRim )
{
    const auto rows = run_bubbles_with_emitter( "air_emitter_film", 0.5 );
    ASSERT_EQ( rows.size(), 5u );
    const std::size_t emitted = rows[0].size() - 2, film = emitted - 8;
    EXPECT_EQ( rows.back()[emitted], 20.0 ); // 5 layers of 4
    const double v0 = rows[0][9] / rows[0][8];
    const double liquid0 = rows[0][film + 2] - 0.5 * 2 * ( rows[0][emitted] / 4 ) * v0;
    for ( const auto& row : rows )
    {
        SCOPED_TRACE( "t = " + std::to_string( row[0] ) );
        const double layers = row[emitted] / 4;
        EXPECT_NEAR( row[film + 2], liquid0 + 0.5 * 2 * layers * v0, 1e-10 * liquid0 );
        const double bubble_a = row[8] + row[18]; // film_a_count + gas_a_count
        EXPECT_NEAR( row[film + 2] + row[film + 3], bubble_a * v0, 1e-10 * bubble_a * v0 );
    }
    EXPECT_GT( rows.back()[film + 2], rows[0][film + 2] );
}

// One puff of scenes/bubble_jet_3d.json, CI-sized: a nozzle of radius 2.5 dx (21 points a layer,
// rim 12) blows bubble material for 1.2 ms (13 layers). The slug closes into one bubble: one
// cluster, no particle lost, the liquid kept to round-off, and round. Measured (1 thread, 1.7 s):
// sphericity 0.978 at 4 ms, 0.994 at 8 and 12 ms (a slug of aspect 2.6); the gate 0.9 at the end.
TEST( Runner, OnePuffOfBubbleMaterialClosesIntoOneRoundBubble )
{
    json scene = json::parse( read_text( PFSPH_SOURCE_DIR "/scenes/bubble_jet_3d.json" ) );
    json puff = scene["emitters"][0];
    puff["radius"] = 0.00025;
    puff["stop"] = 0.0012;
    scene["emitters"] = json::array( { puff } );
    scene["domain"]["max"][2] = 0.016;
    scene["output"] = { { "interval", 0.004 }, { "png", false }, { "vtk", false } };
    const QuietRun ran = run_quietly( "puff", scene, 0.012 );
    const auto& rows = ran.rows;
    const fs::path& dir = ran.dir;
    ASSERT_EQ( rows.size(), 4u );
    const auto column = [&]( const std::string& name ) {
        return required_column( ran.header, name );
    };
    const auto& end = rows.back();
    EXPECT_EQ( end[column( "emitted" )], 21.0 * 13 );
    EXPECT_EQ( end[column( "removed" )], 0.0 );
    EXPECT_EQ( end[column( "film_count" )] + end[column( "gas_count" )], 21.0 * 13 );
    EXPECT_EQ( end[column( "track_bubbles_clusters" )], 1.0 );
    std::printf( "[puff] sphericity" );
    for ( const auto& row : rows )
        std::printf( " %.3f (t %.3f)", row[column( "track_bubbles_sphericity" )], row[0] );
    std::printf( "\n" );
    EXPECT_GT( end[column( "track_bubbles_sphericity" )], 0.9 );
    const json summary = json::parse( read_text( dir / "out" / "summary.json" ) );
    EXPECT_LT( summary["bubbles_in_air"]["max_liquid_volume_error"].get<double>(), 1e-12 );
    EXPECT_EQ( summary["bubbles_in_air"]["clamped_updates"], 0 );
}

// ---- emitters --------------------------------------------------------------------------------

// A forced jet: speed U (1 + eps sin(2 pi f t)); the layers due by t are floor(s(t) / dx) + 1
// with s(t) = U (t + eps / (2 pi f) (1 - cos(2 pi f t))), every particle leaves with the speed at
// its emission time, and the layers keep their spacing dx along the jet as they are handed out.
TEST( Emitter, ModulatedSpeedPushesOutTheIntegratedLength )
{
    pfsph::EmitterGeometry g;
    g.position = { 0.0, 0.0 };
    g.direction = { 0.0, 1.0 };
    g.speed = 1.0;
    g.radius = 0.02; // 4 points at dx = 0.01
    g.stop = 0.05;
    g.modulation = 0.5;
    g.frequency = 40.0;
    const double dx = 0.01, w = 2 * M_PI * g.frequency;
    pfsph::Emitter nozzle( 2, dx, g );
    std::vector<double> x, v;
    long long total = 0;
    for ( int k = 0; k <= 600; ++k )
    {
        const double t = k * 1e-4;
        const double s = g.speed * ( t + g.modulation / w * ( 1 - std::cos( w * t ) ) );
        x.clear();
        v.clear();
        const std::size_t added = nozzle.emit( t, x, v );
        total += static_cast<long long>( added );
        const double te = std::min( t, g.stop );
        const long long due =
            static_cast<long long>( std::floor(
                g.speed * ( te + g.modulation / w * ( 1 - std::cos( w * te ) ) ) / dx + 1e-9 ) ) +
            1;
        ASSERT_EQ( total, 4 * due ) << "t = " << t;
        const double speed = g.speed * ( 1 + g.modulation * std::sin( w * te ) );
        for ( std::size_t i = 0; i < added; ++i )
        {
            EXPECT_NEAR( v[2 * i + 1], speed, 1e-12 );
            if ( t <= g.stop )
            {
                EXPECT_LE( x[2 * i + 1], s + 1e-12 ); // not ahead of the pushed-out length
            }
        }
    }
    EXPECT_EQ( total, 4 * nozzle.layers_due( 1.0 ) );
    // the first half-period pushes faster than U: 2 eps U / w more
    const double half = 0.5 / g.frequency;
    EXPECT_NEAR( nozzle.pushed( half ) - g.speed * half, 2 * g.modulation * g.speed / w, 1e-12 );
}

// The rim of a nozzle's cross-section (the points with a lattice neighbour outside it).
TEST( Emitter, RimOfTheCrossSection )
{
    const double dx = 1.0;
    auto nozzle = []( int dim, double radius ) {
        pfsph::EmitterGeometry g;
        g.position.assign( static_cast<std::size_t>( dim ), 0.0 );
        g.direction.assign( static_cast<std::size_t>( dim ), 0.0 );
        g.direction.back() = 1.0;
        g.speed = 1.0;
        g.radius = radius;
        return g;
    };
    const pfsph::Emitter line4( 2, dx, nozzle( 2, 2.0 ) ), line1( 2, dx, nozzle( 2, 0.4 ) );
    EXPECT_EQ( line4.per_layer(), 4u );
    EXPECT_EQ( line4.rim_per_layer(), 2u ); // the two ends
    EXPECT_EQ( line1.per_layer(), 1u );
    EXPECT_EQ( line1.rim_per_layer(), 1u );
    // radius 1.5: the whole 3 x 3 lattice (corners at 1.41), all but the centre on the rim
    const pfsph::Emitter disc3( 3, dx, nozzle( 3, 1.5 ) );
    EXPECT_EQ( disc3.per_layer(), 9u );
    EXPECT_EQ( disc3.rim_per_layer(), 8u );
    // radius 2: offsets +-0.5, +-1.5; 12 points within 2 (not the corners at 2.12); the 4
    // central ones have all 4 neighbours
    const pfsph::Emitter disc4( 3, dx, nozzle( 3, 2.0 ) );
    EXPECT_EQ( disc4.per_layer(), 12u );
    EXPECT_EQ( disc4.rim_per_layer(), 8u );
}

//! The tiny tank without gravity and without fluid blocks, a nozzle at (0.05, 0.1) shooting
//! along +x at 0.5 m/s, cross-section 2 cm (dx = 0.5 cm: 4 particles a layer), 0.1 s.
json jet_scene()
{
    json scene = tiny_scene();
    scene["particle_spacing"] = 0.005;
    scene["gravity"] = { 0.0, 0.0 };
    scene["time"] = { { "end", 0.1 }, { "dt_max", 1e-3 } };
    scene["fluid_blocks"] = json::array();
    scene["emitters"] = json::parse( R"([ { "phase": "water", "position": [0.05, 0.1],
        "direction": [2.0, 0.0], "speed": 0.5, "radius": 0.01, "stop": 0.08 } ])" );
    scene["output"] = { { "interval", 0.01 }, { "png", false }, { "vtk", false } };
    return scene;
}

// Emitted count = 4 particles x (floor(U min(t, stop) / dx) + 1) layers at every output time
// (within one layer, as asked; measured: exactly), every particle leaves with the nozzle's
// velocity (the jet meets nothing and has no gravity: mean velocity (0.5, 0) to round-off), the
// jet's rear stays at the nozzle while it emits.
TEST( Runner, EmitterAddsThePredictedLayersAtTheSetVelocity )
{
    const fs::path dir = scratch( "emitter" );
    RunnerOptions options;
    options.quiet = true;
    const RunResult result = run( dir, jet_scene(), dir / "out", options );
    ASSERT_EQ( result.code, pfsph::io::exit_done ) << result.messages;
    std::string header;
    const auto rows = csv_rows( dir / "out" / "diagnostics.csv", header );
    ASSERT_EQ( rows.size(), 11u );
    EXPECT_EQ( header.substr( header.size() - 20 ), ",emitted,not_emitted" ) << header;
    const double dx = 0.005, speed = 0.5;
    for ( const auto& row : rows )
    {
        const double t = row[0];
        SCOPED_TRACE( "t = " + std::to_string( t ) );
        const double predicted =
            4.0 * ( std::floor( speed * std::min( t, 0.08 ) / dx + 1e-9 ) + 1 );
        EXPECT_NEAR( row[8], predicted, 4.0 );        // water_count
        EXPECT_EQ( row[8], row[row.size() - 2] );     // emitted = count
        EXPECT_EQ( row.back(), 0.0 );                 // nothing left out
        EXPECT_NEAR( row[12], speed, 1e-9 );          // water_mean_vx
        EXPECT_NEAR( row[13], 0.0, 1e-9 );            // water_mean_vy
        EXPECT_NEAR( row[15], 0.1 - 1.5 * dx, 1e-9 ); // bbox_min_y: 4 points round y = 0.1
        EXPECT_NEAR( row[17], 0.1 + 1.5 * dx, 1e-9 );
        if ( t <= 0.08 )
        {
            EXPECT_LT( row[14], 0.05 + dx ); // bbox_min_x: the latest layer near the nozzle
        }
        EXPECT_NEAR( row[16], 0.05 + speed * t, 1e-6 ); // bbox_max_x: the first layer
    }
    EXPECT_EQ( rows.back()[8], 4.0 * 9 );
    const json summary = json::parse( read_text( dir / "out" / "summary.json" ) );
    EXPECT_EQ( summary["emitters"]["emitted"], 36 );
    EXPECT_EQ( summary["emitters"]["not_emitted"], 0 );
    EXPECT_EQ( summary["emitters"]["capacity"], 36 ); // the default: every layer due by the end
}

// A capacity of 10 particles: layers of 4 at t = 0, 0.01, 0.02, ... (dx / U = 0.01 s), so the
// third layer (t = 0.02 s) fits only in part; the runner adds what fits, says so once, counts
// the rest in not_emitted (36 - 10 by the end) and finishes normally.
TEST( Runner, EmitterReportsAFullCapacity )
{
    const fs::path dir = scratch( "emitter_full" );
    json scene = jet_scene();
    scene["fluid_capacity"] = 10;
    const RunResult result = run( dir, scene, dir / "out" );
    ASSERT_EQ( result.code, pfsph::io::exit_done ) << result.messages;
    EXPECT_NE( result.messages.find( "fluid capacity of 10 particles full at t = 0.02 s" ),
               std::string::npos )
        << result.messages;
    std::string header;
    const auto rows = csv_rows( dir / "out" / "diagnostics.csv", header );
    ASSERT_EQ( rows.size(), 11u );
    EXPECT_EQ( result.messages.find( "full at t" ), result.messages.rfind( "full at t" ) )
        << "said once";
    EXPECT_EQ( rows[1].back(), 0.0 ); // t = 0.01: 8 particles
    EXPECT_EQ( rows[2].back(), 2.0 ); // t = 0.02: 12 due, 10 fit
    EXPECT_EQ( rows.back()[8], 10.0 );
    EXPECT_EQ( rows.back()[rows.back().size() - 2], 10.0 );
    EXPECT_EQ( rows.back().back(), 26.0 );
    const json summary = json::parse( read_text( dir / "out" / "summary.json" ) );
    EXPECT_EQ( summary["status"], "ok" );
    EXPECT_EQ( summary["emitters"]["not_emitted"], 26 );
    EXPECT_NEAR( summary["emitters"]["capacity_full_at_s"].get<double>(), 0.02, 1e-9 );
}

TEST( Runner, BadEmittersFailNamingTheField )
{
    const std::vector<BadCase> cases = {
        { "nozzle outside the domain", "emitters[0].position[0]",
          []( json& s ) { s["emitters"][0]["position"][0] = 0.5; } },
        { "no direction", "emitters[0].direction",
          []( json& s ) {
              s["emitters"][0]["direction"] = { 0.0, 0.0 };
          } },
        { "stop before start", "emitters[0].stop",
          []( json& s ) { s["emitters"][0]["start"] = 0.09; } },
        { "zero speed", "emitters[0].speed", []( json& s ) { s["emitters"][0]["speed"] = 0.0; } },
        { "a solid phase", "emitters[0].phase",
          []( json& s ) { s["emitters"][0]["phase"] = "wall"; } },
        { "a modulation of 1", "emitters[0].modulation",
          []( json& s ) {
              s["emitters"][0]["modulation"] = 1.0;
              s["emitters"][0]["frequency"] = 10.0;
          } },
        { "a modulation without frequency", "emitters[0].frequency",
          []( json& s ) { s["emitters"][0]["modulation"] = 0.2; } },
        { "a frequency without modulation", "emitters[0].frequency",
          []( json& s ) { s["emitters"][0]["frequency"] = 10.0; } },
        { "a film fraction without bubbles in air", "emitters[0].liquid_fraction",
          []( json& s ) { s["emitters"][0]["liquid_fraction"] = 0.5; } },
        { "capacity below the fluid blocks", "fluid_capacity",
          []( json& s ) {
              s["fluid_blocks"] = json::parse(
                  R"([ { "phase": "water", "box": { "min": [0.0, 0.0], "max": [0.1, 0.1] } } ])" );
              s["fluid_capacity"] = 10;
          } },
    };
    expect_rejected( "bad_emitter", jet_scene(), cases );
}

// ---- a blow-up -----------------------------------------------------------------------------

TEST( Runner, BlowUpStopsWithCode2AndKeepsOnlyGoodFrames )
{
    const fs::path dir = scratch( "blowup" );
    json scene = tiny_scene();
    // A speed that not even dt_min can resolve (v dt_min > dx): the solver's blow-up test.
    // (Huge gravity no longer blows up: gravity bounds the time step, and a fluid resting on
    // its floor stays there at dt_min.)
    scene["fluid_blocks"][0]["velocity"] = { 2e6, 0.0 };
    const RunResult result = run( dir, scene, dir / "out" );
    EXPECT_EQ( result.code, pfsph::io::exit_blown_up ) << result.messages;
    EXPECT_NE( result.messages.find( "BLOWN UP" ), std::string::npos ) << result.messages;
    const fs::path output = dir / "out";
    EXPECT_EQ( listing( dir ), ( std::vector<std::string>{ "out", "scene.json" } ) );
    ASSERT_TRUE( fs::exists( output / "blowup.txt" ) );
    const std::string report = read_text( output / "blowup.txt" );
    EXPECT_NE( report.find( "max speed" ), std::string::npos ) << report;
    EXPECT_NE( report.find( "step:" ), std::string::npos ) << report;

    int frames = 0;
    for ( const auto& entry : fs::directory_iterator( output ) )
    {
        const std::string name = entry.path().filename().string();
        if ( name.rfind( "particles_", 0 ) != 0 )
            continue;
        ++frames;
        std::size_t points = 0;
        for ( double v : vtu_values( entry.path(), points ) )
            ASSERT_TRUE( std::isfinite( v ) ) << name;
    }
    EXPECT_GE( frames, 1 );
    const std::string csv = read_text( output / "diagnostics.csv" );
    EXPECT_EQ( csv.find( "nan" ), std::string::npos ) << csv;
    EXPECT_EQ( csv.find( "inf" ), std::string::npos ) << csv;
    const json summary = json::parse( read_text( output / "summary.json" ) );
    EXPECT_EQ( summary["status"], "blown_up" );
    EXPECT_EQ( summary["frames"], frames );
}

// ---- an interrupt --------------------------------------------------------------------------

TEST( Runner, InterruptLeavesTheOldOutputAsItWas )
{
    const fs::path dir = scratch( "interrupt" );
    const fs::path output = dir / "out";
    fs::create_directories( output );
    write_text( output / "summary.json", R"({ "generator": "pfsph_run", "old": true })" );
    volatile std::sig_atomic_t stop = 1;
    RunnerOptions options;
    options.interrupt = &stop;
    const RunResult result = run( dir, tiny_scene(), output, options );
    EXPECT_EQ( result.code, pfsph::io::exit_interrupted ) << result.messages;
    EXPECT_EQ( listing( output ), std::vector<std::string>{ "summary.json" } );
    EXPECT_NE( read_text( output / "summary.json" ).find( "\"old\"" ), std::string::npos );
    EXPECT_EQ( listing( dir ), ( std::vector<std::string>{ "out", "scene.json" } ) );
}

} // namespace
