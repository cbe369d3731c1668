//! Tests of the scene layer: validation of scene files (every error names the file and the
//! field) and particle generation (lattice counts), in 2D and 3D.

#include "pfsph/scene/generate.hpp"
#include "pfsph/scene/scene_loader.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace
{

using nlohmann::json;

const std::string source = "scenes/test_case.json";

//! The repository root: $PFSPH_SOURCE_DIR when set (a copy of the tree on another machine), else
//! given by the build system, else found from this file's path.
std::filesystem::path source_dir()
{
    if ( const char* env = std::getenv( "PFSPH_SOURCE_DIR" ); env != nullptr && *env != '\0' )
        return env;
#ifdef PFSPH_SOURCE_DIR
    return PFSPH_SOURCE_DIR;
#else
    return std::filesystem::path( __FILE__ ).parent_path().parent_path();
#endif
}

//! A valid scene: a 10 x 5 (x 4) cell box of water in a closed-bottom container, dx = 0.1.
json base_scene( int dim )
{
    json scene;
    scene["name"] = "test_case";
    scene["dim"] = dim;
    scene["domain"] = dim == 2 ? json{ { "min", { 0.0, 0.0 } }, { "max", { 2.0, 1.0 } } }
                               : json{ { "min", { 0.0, 0.0, 0.0 } }, { "max", { 2.0, 1.0, 1.0 } } };
    scene["particle_spacing"] = 0.1;
    scene["gravity"] = dim == 2 ? json{ 0.0, -9.81 } : json{ 0.0, 0.0, -9.81 };
    scene["time"] = { { "end", 1.0 } };
    scene["phases"] =
        json::array( { { { "name", "water" }, { "kind", "fluid" }, { "rest_density", 1000.0 } },
                       { { "name", "wall" }, { "kind", "solid" } } } );
    json box_max = dim == 2 ? json{ 1.0, 0.5 } : json{ 1.0, 0.5, 0.4 };
    json origin = dim == 2 ? json{ 0.0, 0.0 } : json{ 0.0, 0.0, 0.0 };
    scene["fluid_blocks"] = json::array(
        { { { "phase", "water" }, { "box", { { "min", origin }, { "max", box_max } } } } } );
    scene["solid_blocks"] = json::array(
        { { { "phase", "wall" },
            { "container",
              { { "min", origin }, { "max", scene["domain"]["max"] }, { "layers", 2 } } } } } );
    return scene;
}

//! Asserts that parsing `scene` fails with a message naming the file, `field` and `fragment`.
void expect_error( const json& scene, const std::string& field, const std::string& fragment )
{
    try
    {
        pfsph::parse_scene( scene, source );
        ADD_FAILURE() << "no SceneError for field " << field;
    }
    catch ( const pfsph::SceneError& error )
    {
        std::string message = error.what();
        EXPECT_NE( message.find( source ), std::string::npos ) << message;
        EXPECT_NE( message.find( "\"" + field + "\"" ), std::string::npos ) << message;
        EXPECT_NE( message.find( fragment ), std::string::npos ) << message;
    }
}

//! Writes `text` to a temporary file and returns its path.
std::string write_temp( const std::string& name, const std::string& text )
{
    std::filesystem::path path = std::filesystem::temp_directory_path() / name;
    std::ofstream( path ) << text;
    return path.string();
}

class SceneTest : public ::testing::TestWithParam<int>
{
  protected:
    int dim() const { return GetParam(); }
    json vec( double x ) const { return json( std::vector<double>( dim(), x ) ); }
};

INSTANTIATE_TEST_SUITE_P( Dims, SceneTest, ::testing::Values( 2, 3 ),
                          []( const auto& info ) { return std::to_string( info.param ) + "D"; } );

// ---- valid scenes --------------------------------------------------------------------------

TEST_P( SceneTest, BaseSceneParsesWithDefaults )
{
    pfsph::SceneSpec spec = pfsph::parse_scene( base_scene( dim() ), source );
    EXPECT_EQ( spec.dim, dim() );
    EXPECT_EQ( spec.source, source );
    EXPECT_EQ( spec.scalar, "double" );
    EXPECT_EQ( spec.kernel, "cubic_spline" );
    EXPECT_DOUBLE_EQ( spec.support_radius(), 0.2 );
    EXPECT_EQ( spec.solver.id, "pcisph" );
    EXPECT_EQ( spec.viscosity.id, "none" );
    EXPECT_EQ( spec.interaction.force, "none" );
    EXPECT_DOUBLE_EQ( spec.interaction.k, std::pow( 80.0 / 30.0, 1.0 / dim() ) );
    EXPECT_FALSE( spec.interaction.filter.enabled );
    EXPECT_FALSE( spec.time.dt.has_value() );
    EXPECT_EQ( spec.output.directory, "out/test_case" );
    EXPECT_DOUBLE_EQ( spec.output.interval, 0.01 );
    EXPECT_EQ( spec.output.png, dim() == 2 );
    ASSERT_EQ( spec.phases.size(), 2u );
    EXPECT_TRUE( spec.phases[0].is_fluid() );
    EXPECT_FALSE( spec.phases[1].is_fluid() );
    EXPECT_EQ( spec.phase_index( "wall" ), 1 );
    EXPECT_EQ( spec.fluid_blocks[0].velocity, std::vector<double>( dim(), 0.0 ) );
}

TEST_P( SceneTest, InteractionCoefficientsAreSymmetric )
{
    json scene = base_scene( dim() );
    scene["phases"].push_back(
        { { "name", "oil" }, { "kind", "fluid" }, { "rest_density", 800 } } );
    scene["interaction"] = { { "force", "cosine" },
                             { "k", 1.5 },
                             { "evaluation", "once_per_step" },
                             { "coefficients",
                               { { "water-water", 1.4e4 },
                                 { "water-wall", 6e3 },
                                 { "wall-water", 6e3 },
                                 { "oil-water", 1e3 } } },
                             { "filter", { { "eta", 0.3 }, { "s_min", 0.4 } } } };
    pfsph::SceneSpec spec = pfsph::parse_scene( scene, source );
    EXPECT_EQ( spec.interaction.force, "cosine" );
    EXPECT_EQ( spec.interaction.evaluation, "once_per_step" );
    EXPECT_DOUBLE_EQ( spec.interaction.k, 1.5 );
    EXPECT_TRUE( spec.interaction.filter.enabled );
    EXPECT_DOUBLE_EQ( spec.interaction.filter.eta, 0.3 );
    EXPECT_DOUBLE_EQ( spec.interaction.filter.s_min, 0.4 );
    const int n = 3;
    for ( int a = 0; a < n; ++a )
        for ( int b = 0; b < n; ++b )
            EXPECT_EQ( spec.coefficient( a, b ), spec.coefficient( b, a ) );
    EXPECT_DOUBLE_EQ( spec.coefficient( 0, 0 ), 1.4e4 );
    EXPECT_DOUBLE_EQ( spec.coefficient( 0, 1 ), 6e3 );
    EXPECT_DOUBLE_EQ( spec.coefficient( 2, 0 ), 1e3 );
    EXPECT_DOUBLE_EQ( spec.coefficient( 1, 1 ), 0.0 ); // missing pair
    EXPECT_DOUBLE_EQ( spec.coefficient( 2, 1 ), 0.0 );
}

TEST( SceneFiles, RepositoryScenesLoadAndGenerate )
{
    std::filesystem::path dir = source_dir() / "scenes";
    ASSERT_TRUE( std::filesystem::is_directory( dir ) ) << dir;
    int files = 0;
    for ( const auto& entry : std::filesystem::directory_iterator( dir ) )
    {
        if ( entry.path().extension() != ".json" )
            continue;
        ++files;
        SCOPED_TRACE( entry.path().string() );
        pfsph::SceneSpec spec = pfsph::load_scene( entry.path().string() );
        pfsph::ParticleSet set = pfsph::generate_particles( spec );
        // fluid from the blocks, or from emitters alone (scenes/bubble_jet_3d.json)
        EXPECT_TRUE( set.fluid_count() > 0u || !spec.emitters.empty() );
        EXPECT_EQ( spec.name, entry.path().stem().string() );
    }
    EXPECT_GE( files, 4 );
    // Martin & Moyce column a x 2a at dx = a/40, tank 200 x 120 cells, 3 layers, open top.
    pfsph::SceneSpec dam = pfsph::load_scene( ( dir / "dam_break_2d.json" ).string() );
    pfsph::ParticleSet set = pfsph::generate_particles( dam );
    EXPECT_EQ( set.fluid_count(), 40u * 80u );
    EXPECT_EQ( set.solid_count(), 206u * 123u - 200u * 120u );
}

// ---- validation errors ---------------------------------------------------------------------

TEST( SceneErrors, MalformedJsonNamesFileLineAndColumn )
{
    std::string path =
        write_temp( "pfsph_malformed.json", "{\n  \"name\": \"x\",\n  \"dim\": 2,,\n}\n" );
    try
    {
        pfsph::load_scene( path );
        ADD_FAILURE() << "no SceneError";
    }
    catch ( const pfsph::SceneError& error )
    {
        std::string message = error.what();
        EXPECT_NE( message.find( path ), std::string::npos ) << message;
        EXPECT_NE( message.find( "line 3" ), std::string::npos ) << message;
        EXPECT_NE( message.find( "column" ), std::string::npos ) << message;
    }
}

TEST( SceneErrors, UnreadableFile )
{
    std::string path = "/nonexistent/pfsph/scene.json";
    try
    {
        pfsph::load_scene( path );
        ADD_FAILURE() << "no SceneError";
    }
    catch ( const pfsph::SceneError& error )
    {
        EXPECT_NE( std::string( error.what() ).find( path ), std::string::npos ) << error.what();
    }
}

TEST( SceneErrors, DuplicateKeyIsRejected )
{
    std::string path =
        write_temp( "pfsph_duplicate.json", base_scene( 2 ).dump().insert( 1, "\"dim\": 3, " ) );
    try
    {
        pfsph::load_scene( path );
        ADD_FAILURE() << "no SceneError";
    }
    catch ( const pfsph::SceneError& error )
    {
        std::string message = error.what();
        EXPECT_NE( message.find( path ), std::string::npos ) << message;
        EXPECT_NE( message.find( "\"dim\": duplicate key" ), std::string::npos ) << message;
    }
}

TEST( SceneErrors, CommentsAreAllowedInFiles )
{
    std::string text = base_scene( 2 ).dump( 4 );
    text.insert( 1, "\n    // a comment\n" );
    EXPECT_NO_THROW( pfsph::load_scene( write_temp( "pfsph_comment.json", text ) ) );
}

TEST_P( SceneTest, NegativeSupportFactor )
{
    json scene = base_scene( dim() );
    scene["support_factor"] = -1;
    expect_error( scene, "support_factor", "expected a number > 1, got -1" );
    scene["support_factor"] = 1.0;
    expect_error( scene, "support_factor", "expected a number > 1" );
}

TEST_P( SceneTest, NoFluidParticles )
{
    json scene = base_scene( dim() );
    scene["fluid_blocks"] = json::array();
    expect_error( scene, "fluid_blocks", "no fluid particles" );
    scene = base_scene( dim() );
    scene["fluid_blocks"][0]["box"]["max"] = vec( 0.05 ); // smaller than one cell
    expect_error( scene, "fluid_blocks[0]", "no fluid particles" );
}

TEST_P( SceneTest, FluidUnderSolidLeavesNoParticles )
{
    json scene = base_scene( dim() );
    scene["solid_blocks"].push_back(
        { { "phase", "wall" }, { "box", { { "min", vec( 0.0 ) }, { "max", vec( 1.0 ) } } } } );
    pfsph::SceneSpec spec = pfsph::parse_scene( scene, source );
    try
    {
        pfsph::generate_particles( spec );
        ADD_FAILURE() << "no SceneError";
    }
    catch ( const pfsph::SceneError& error )
    {
        std::string message = error.what();
        EXPECT_NE( message.find( source ), std::string::npos ) << message;
        EXPECT_NE( message.find( "no fluid particles" ), std::string::npos ) << message;
    }
}

TEST_P( SceneTest, FluidOutsideDomain )
{
    json scene = base_scene( dim() );
    scene["fluid_blocks"][0]["box"]["max"][0] = 2.5;
    expect_error( scene, "fluid_blocks[0].box.max[0]", "inside the domain" );
    scene = base_scene( dim() );
    scene["fluid_blocks"][0]["box"]["min"][dim() - 1] = -0.1;
    expect_error( scene, "fluid_blocks[0].box.min[" + std::to_string( dim() - 1 ) + "]",
                  "inside the domain" );
    scene = base_scene( dim() );
    scene["fluid_blocks"][0] = { { "phase", "water" },
                                 { "sphere", { { "center", vec( 0.5 ) }, { "radius", 0.6 } } } };
    expect_error( scene, "fluid_blocks[0].sphere", "inside the domain" );
}

TEST_P( SceneTest, UnknownModelIds )
{
    json scene = base_scene( dim() );
    scene["kernel"] = "gaussian";
    expect_error( scene, "kernel", "expected one of \"cubic_spline\" | \"wendland_c2\"" );
    scene = base_scene( dim() );
    scene["solver"] = { { "id", "iisph" } };
    expect_error( scene, "solver.id", "\"pcisph\", got \"iisph\"" );
    scene = base_scene( dim() );
    scene["viscosity"] = { { "id", "artificial" } };
    expect_error( scene, "viscosity.id", "got \"artificial\"" );
    scene["viscosity"] = { { "id", "morris" },
                           { "nu", 1e-6 },
                           { "boundary_nu", 1e-6 },
                           { "wall_velocity", "mirror" } };
    expect_error( scene, "viscosity.wall_velocity", "\"rigid\" | \"extrapolated\"" );
    scene["viscosity"]["wall_velocity"] = "extrapolated";
    EXPECT_EQ( pfsph::parse_scene( scene, source ).viscosity.wall_velocity, "extrapolated" );
    scene["viscosity"].erase( "wall_velocity" );
    EXPECT_EQ( pfsph::parse_scene( scene, source ).viscosity.wall_velocity, "rigid" );
    scene = base_scene( dim() );
    scene["interaction"] = { { "force", "lennard_jones" } };
    expect_error( scene, "interaction.force", "\"cosine\"" );
    scene = base_scene( dim() );
    scene["scalar"] = "half";
    expect_error( scene, "scalar", "\"float\" | \"double\"" );
    scene = base_scene( dim() );
    scene["phases"][1]["kind"] = "gas";
    expect_error( scene, "phases[1].kind", "\"fluid\" | \"solid\"" );
}

TEST_P( SceneTest, UnknownKeys )
{
    json scene = base_scene( dim() );
    scene["gravitiy"] = vec( 0.0 );
    expect_error( scene, "gravitiy", "unknown key" );
    scene = base_scene( dim() );
    scene["time"]["ende"] = 2.0;
    expect_error( scene, "time.ende", "unknown key" );
    scene = base_scene( dim() );
    scene["solid_blocks"][0]["container"]["layer"] = 3;
    expect_error( scene, "solid_blocks[0].container.layer", "unknown key" );
    scene = base_scene( dim() );
    scene["interaction"] = { { "force", "cosine" }, { "filter", { { "etta", 0.2 } } } };
    expect_error( scene, "interaction.filter.etta", "unknown key" );
}

TEST_P( SceneTest, WrongArrayLength )
{
    json scene = base_scene( dim() );
    scene["gravity"] = json::array( { 0.0 } );
    expect_error( scene, "gravity",
                  "expected an array of " + std::to_string( dim() ) + " numbers" );
    scene = base_scene( dim() );
    scene["domain"]["min"] = vec( 0.0 );
    scene["domain"]["min"].push_back( 0.0 );
    expect_error( scene, "domain.min", "expected an array of" );
    scene = base_scene( dim() );
    scene["fluid_blocks"][0]["velocity"] = json::array( { 1.0, 2.0, 3.0, 4.0 } );
    expect_error( scene, "fluid_blocks[0].velocity", "expected an array of" );
}

TEST_P( SceneTest, NumbersMustBeNumbers )
{
    json scene = base_scene( dim() );
    scene["particle_spacing"] = "0.1";
    expect_error( scene, "particle_spacing", "expected a positive number, got \"0.1\"" );
    scene = base_scene( dim() );
    scene["gravity"][0] = "nan";
    expect_error( scene, "gravity[0]", "expected a number" );
    scene = base_scene( dim() );
    scene["time"]["end"] = std::numeric_limits<double>::infinity();
    expect_error( scene, "time.end", "non-finite" );
    scene = base_scene( dim() );
    scene["time"]["end"] = std::nan( "" );
    expect_error( scene, "time.end", "non-finite" );
    scene = base_scene( dim() );
    scene["particle_spacing"] = 0.0;
    expect_error( scene, "particle_spacing", "expected a positive number, got 0" );
}

TEST_P( SceneTest, CoefficientMatrixErrors )
{
    json scene = base_scene( dim() );
    scene["interaction"] = { { "force", "cosine" },
                             { "coefficients", { { "water-wall", 6e3 }, { "wall-water", 5e3 } } } };
    expect_error( scene, "interaction.coefficients.water-wall", "symmetric" );
    scene["interaction"]["coefficients"] = { { "water-wall", -1.0 } };
    expect_error( scene, "interaction.coefficients.water-wall", "expected a non-negative number" );
    scene["interaction"]["coefficients"] = { { "water-oil", 1.0 } };
    expect_error( scene, "interaction.coefficients.water-oil", "naming two phases" );
    scene["interaction"]["coefficients"] = { { "water", 1.0 } };
    expect_error( scene, "interaction.coefficients.water", "naming two phases" );
}

//! base_scene with a second fluid "oil" (rest density 800) among the phases.
json scene_with_oil( int dim )
{
    json scene = base_scene( dim );
    scene["phases"].push_back(
        { { "name", "oil" }, { "kind", "fluid" }, { "rest_density", 800.0 } } );
    return scene;
}

TEST_P( SceneTest, InteractionFromPhysicalTargets )
{
    const int d = dim();
    json scene = scene_with_oil( d );
    scene["kernel"] = "wendland_c2";
    scene["support_factor"] = 3.0;
    scene["interaction"] = { { "force", "akinci" },
                             { "k", 2.0 },
                             { "surface_tension", { { "water", 0.0728 }, { "oil", 0.03 } } },
                             { "interfacial_tension", { { "oil-water", 0.04 } } },
                             { "contact_angle", { { "water-wall", 60.0 } } },
                             { "coefficients", { { "oil-wall", 5.0 } } } };
    const pfsph::SceneSpec spec = pfsph::parse_scene( scene, source );
    const pfsph::SurfaceTensionModel model( d, pfsph::ForceShape::akinci, 0.1, 2.0, 3.0, false,
                                            pfsph::KernelShape::wendland_c2 );
    const int water = spec.phase_index( "water" ), oil = spec.phase_index( "oil" ),
              wall = spec.phase_index( "wall" );
    const double c_w = spec.coefficient( water, water ), c_o = spec.coefficient( oil, oil );
    EXPECT_DOUBLE_EQ( c_w, model.cohesion_for( 0.0728, 1000.0 ) );
    EXPECT_DOUBLE_EQ( c_o, model.cohesion_for( 0.03, 800.0 ) );
    // the designed coefficients give back the targets
    EXPECT_NEAR( model.surface_tension( c_w, 1000.0 ), 0.0728, 1e-12 );
    EXPECT_NEAR(
        model.interfacial_tension( c_w, 1000.0, c_o, 800.0, spec.coefficient( oil, water ) ), 0.04,
        1e-12 );
    // the angle through the setting's measured map (2D) or Eq. (21) (3D: none measured)
    EXPECT_NEAR( model.contact_angle_for( spec.coefficient( water, wall ) / c_w ), 60.0, 1e-9 );
    EXPECT_EQ( spec.interaction.contact_angle_source, d == 2 ? "measured" : "mean_field" );
    if ( d == 3 )
    {
        EXPECT_NEAR( pfsph::contact_angle_degrees( c_w, spec.coefficient( water, wall ) ), 60.0,
                     1e-9 );
    }
    EXPECT_DOUBLE_EQ( spec.coefficient( wall, water ), spec.coefficient( water, wall ) );
    EXPECT_DOUBLE_EQ( spec.coefficient( oil, wall ), 5.0 ); // given directly
    EXPECT_DOUBLE_EQ( spec.coefficient( wall, wall ), 0.0 );
    // the 2D soft setting has a table entry; 3D falls back to the default setting's ratio
    EXPECT_EQ( spec.interaction.lambda_source, d == 2 ? "measured" : "mean_field_ratio" );
    EXPECT_DOUBLE_EQ( spec.interaction.lambda_ratio, model.ratio() );
    // a coefficient scene has no design, nor has a contact angle alone (lambda cancels)
    EXPECT_TRUE( pfsph::parse_scene( base_scene( d ), source ).interaction.lambda_source.empty() );
    json angle_only = base_scene( d );
    angle_only["interaction"] = { { "force", "cosine" },
                                  { "coefficients", { { "water-water", 2.0 } } },
                                  { "contact_angle", { { "water-wall", 90.0 } } } };
    const pfsph::SceneSpec a = pfsph::parse_scene( angle_only, source );
    EXPECT_TRUE( a.interaction.lambda_source.empty() );
    EXPECT_DOUBLE_EQ( a.coefficient( 0, 1 ), 1.0 ); // c_aa (1 + cos 90) / 2
    EXPECT_EQ( a.interaction.contact_angle_source, "mean_field" );
    // the default k is the calibration table's, so the default setting is "measured"
    json plain = base_scene( d );
    plain["interaction"] = { { "force", "cosine" }, { "surface_tension", { { "water", 0.07 } } } };
    const pfsph::SceneSpec p = pfsph::parse_scene( plain, source );
    EXPECT_EQ( p.interaction.lambda_source, "measured" );
    EXPECT_TRUE( p.interaction.contact_angle_source.empty() );
}

TEST_P( SceneTest, PhysicalTargetErrors )
{
    const json good = scene_with_oil( dim() );
    const json water = { { "water", 0.07 } };
    struct Case
    {
        json interaction; // "force" defaults to "cosine"
        std::string field, fragment;
    };
    const std::vector<Case> cases = {
        { { { "force", "none" }, { "surface_tension", water } },
          "interaction.surface_tension",
          "need an interaction force" },
        { { { "surface_tension", { { "wall", 0.07 } } } },
          "interaction.surface_tension.wall",
          "expected the name of a fluid phase" },
        { { { "surface_tension", { { "air", 0.07 } } } },
          "interaction.surface_tension.air",
          "expected the name of a fluid phase" },
        { { { "surface_tension", { { "water", 0.0 } } } },
          "interaction.surface_tension.water",
          "positive" },
        { { { "surface_tension", water }, { "coefficients", { { "water-water", 1.0 } } } },
          "interaction.surface_tension.water",
          "\"interaction.coefficients.water-water\" already sets" },
        { { { "surface_tension", water }, { "contact_angle", { { "water-wall", 180.0 } } } },
          "interaction.contact_angle.water-wall",
          "(0, 180)" },
        { { { "surface_tension", water }, { "contact_angle", { { "wall-water", 90.0 } } } },
          "interaction.contact_angle.wall-water",
          "<fluid>-<solid>" },
        { { { "contact_angle", { { "oil-wall", 90.0 } } } },
          "interaction.contact_angle.oil-wall",
          "cohesion first" },
        { { { "surface_tension", water }, { "interfacial_tension", { { "oil-water", 0.05 } } } },
          "interaction.interfacial_tension.oil-water",
          "cohesion first" },
        { { { "surface_tension", { { "water", 0.07 }, { "oil", 0.03 } } },
            { "interfacial_tension", { { "oil-water", 0.2 } } } },
          "interaction.interfacial_tension.oil-water",
          "exceeds sigma_a + sigma_b" },
        { { { "surface_tension", water }, { "interfacial_tension", { { "water-wall", 0.05 } } } },
          "interaction.interfacial_tension.water-wall",
          "two different fluid phases" },
        { { { "surface_tension", water }, { "contact_angle", { { "water", 90.0 } } } },
          "interaction.contact_angle.water",
          "naming two phases" },
    };
    for ( const Case& c : cases )
    {
        json scene = good;
        scene["interaction"] = c.interaction;
        scene["interaction"]["force"] = c.interaction.value( "force", "cosine" );
        expect_error( scene, c.field, c.fragment );
    }
}

TEST_P( SceneTest, InteractionParameterRanges )
{
    json scene = base_scene( dim() );
    scene["interaction"] = { { "force", "akinci" }, { "k", 1.0 } };
    expect_error( scene, "interaction.k", "expected a number > 1, got 1" );
    scene["interaction"] = { { "force", "akinci" }, { "k", 0.5 } };
    expect_error( scene, "interaction.k", "expected a number > 1" );
    scene["interaction"] = { { "force", "cosine" }, { "filter", { { "eta", 1.5 } } } };
    expect_error( scene, "interaction.filter.eta", "expected a number in [0, 1], got 1.5" );
    scene["interaction"]["filter"] = { { "eta", -0.1 } };
    expect_error( scene, "interaction.filter.eta", "[0, 1]" );
    scene["interaction"]["filter"] = { { "s_min", 0.0 } };
    expect_error( scene, "interaction.filter.s_min", "(0, 1]" );
    scene["interaction"] = { { "k", 1.4 } };
    expect_error( scene, "interaction.force", "required field missing" );
}

TEST_P( SceneTest, PhaseErrors )
{
    json scene = base_scene( dim() );
    scene["fluid_blocks"][0]["phase"] = "oil";
    expect_error( scene, "fluid_blocks[0].phase",
                  "unknown phase \"oil\" (phases are: water, wall)" );
    scene = base_scene( dim() );
    scene["solid_blocks"][0]["phase"] = "glass";
    expect_error( scene, "solid_blocks[0].phase", "unknown phase \"glass\"" );
    scene = base_scene( dim() );
    scene["fluid_blocks"][0]["phase"] = "wall";
    expect_error( scene, "fluid_blocks[0].phase", "expected a fluid phase" );
    scene = base_scene( dim() );
    scene["phases"][1]["name"] = "water";
    expect_error( scene, "phases[1].name", "unique" );
    scene = base_scene( dim() );
    scene["phases"][0].erase( "rest_density" );
    expect_error( scene, "phases[0].rest_density", "required field missing" );
    scene = base_scene( dim() );
    scene["phases"][0]["name"] = "salt-water";
    expect_error( scene, "phases[0].name", "letters, digits and '_'" );
}

TEST_P( SceneTest, SolidMotion )
{
    json scene = base_scene( dim() );
    json velocity = vec( 0.0 );
    velocity[dim() - 1] = 1.5;
    scene["phases"][1]["motion"] = { { "id", "linear" },
                                     { "velocity", velocity },
                                     { "distance", 0.3 },
                                     { "ramp", 0.01 },
                                     { "start", 0.1 } };
    pfsph::SceneSpec spec = pfsph::parse_scene( scene, source );
    ASSERT_TRUE( spec.phases[1].motion.has_value() );
    EXPECT_EQ( spec.phases[1].motion->id, "linear" );
    EXPECT_EQ( spec.phases[1].motion->velocity[dim() - 1], 1.5 );
    EXPECT_EQ( spec.phases[1].motion->distance, 0.3 );
    EXPECT_EQ( spec.phases[1].motion->ramp, 0.01 );
    EXPECT_EQ( spec.phases[1].motion->start, 0.1 );
    EXPECT_FALSE( spec.phases[0].motion.has_value() );
    scene["phases"][1]["motion"].erase( "distance" );
    EXPECT_TRUE( std::isinf( pfsph::parse_scene( scene, source ).phases[1].motion->distance ) );
    scene["phases"][1]["motion"] = {
        { "id", "oscillation" }, { "amplitude", vec( 0.02 ) }, { "period", 0.5 } };
    spec = pfsph::parse_scene( scene, source );
    EXPECT_EQ( spec.phases[1].motion->id, "oscillation" );
    EXPECT_EQ( spec.phases[1].motion->period, 0.5 );
    EXPECT_EQ( spec.phases[1].motion->start, 0.0 );
    EXPECT_EQ( spec.phases[1].motion->ramp, 0.0 );
    scene["phases"][1]["motion"]["ramp"] = 2.0;
    EXPECT_EQ( pfsph::parse_scene( scene, source ).phases[1].motion->ramp, 2.0 );

    // rotations: the axis defaults to +z; a rotation without `angle` never stops
    scene["phases"][1]["motion"] = {
        { "id", "rotation" }, { "pivot", vec( 0.1 ) }, { "angular_velocity", -2.0 } };
    spec = pfsph::parse_scene( scene, source );
    EXPECT_EQ( spec.phases[1].motion->id, "rotation" );
    EXPECT_EQ( spec.phases[1].motion->pivot, std::vector<double>( dim(), 0.1 ) );
    EXPECT_EQ( spec.phases[1].motion->angular_velocity, -2.0 );
    EXPECT_EQ( spec.phases[1].motion->axis, ( std::vector<double>{ 0.0, 0.0, 1.0 } ) );
    EXPECT_TRUE( std::isinf( spec.phases[1].motion->angle ) );
    scene["phases"][1]["motion"] = { { "id", "rocking" }, { "pivot", vec( 0.0 ) },
                                     { "angle", 0.1 },    { "period", 1.5 },
                                     { "ramp", 3.0 },     { "axis", json{ 0.0, 0.0, -1.0 } } };
    spec = pfsph::parse_scene( scene, source );
    EXPECT_EQ( spec.phases[1].motion->angle, 0.1 );
    EXPECT_EQ( spec.phases[1].motion->period, 1.5 );
    EXPECT_EQ( spec.phases[1].motion->axis[2], -1.0 );
    scene["phases"][1]["motion"]["axis"] = json{ 1.0, 0.0, 0.0 };
    if ( dim() == 2 )
        expect_error( scene, "phases[1].motion.axis", "[0, 0, -1] in 2D" );
    else
        EXPECT_EQ( pfsph::parse_scene( scene, source ).phases[1].motion->axis[0], 1.0 );
    scene["phases"][1]["motion"]["axis"] = json{ 0.0, 0.0, 0.0 };
    expect_error( scene, "phases[1].motion.axis", "expected" );
    scene["phases"][1]["motion"]["axis"] = json{ 0.0, 0.0, 1.0 };
    scene["phases"][1]["motion"].erase( "pivot" );
    expect_error( scene, "phases[1].motion.pivot", "required field missing" );
    scene["phases"][1]["motion"]["pivot"] = vec( 0.0 );
    scene["phases"][1]["motion"]["angular_velocity"] = 1.0;
    expect_error( scene, "phases[1].motion.angular_velocity", "unknown" );

    // errors name the field
    scene["phases"][1]["motion"] = {
        { "id", "oscillation" }, { "amplitude", vec( 0.02 ) }, { "period", 0.5 } };
    scene["phases"][1]["motion"]["period"] = 0.0;
    expect_error( scene, "phases[1].motion.period", "positive number" );
    scene["phases"][1]["motion"] = { { "id", "spin" } };
    expect_error( scene, "phases[1].motion.id",
                  "\"linear\" | \"oscillation\" | \"rotation\" | \"rocking\"" );
    scene["phases"][1]["motion"] = { { "velocity", velocity } };
    expect_error( scene, "phases[1].motion.id", "required field missing" );
    scene["phases"][1]["motion"] = { { "id", "linear" }, { "velocity", json{ 1.0 } } };
    expect_error( scene, "phases[1].motion.velocity", "an array of " + std::to_string( dim() ) );
    scene["phases"][1]["motion"] = {
        { "id", "linear" }, { "velocity", velocity }, { "period", 1.0 } };
    expect_error( scene, "phases[1].motion.period", "unknown" );
    scene["phases"][1]["motion"] = {
        { "id", "linear" }, { "velocity", velocity }, { "ramp", -1.0 } };
    expect_error( scene, "phases[1].motion.ramp", "non-negative number" );
    scene = base_scene( dim() );
    scene["phases"][0]["motion"] = { { "id", "linear" }, { "velocity", velocity } };
    expect_error( scene, "phases[0].motion", "only a solid phase" );
}

TEST_P( SceneTest, FloatingBody )
{
    json scene = base_scene( dim() );
    scene["phases"][1]["floating"] = { { "density", 500.0 } };
    pfsph::SceneSpec spec = pfsph::parse_scene( scene, source );
    ASSERT_TRUE( spec.phases[1].floating.has_value() );
    EXPECT_EQ( spec.phases[1].floating->density, 500.0 );
    EXPECT_EQ( spec.phases[1].floating->velocity, std::vector<double>( dim(), 0.0 ) );
    EXPECT_EQ( spec.phases[1].floating->angular_velocity, std::vector<double>( 3, 0.0 ) );
    EXPECT_EQ( spec.phases[1].floating->friction, 0.0 );
    EXPECT_FALSE( spec.phases[0].floating.has_value() );
    scene["phases"][1]["floating"]["friction"] = 0.4;
    EXPECT_EQ( pfsph::parse_scene( scene, source ).phases[1].floating->friction, 0.4 );
    scene["phases"][1]["floating"]["velocity"] = vec( 0.5 );
    scene["phases"][1]["floating"]["angular_velocity"] = json{ 0.0, 0.0, 2.0 };
    spec = pfsph::parse_scene( scene, source );
    EXPECT_EQ( spec.phases[1].floating->velocity, std::vector<double>( dim(), 0.5 ) );
    EXPECT_EQ( spec.phases[1].floating->angular_velocity[2], 2.0 );
    scene["phases"][1]["floating"]["angular_velocity"] = json{ 1.0, 0.0, 2.0 };
    if ( dim() == 2 )
        expect_error( scene, "phases[1].floating.angular_velocity", "[0, 0, w] in 2D" );
    else
        EXPECT_EQ( pfsph::parse_scene( scene, source ).phases[1].floating->angular_velocity[0],
                   1.0 );

    // errors name the field
    scene["phases"][1]["floating"] = { { "density", 0.0 } };
    expect_error( scene, "phases[1].floating.density", "positive number" );
    scene["phases"][1]["floating"] = json::object();
    expect_error( scene, "phases[1].floating.density", "required field missing" );
    scene["phases"][1]["floating"] = { { "density", 500.0 }, { "friction", -0.1 } };
    expect_error( scene, "phases[1].floating.friction", "non-negative number" );
    scene["phases"][1]["floating"] = { { "density", 500.0 }, { "mass", 1.0 } };
    expect_error( scene, "phases[1].floating.mass", "unknown" );
    scene["phases"][1]["floating"] = { { "density", 500.0 } };
    scene["phases"][1]["motion"] = { { "id", "linear" }, { "velocity", vec( 1.0 ) } };
    expect_error( scene, "phases[1].floating", "not both" );
    scene = base_scene( dim() );
    scene["phases"][0]["floating"] = { { "density", 500.0 } };
    expect_error( scene, "phases[0].floating", "only a solid phase can float" );
}

TEST_P( SceneTest, GeometryAndTimeErrors )
{
    json scene = base_scene( dim() );
    scene["domain"]["max"][1] = 0.0;
    expect_error( scene, "domain.max[1]", "expected a number > min[1] = 0" );
    scene = base_scene( dim() );
    scene["solid_blocks"][0]["container"]["max"][0] = 2.05;
    expect_error( scene, "solid_blocks[0].container.max[0]", "whole multiple of particle_spacing" );
    scene = base_scene( dim() );
    scene["solid_blocks"][0]["box"] = { { "min", vec( 0.0 ) }, { "max", vec( 1.0 ) } };
    expect_error( scene, "solid_blocks[0]", "exactly one shape key" );
    scene = base_scene( dim() );
    scene["time"] = { { "end", 1.0 }, { "dt_max", 1e-4 }, { "dt_min", 1e-3 } };
    expect_error( scene, "time.dt_min", "<= time.dt_max" );
    scene = base_scene( dim() );
    scene["time"] = { { "end", 1.0 }, { "dt", 2.0 } };
    expect_error( scene, "time.dt", "<= time.end" );
    scene = base_scene( dim() );
    scene["time"] = { { "cfl", 0.5 } };
    expect_error( scene, "time.end", "required field missing" );
    scene = base_scene( dim() );
    EXPECT_EQ( pfsph::parse_scene( scene, source ).time.pair_force_safety, 0.4 );
    scene["time"] = { { "end", 1.0 }, { "pair_force_safety", 0.2 } };
    EXPECT_EQ( pfsph::parse_scene( scene, source ).time.pair_force_safety, 0.2 );
    scene["time"] = { { "end", 1.0 }, { "pair_force_safety", 0.0 } };
    expect_error( scene, "time.pair_force_safety", "(0, 1]" );
    scene["time"] = { { "end", 1.0 }, { "pair_force_safety", 1.5 } };
    expect_error( scene, "time.pair_force_safety", "(0, 1]" );
    scene = base_scene( dim() );
    scene["solver"] = { { "min_iterations", 10 }, { "max_iterations", 5 } };
    expect_error( scene, "solver.max_iterations", "an integer in [10," );
    scene = base_scene( dim() );
    scene["solver"] = { { "density_tolerance", 1.0 } };
    expect_error( scene, "solver.density_tolerance", "(0, 1)" );
    scene = base_scene( dim() );
    scene["dim"] = 4;
    expect_error( scene, "dim", "expected an integer in [2, 3]" );
    scene = base_scene( dim() );
    scene["output"] = { { "image_width", 8 } };
    expect_error( scene, "output.image_width", "[16, 16384]" );
}

TEST_P( SceneTest, SolverSolidVolume )
{
    json scene = base_scene( dim() );
    EXPECT_EQ( pfsph::parse_scene( scene, source ).solver.solid_volume, "rest" );
    scene["solver"] = { { "solid_volume", "akinci" } };
    EXPECT_EQ( pfsph::parse_scene( scene, source ).solver.solid_volume, "akinci" );
    scene["solver"] = { { "solid_volume", "mirror" } };
    expect_error( scene, "solver.solid_volume", "expected one of \"rest\" | \"akinci\"" );
}

TEST_P( SceneTest, SolverWallPressure )
{
    json scene = base_scene( dim() );
    const pfsph::SceneSpec plain = pfsph::parse_scene( scene, source );
    EXPECT_EQ( plain.solver.boundary_pressure, "akinci" );
    EXPECT_FALSE( plain.solver.local_gradient_normalisation );
    scene["solver"] = { { "boundary_pressure", "extrapolated" },
                        { "local_gradient_normalisation", true } };
    const pfsph::SceneSpec set = pfsph::parse_scene( scene, source );
    EXPECT_EQ( set.solver.boundary_pressure, "extrapolated" );
    EXPECT_TRUE( set.solver.local_gradient_normalisation );
    scene["solver"] = { { "boundary_pressure", "mirror" } };
    expect_error( scene, "solver.boundary_pressure",
                  "expected one of \"akinci\" | \"extrapolated\"" );
    scene["solver"] = { { "local_gradient_normalisation", 1 } };
    expect_error( scene, "solver.local_gradient_normalisation", "expected true or false" );
}

TEST_P( SceneTest, OutputInteractionEnergy )
{
    json scene = base_scene( dim() );
    EXPECT_FALSE( pfsph::parse_scene( scene, source ).output.interaction_energy );
    scene["output"] = { { "interaction_energy", true } };
    EXPECT_TRUE( pfsph::parse_scene( scene, source ).output.interaction_energy );
    scene["output"] = { { "interaction_energy", 1 } };
    expect_error( scene, "output.interaction_energy", "expected true or false" );
}

TEST_P( SceneTest, SolverGradientCache )
{
    json scene = base_scene( dim() );
    EXPECT_FALSE( pfsph::parse_scene( scene, source ).solver.cache_kernel_gradients.has_value() );
    scene["solver"] = { { "cache_kernel_gradients", false } };
    EXPECT_EQ( pfsph::parse_scene( scene, source ).solver.cache_kernel_gradients,
               std::optional<bool>( false ) );
    scene["solver"] = { { "cache_kernel_gradients", true } };
    EXPECT_EQ( pfsph::parse_scene( scene, source ).solver.cache_kernel_gradients,
               std::optional<bool>( true ) );
    scene["solver"] = { { "cache_kernel_gradients", "no" } };
    expect_error( scene, "solver.cache_kernel_gradients", "expected true or false" );
}

TEST_P( SceneTest, SolverParticleShifting )
{
    json scene = base_scene( dim() );
    const pfsph::SceneSpec plain = pfsph::parse_scene( scene, source );
    EXPECT_EQ( plain.solver.particle_shifting, 0.0 );
    EXPECT_FALSE( plain.solver.shifting_velocity_correction );
    scene["solver"] = { { "particle_shifting", 0.05 }, { "shifting_velocity_correction", true } };
    const pfsph::SceneSpec set = pfsph::parse_scene( scene, source );
    EXPECT_EQ( set.solver.particle_shifting, 0.05 );
    EXPECT_TRUE( set.solver.shifting_velocity_correction );
    scene["solver"] = { { "particle_shifting", -0.1 } };
    expect_error( scene, "solver.particle_shifting", "" );
    scene["solver"] = { { "particle_shifting", 2.0 } };
    expect_error( scene, "solver.particle_shifting", "" );
}

TEST_P( SceneTest, InteractionSurfaceAreaMinimisation )
{
    json scene = base_scene( dim() );
    EXPECT_EQ( pfsph::parse_scene( scene, source ).interaction.surface_area_minimisation, 0.0 );
    scene["interaction"] = { { "force", "akinci" }, { "surface_area_minimisation", 0.25 } };
    EXPECT_EQ( pfsph::parse_scene( scene, source ).interaction.surface_area_minimisation, 0.25 );
    scene["interaction"]["surface_area_minimisation"] = -1.0;
    expect_error( scene, "interaction.surface_area_minimisation", "a non-negative number" );
    scene["interaction"]["surface_area_minimisation"] = "akinci";
    expect_error( scene, "interaction.surface_area_minimisation", "got \"akinci\"" );
}

TEST_P( SceneTest, RemovedWarmStartIsAnError )
{
    json scene = base_scene( dim() );
    scene["solver"] = { { "id", "pcisph" }, { "warm_start", false } };
    expect_error( scene, "solver.warm_start", "unknown key" );
    expect_error( scene, "solver.warm_start", "removed" );
}

TEST_P( SceneTest, FilterNeedsAForce )
{
    json scene = base_scene( dim() );
    scene["interaction"] = { { "force", "none" }, { "filter", { { "eta", 0.2 } } } };
    expect_error( scene, "interaction.filter", "acts on the interaction force" );
    scene["interaction"]["filter"]["enabled"] = false;
    EXPECT_FALSE( pfsph::parse_scene( scene, source ).interaction.filter.enabled );
    scene["interaction"]["force"] = "akinci";
    scene["interaction"]["filter"]["enabled"] = true;
    EXPECT_TRUE( pfsph::parse_scene( scene, source ).interaction.filter.enabled );
}

TEST( SceneFiles, ReadSceneDocumentAllowsChangesBeforeValidation )
{
    const std::string path = write_temp( "pfsph_test_scene_document.json", base_scene( 2 ).dump() );
    json document = pfsph::read_scene_document( path );
    document["time"]["end"] = 0.25;
    pfsph::SceneSpec spec = pfsph::parse_scene( document, path );
    EXPECT_DOUBLE_EQ( spec.time.end, 0.25 );
    EXPECT_DOUBLE_EQ( spec.output.interval, 0.0025 ); // default end / 100 follows the new end
    EXPECT_EQ( spec.source, path );
}

// ---- particle generation -------------------------------------------------------------------

TEST_P( SceneTest, BoxGivesOneParticlePerCell )
{
    pfsph::SceneSpec spec = pfsph::parse_scene( base_scene( dim() ), source );
    pfsph::ParticleSet set = pfsph::generate_particles( spec );
    const std::size_t expected = dim() == 2 ? 10u * 5u : 10u * 5u * 4u;
    EXPECT_EQ( set.fluid_count(), expected );
    EXPECT_EQ( set.fluid_positions.size(), expected * dim() );
    EXPECT_EQ( set.fluid_velocities.size(), expected * dim() );
    EXPECT_EQ( set.phase_counts[0], expected );
    EXPECT_DOUBLE_EQ( set.particle_volume(), std::pow( 0.1, dim() ) );
    // Centres at min + (i + 0.5) dx: the lowest particle sits half a cell from the corner.
    for ( int d = 0; d < dim(); ++d )
        EXPECT_NEAR( set.fluid_positions[d], 0.05, 1e-12 );
    for ( std::size_t i = 0; i < set.fluid_count(); ++i )
        for ( int d = 0; d < dim(); ++d )
        {
            double cell = set.fluid_positions[i * dim() + d] / 0.1 - 0.5;
            EXPECT_NEAR( cell, std::round( cell ), 1e-9 );
        }
}

TEST_P( SceneTest, ContainerLayerCountsAreExact )
{
    // Interior 20 x 10 (x 10) cells, 2 layers.
    pfsph::SceneSpec spec = pfsph::parse_scene( base_scene( dim() ), source );
    const std::size_t L = 2;
    auto count = [&]( bool open_top ) {
        spec.solid_blocks[0].open_top = open_top;
        return pfsph::generate_particles( spec ).solid_count();
    };
    if ( dim() == 2 )
    {
        EXPECT_EQ( count( true ), ( 20 + 2 * L ) * ( 10 + L ) - 20 * 10 );
        EXPECT_EQ( count( false ), ( 20 + 2 * L ) * ( 10 + 2 * L ) - 20 * 10 );
    }
    else
    {
        EXPECT_EQ( count( true ), ( 20 + 2 * L ) * ( 10 + 2 * L ) * ( 10 + L ) - 20 * 10 * 10 );
        EXPECT_EQ( count( false ),
                   ( 20 + 2 * L ) * ( 10 + 2 * L ) * ( 10 + 2 * L ) - 20 * 10 * 10 );
    }
    // Walls lie (l + 0.5) dx outside the planes: the outermost at -(L - 0.5) dx.
    pfsph::ParticleSet set = pfsph::generate_particles( spec );
    double lowest = 1e9;
    for ( std::size_t i = 0; i < set.solid_count(); ++i )
        lowest = std::min( lowest, set.solid_positions[i * dim()] );
    EXPECT_NEAR( lowest, -( L - 0.5 ) * 0.1, 1e-12 );
    EXPECT_EQ( set.phase_counts[1], set.solid_count() );
    for ( int phase : set.solid_phase )
        EXPECT_EQ( phase, 1 );
}

TEST_P( SceneTest, SphereCountMatchesVolume )
{
    json scene = base_scene( dim() );
    scene["domain"]["max"] = vec( 1.0 );
    scene["particle_spacing"] = 0.01;
    scene["solid_blocks"] = json::array();
    const double r = 0.3;
    scene["fluid_blocks"][0] = { { "phase", "water" },
                                 { "sphere", { { "center", vec( 0.5 ) }, { "radius", r } } },
                                 { "velocity", vec( 2.0 ) } };
    pfsph::ParticleSet set = pfsph::generate_particles( pfsph::parse_scene( scene, source ) );
    const double pi = std::acos( -1.0 );
    double expected = dim() == 2 ? pi * r * r / 1e-4 : 4.0 / 3.0 * pi * r * r * r / 1e-6;
    EXPECT_NEAR( set.fluid_count() / expected, 1.0, 0.02 );
    for ( std::size_t i = 0; i < set.fluid_count(); ++i )
    {
        double r2 = 0.0;
        for ( int d = 0; d < dim(); ++d )
            r2 += std::pow( set.fluid_positions[i * dim() + d] - 0.5, 2 );
        EXPECT_LE( r2, r * r * ( 1 + 1e-9 ) );
    }
    for ( double v : set.fluid_velocities )
        EXPECT_EQ( v, 2.0 );
}

TEST_P( SceneTest, OverlappingBlocksAreDeduplicated )
{
    json scene = base_scene( dim() );
    json second = scene["fluid_blocks"][0];
    second["box"]["min"][0] = 0.5; // overlaps the first box over half its cells
    second["box"]["max"][0] = 1.5;
    second["velocity"] = vec( 1.0 );
    scene["fluid_blocks"].push_back( second );
    pfsph::ParticleSet set = pfsph::generate_particles( pfsph::parse_scene( scene, source ) );
    const std::size_t layer = dim() == 2 ? 5u : 5u * 4u; // cells per x column
    EXPECT_EQ( set.fluid_count(), 15u * layer );
    std::set<std::vector<long>> unique;
    std::size_t moving = 0;
    for ( std::size_t i = 0; i < set.fluid_count(); ++i )
    {
        std::vector<long> key;
        for ( int d = 0; d < dim(); ++d )
            key.push_back( std::lround( set.fluid_positions[i * dim() + d] / 0.1 - 0.5 ) );
        unique.insert( key );
        moving += set.fluid_velocities[i * dim()] == 1.0;
    }
    EXPECT_EQ( unique.size(), set.fluid_count() );
    EXPECT_EQ( moving, 5u * layer ); // the first block keeps the overlap
}

TEST_P( SceneTest, SolidBoxRemovesCoveredFluid )
{
    json scene = base_scene( dim() );
    json lo = vec( 0.0 );
    json hi = vec( 1.0 );
    hi[0] = 0.2; // covers the first two cell columns of the fluid box
    scene["solid_blocks"].push_back(
        { { "phase", "wall" }, { "box", { { "min", lo }, { "max", hi } } } } );
    pfsph::ParticleSet set = pfsph::generate_particles( pfsph::parse_scene( scene, source ) );
    const std::size_t layer = dim() == 2 ? 5u : 5u * 4u;
    EXPECT_EQ( set.fluid_count(), 8u * layer );
    EXPECT_EQ( set.fluid_removed, 2u * layer );
}

TEST_P( SceneTest, SphereShellCountMatchesShellVolume )
{
    json scene = base_scene( dim() );
    scene["particle_spacing"] = 0.01;
    const double r = 0.2;
    const int layers = 2;
    scene["solid_blocks"] = json::array(
        { { { "phase", "wall" },
            { "sphere_shell",
              { { "center", vec( 0.5 ) }, { "radius", r }, { "layers", layers } } } } } );
    pfsph::ParticleSet set = pfsph::generate_particles( pfsph::parse_scene( scene, source ) );
    const double pi = std::acos( -1.0 );
    const double R = r + layers * 0.01;
    double expected = dim() == 2 ? pi * ( R * R - r * r ) / 1e-4
                                 : 4.0 / 3.0 * pi * ( R * R * R - r * r * r ) / 1e-6;
    EXPECT_NEAR( set.solid_count() / expected, 1.0, 0.05 );
    for ( std::size_t i = 0; i < set.solid_count(); ++i )
    {
        double r2 = 0.0;
        for ( int d = 0; d < dim(); ++d )
            r2 += std::pow( set.solid_positions[i * dim() + d] - 0.5, 2 );
        EXPECT_GE( std::sqrt( r2 ), r - 1e-12 );
        EXPECT_LT( std::sqrt( r2 ), R );
    }
}

} // namespace
