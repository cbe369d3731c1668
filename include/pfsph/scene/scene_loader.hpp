#pragma once

//! \file scene_loader.hpp
//! Reads and validates scene files (JSON, SI units, string ids for every model).
//!
//! `load_scene( path )` reads a file, `parse_scene( json, source_name )` an already parsed
//! document. Both check everything and throw `pfsph::SceneError` naming the file, the field
//! and what was expected; a scene they return can be generated and run without further checks.
//! Unknown keys and duplicate keys are errors; `//` and `/* */` comments are allowed in files.
//! The schema is documented field by field in scene_spec.hpp; scenes/*.json are examples.

#include "pfsph/models/calibration.hpp"
#include "pfsph/scene/generate.hpp"
#include "pfsph/scene/json_fields.hpp"
#include "pfsph/scene/scene_spec.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace pfsph
{
namespace scene
{

//! Largest number of particles one block may create (indices are 32-bit in the library).
constexpr double max_block_particles = 2147483647.0;

//! Reads the fields `min` and `max` of `reader` as a box, max > min componentwise.
inline BoxSpec read_box_fields( const ObjectReader& reader, int dim )
{
    BoxSpec box;
    box.min = reader.vector( "min", dim );
    box.max = reader.vector( "max", dim );
    for ( int d = 0; d < dim; ++d )
        if ( !( box.max[d] > box.min[d] ) )
            throw_field_error(
                reader.source(), reader.child_path( "max" ) + "[" + std::to_string( d ) + "]",
                "expected a number > min[" + std::to_string( d ) +
                    "] = " + format_number( box.min[d] ) + ", got " + format_number( box.max[d] ) );
    return box;
}

//! Reads the object `key` of `parent` as a box `{ "min": [...], "max": [...] }`.
inline BoxSpec read_box( const ObjectReader& parent, const std::string& key, int dim )
{
    ObjectReader reader( parent.get( key, "an object { \"min\": [...], \"max\": [...] }" ),
                         parent.child_path( key ), parent.source(), { "min", "max" } );
    return read_box_fields( reader, dim );
}

//! Resolves the phase name at `reader[key]`; throws for unknown names or the wrong kind.
inline int read_phase( const SceneSpec& spec, const ObjectReader& reader, bool want_fluid )
{
    std::string name = reader.string( "phase" );
    int index = spec.phase_index( name );
    if ( index < 0 )
    {
        std::string list;
        for ( const PhaseSpec& phase : spec.phases )
            list += ( list.empty() ? "" : ", " ) + phase.name;
        reader.fail( "phase", "unknown phase \"" + name + "\" (phases are: " + list + ")" );
    }
    if ( spec.phases[index].is_fluid() != want_fluid )
        reader.fail( "phase", "expected a " + std::string( want_fluid ? "fluid" : "solid" ) +
                                  " phase, got \"" + name + "\", a " + spec.phases[index].kind +
                                  " phase" );
    return index;
}

//! Name of the single shape key among `shapes` that `reader` holds; throws unless exactly one.
inline std::string read_shape( const ObjectReader& reader,
                               std::initializer_list<const char*> shapes )
{
    std::string found;
    std::string list;
    int count = 0;
    for ( const char* shape : shapes )
    {
        list += std::string( list.empty() ? "" : ", " ) + "\"" + shape + "\"";
        if ( reader.has( shape ) )
        {
            found = shape;
            ++count;
        }
    }
    if ( count != 1 )
        throw_field_error( reader.source(), reader.path(),
                           "expected exactly one shape key out of " + list + ", got " +
                               std::to_string( count ) );
    return found;
}

//! `"motion"` of a solid phase.
inline MotionSpec read_motion( const SceneSpec& spec, const ObjectReader& phase )
{
    const std::string path = phase.child_path( "motion" );
    const nlohmann::json& json = phase.json().at( "motion" );
    const ObjectReader probe( json, path, phase.source(), AnyKeys{} );
    MotionSpec m;
    const char* ids = "\"linear\" | \"oscillation\" | \"rotation\" | \"rocking\"";
    if ( !probe.has( "id" ) )
        probe.fail( "id", std::string( "required field missing: expected " ) + ids );
    m.id = probe.choice( "id", { "linear", "oscillation", "rotation", "rocking" }, "" );
    const std::size_t dim = static_cast<std::size_t>( spec.dim );
    const double infinity = std::numeric_limits<double>::infinity();
    if ( m.id == "linear" )
    {
        const ObjectReader r( json, path, phase.source(),
                              { "id", "start", "velocity", "ramp", "distance" } );
        m.start = r.number( "start", any_number(), 0.0 );
        m.velocity = r.vector( "velocity", dim, any_number() );
        m.ramp = r.number( "ramp", non_negative(), 0.0 );
        m.distance = r.number( "distance", positive(), infinity );
        return m;
    }
    if ( m.id == "oscillation" )
    {
        const ObjectReader r( json, path, phase.source(),
                              { "id", "start", "amplitude", "period", "ramp" } );
        m.start = r.number( "start", any_number(), 0.0 );
        m.amplitude = r.vector( "amplitude", dim, any_number() );
        m.period = r.number( "period", positive() );
        m.ramp = r.number( "ramp", non_negative(), 0.0 );
        return m;
    }
    // rotation and rocking: the keys they share (start, pivot, axis, ramp)
    auto read_turning = [&]( const ObjectReader& r ) {
        m.start = r.number( "start", any_number(), 0.0 );
        m.pivot = r.vector( "pivot", dim, any_number() );
        m.axis = r.vector( "axis", 3, any_number(), m.axis );
        const bool planar = m.axis[0] == 0 && m.axis[1] == 0;
        if ( dim == 2 && ( !planar || m.axis[2] == 0 ) )
            r.fail( "axis", "expected [0, 0, 1] (counter-clockwise) or [0, 0, -1] in 2D" );
        if ( planar && m.axis[2] == 0 )
            r.fail( "axis", "expected a non-zero vector, got [0, 0, 0]" );
        m.ramp = r.number( "ramp", non_negative(), 0.0 );
    };
    if ( m.id == "rotation" )
    {
        const ObjectReader r(
            json, path, phase.source(),
            { "id", "start", "pivot", "axis", "angular_velocity", "ramp", "angle" } );
        read_turning( r );
        m.angular_velocity = r.number( "angular_velocity", any_number() );
        m.angle = r.number( "angle", positive(), infinity );
        return m;
    }
    const ObjectReader r( json, path, phase.source(),
                          { "id", "start", "pivot", "axis", "angle", "period", "ramp" } );
    read_turning( r );
    m.angle = r.number( "angle", non_negative() );
    m.period = r.number( "period", positive() );
    return m;
}

//! `"floating"` of a solid phase.
inline FloatingSpec read_floating( const SceneSpec& spec, const ObjectReader& phase )
{
    const ObjectReader r( phase.json().at( "floating" ), phase.child_path( "floating" ),
                          phase.source(),
                          { "density", "velocity", "angular_velocity", "friction" } );
    FloatingSpec f;
    const std::size_t dim = static_cast<std::size_t>( spec.dim );
    f.density = r.number( "density", positive() );
    f.friction = r.number( "friction", non_negative(), 0.0 );
    f.velocity = r.vector( "velocity", dim, any_number(), std::vector<double>( dim, 0.0 ) );
    f.angular_velocity =
        r.vector( "angular_velocity", 3, any_number(), std::vector<double>( 3, 0.0 ) );
    if ( dim == 2 && ( f.angular_velocity[0] != 0 || f.angular_velocity[1] != 0 ) )
        r.fail( "angular_velocity", "expected [0, 0, w] in 2D (a turn about z)" );
    return f;
}

inline void read_phases( SceneSpec& spec, const ObjectReader& root )
{
    const nlohmann::json& phases = root.array( "phases" );
    if ( phases.empty() )
        root.fail( "phases", "expected at least one phase, got []" );
    for ( std::size_t p = 0; p < phases.size(); ++p )
    {
        ObjectReader reader( phases[p], "phases[" + std::to_string( p ) + "]", root.source(),
                             { "name", "kind", "rest_density", "motion", "floating" } );
        PhaseSpec phase;
        phase.name = reader.string( "name" );
        for ( char c : phase.name )
            if ( !( std::isalnum( static_cast<unsigned char>( c ) ) || c == '_' ) )
                reader.fail( "name",
                             "expected letters, digits and '_' only, got \"" + phase.name + "\"" );
        if ( spec.phase_index( phase.name ) >= 0 )
            reader.fail( "name",
                         "expected a unique phase name, got \"" + phase.name + "\" a second time" );
        if ( !reader.has( "kind" ) )
            reader.fail( "kind", "required field missing: expected \"fluid\" | \"solid\"" );
        phase.kind = reader.choice( "kind", { "fluid", "solid" }, "" );
        phase.rest_density = phase.is_fluid() ? reader.number( "rest_density", positive() )
                                              : reader.number( "rest_density", positive(), 0.0 );
        if ( reader.has( "motion" ) )
        {
            if ( phase.is_fluid() )
                reader.fail( "motion", "only a solid phase can have a prescribed motion; \"" +
                                           phase.name + "\" is a fluid" );
            phase.motion = read_motion( spec, reader );
        }
        if ( reader.has( "floating" ) )
        {
            if ( phase.is_fluid() )
                reader.fail( "floating",
                             "only a solid phase can float; \"" + phase.name + "\" is a fluid" );
            if ( phase.motion )
                reader.fail( "floating", "a phase has either a prescribed \"motion\" or is "
                                         "\"floating\", not both" );
            phase.floating = read_floating( spec, reader );
        }
        spec.phases.push_back( phase );
    }
}

//! The two phases of a key "<a>-<b>" of `pairs`, or a failure naming the phases there are.
inline std::pair<int, int> phase_pair( const SceneSpec& spec, const ObjectReader& pairs,
                                       const std::string& key )
{
    const std::size_t dash = key.find( '-' );
    const int a = dash == std::string::npos ? -1 : spec.phase_index( key.substr( 0, dash ) );
    const int b = dash == std::string::npos ? -1 : spec.phase_index( key.substr( dash + 1 ) );
    if ( a < 0 || b < 0 )
    {
        std::string list;
        for ( const PhaseSpec& phase : spec.phases )
            list += ( list.empty() ? "" : ", " ) + phase.name;
        pairs.fail( key, "expected a key \"<phase>-<phase>\" naming two phases (phases are: " +
                             list + ")" );
    }
    return { a, b };
}

//! interaction.surface_tension / interfacial_tension / contact_angle: coefficients designed
//! from physical targets through the calibration (models/calibration.hpp) for this scene's
//! dimension, force, kernel, particle spacing, support factor and k. A pair may be given once,
//! either as a coefficient or as a target. `given[ab]` names where c_ab came from.
inline void design_interaction( SceneSpec& spec, const ObjectReader& reader,
                                std::vector<std::string>& given )
{
    const bool any = reader.has( "surface_tension" ) || reader.has( "interfacial_tension" ) ||
                     reader.has( "contact_angle" );
    if ( !any )
        return;
    InteractionSpec& interaction = spec.interaction;
    const std::size_t n = spec.phases.size();
    const char* first = reader.has( "surface_tension" )       ? "surface_tension"
                        : reader.has( "interfacial_tension" ) ? "interfacial_tension"
                                                              : "contact_angle";
    if ( interaction.force == "none" )
        reader.fail( first, "physical targets need an interaction force: expected "
                            "interaction.force \"cosine\" | \"akinci\", got \"none\"" );
    // both ids were checked by reader.choice against the shapes' names
    const pfsph::SurfaceTensionModel model(
        spec.dim, pfsph::force_shape_from_id( interaction.force ), spec.particle_spacing,
        interaction.k, spec.support_factor, false, pfsph::kernel_shape_from_id( spec.kernel ) );
    if ( reader.has( "surface_tension" ) || reader.has( "interfacial_tension" ) )
    {
        // lambda designs these two; a contact angle alone needs only the ratio c_wa / c_aa
        interaction.lambda_ratio = model.ratio();
        interaction.lambda_source =
            model.source() == pfsph::LambdaSource::measured ? "measured" : "mean_field_ratio";
    }
    auto set = [&]( const ObjectReader& pairs, const std::string& key, int a, int b, double c ) {
        const std::size_t ab = a * n + b, ba = b * n + a;
        if ( !given[ab].empty() )
            pairs.fail( key, "expected each pair once, but \"" + given[ab] +
                                 "\" already sets this pair's coefficient" );
        interaction.coefficients[ab] = interaction.coefficients[ba] = c;
        given[ab] = given[ba] = pairs.child_path( key );
    };
    auto cohesion = [&]( int a ) { return interaction.coefficients[a * n + a]; };
    const std::string unit = spec.dim == 2 ? "N" : "N/m";
    if ( reader.has( "surface_tension" ) )
    {
        ObjectReader fluids( reader.get( "surface_tension", "an object" ),
                             reader.child_path( "surface_tension" ), reader.source(), AnyKeys{} );
        for ( const auto& item : fluids.json().items() )
        {
            const int a = spec.phase_index( item.key() );
            if ( a < 0 || !spec.phases[a].is_fluid() )
                fluids.fail( item.key(), "expected the name of a fluid phase (surface tension "
                                         "against void, " +
                                             unit + ")" );
            const double sigma = fluids.number( item.key(), positive() );
            set( fluids, item.key(), a, a,
                 model.cohesion_for( sigma, spec.phases[a].rest_density ) );
        }
    }
    if ( reader.has( "interfacial_tension" ) )
    {
        ObjectReader pairs( reader.get( "interfacial_tension", "an object" ),
                            reader.child_path( "interfacial_tension" ), reader.source(),
                            AnyKeys{} );
        for ( const auto& item : pairs.json().items() )
        {
            const auto [a, b] = phase_pair( spec, pairs, item.key() );
            if ( a == b || !spec.phases[a].is_fluid() || !spec.phases[b].is_fluid() )
                pairs.fail( item.key(), "expected two different fluid phases" );
            const double sigma_ab = pairs.number( item.key(), positive() );
            if ( !( cohesion( a ) > 0 ) || !( cohesion( b ) > 0 ) )
                pairs.fail( item.key(), "expected both fluids to have a cohesion first (a "
                                        "surface_tension or a coefficient \"<fluid>-<fluid>\")" );
            double c = 0;
            try
            {
                c = model.interfacial_coefficient( sigma_ab, cohesion( a ),
                                                   spec.phases[a].rest_density, cohesion( b ),
                                                   spec.phases[b].rest_density );
            }
            catch ( const std::invalid_argument& e )
            {
                pairs.fail( item.key(), e.what() );
            }
            set( pairs, item.key(), a, b, c );
        }
    }
    if ( reader.has( "contact_angle" ) )
    {
        ObjectReader pairs( reader.get( "contact_angle", "an object" ),
                            reader.child_path( "contact_angle" ), reader.source(), AnyKeys{} );
        for ( const auto& item : pairs.json().items() )
        {
            const auto [a, w] = phase_pair( spec, pairs, item.key() );
            if ( !spec.phases[a].is_fluid() || spec.phases[w].is_fluid() )
                pairs.fail( item.key(), "expected \"<fluid>-<solid>\" (the angle of the fluid "
                                        "on the solid, in void)" );
            const double theta = pairs.number( item.key(), interval( 0.0, 180.0, false, false ) );
            if ( !( cohesion( a ) > 0 ) )
                pairs.fail( item.key(), "expected the fluid to have a cohesion first (a "
                                        "surface_tension or a coefficient \"<fluid>-<fluid>\")" );
            // the setting's measured map, else Eq. (21), for the lattice wall of at least
            // H / dx layers (calibration.hpp)
            set( pairs, item.key(), a, w, model.adhesion_ratio_for( theta ) * cohesion( a ) );
        }
        interaction.contact_angle_source =
            model.contact_angle_source() == pfsph::ContactAngleSource::measured ? "measured"
                                                                                : "mean_field";
    }
}

inline void read_interaction( SceneSpec& spec, const ObjectReader& root )
{
    const std::size_t n = spec.phases.size();
    spec.interaction.coefficients.assign( n * n, 0.0 );
    // the default of the calibration table: (80 / 30)^(1 / dim), 1.633 (2D), 1.387 (3D)
    spec.interaction.k = std::pow( 80.0 / 30.0, 1.0 / spec.dim );
    if ( !root.has( "interaction" ) )
        return;
    ObjectReader reader( root.get( "interaction", "an object" ), "interaction", root.source(),
                         { "force", "k", "evaluation", "coefficients", "surface_tension",
                           "interfacial_tension", "contact_angle", "surface_area_minimisation",
                           "filter" } );
    InteractionSpec& interaction = spec.interaction;
    if ( !reader.has( "force" ) )
        reader.fail( "force",
                     "required field missing: expected \"none\" | \"cosine\" | \"akinci\"" );
    interaction.force = reader.choice( "force", { "none", "cosine", "akinci" }, "none" );
    interaction.k = reader.number( "k", greater_than( 1.0 ), interaction.k );
    interaction.evaluation =
        reader.choice( "evaluation", { "per_iteration", "once_per_step" }, "per_iteration" );
    interaction.surface_area_minimisation =
        reader.number( "surface_area_minimisation", non_negative(), 0.0 );

    std::vector<std::string> given( n * n );
    if ( reader.has( "coefficients" ) )
    {
        ObjectReader pairs( reader.get( "coefficients", "an object" ),
                            reader.child_path( "coefficients" ), root.source(), AnyKeys{} );
        for ( const auto& item : pairs.json().items() )
        {
            const std::string& key = item.key();
            const auto [a, b] = phase_pair( spec, pairs, key );
            double c = pairs.number( key, non_negative() );
            std::size_t ab = a * n + b;
            std::size_t ba = b * n + a;
            if ( !given[ab].empty() && interaction.coefficients[ab] != c )
                pairs.fail( key, "expected the same value as \"" + given[ab] +
                                     "\" = " + format_number( interaction.coefficients[ab] ) +
                                     " (the coefficient matrix is symmetric), got " +
                                     format_number( c ) );
            interaction.coefficients[ab] = interaction.coefficients[ba] = c;
            given[ab] = given[ba] = pairs.child_path( key );
        }
    }
    design_interaction( spec, reader, given );

    if ( reader.has( "filter" ) )
    {
        ObjectReader filter( reader.get( "filter", "an object" ), reader.child_path( "filter" ),
                             root.source(), { "enabled", "eta", "s_min" } );
        interaction.filter.enabled = filter.boolean( "enabled", true );
        interaction.filter.eta = filter.number( "eta", interval( 0.0, 1.0, true, true ), 0.2 );
        interaction.filter.s_min = filter.number( "s_min", interval( 0.0, 1.0, false, true ), 0.5 );
        if ( interaction.filter.enabled && interaction.force == "none" )
            reader.fail( "filter", "the anisotropic filter acts on the interaction force: expected "
                                   "interaction.force \"cosine\" | \"akinci\" with a filter, "
                                   "got \"none\" (or set filter.enabled to false)" );
    }
}

inline void check_inside_domain( const SceneSpec& spec, const ObjectReader& block,
                                 const FluidBlockSpec& fluid )
{
    const std::string why = " (fluid blocks must lie inside the domain)";
    for ( int d = 0; d < spec.dim; ++d )
    {
        const std::string axis = "[" + std::to_string( d ) + "]";
        const double tol = 1e-9 * ( spec.domain.max[d] - spec.domain.min[d] );
        double lo = fluid.shape == "box" ? fluid.box.min[d] : fluid.center[d] - fluid.radius;
        double hi = fluid.shape == "box" ? fluid.box.max[d] : fluid.center[d] + fluid.radius;
        std::string field = fluid.shape == "box" ? "box.min" + axis : "sphere";
        if ( lo < spec.domain.min[d] - tol )
            throw_field_error(
                block.source(), block.child_path( field ),
                "expected " + std::string( fluid.shape == "box" ? "min" : "center - radius" ) +
                    axis + " >= domain.min" + axis + " = " + format_number( spec.domain.min[d] ) +
                    why + ", got " + format_number( lo ) );
        field = fluid.shape == "box" ? "box.max" + axis : "sphere";
        if ( hi > spec.domain.max[d] + tol )
            throw_field_error(
                block.source(), block.child_path( field ),
                "expected " + std::string( fluid.shape == "box" ? "max" : "center + radius" ) +
                    axis + " <= domain.max" + axis + " = " + format_number( spec.domain.max[d] ) +
                    why + ", got " + format_number( hi ) );
    }
}

inline void read_fluid_blocks( SceneSpec& spec, const ObjectReader& root )
{
    const nlohmann::json& blocks = root.array( "fluid_blocks" );
    const bool emitters = root.has( "emitters" ) && root.get( "emitters", "" ).is_array() &&
                          !root.get( "emitters", "" ).empty();
    if ( blocks.empty() && !emitters )
        root.fail( "fluid_blocks",
                   "no fluid particles: expected at least one fluid block (or an emitter)" );
    for ( std::size_t b = 0; b < blocks.size(); ++b )
    {
        ObjectReader reader( blocks[b], "fluid_blocks[" + std::to_string( b ) + "]", root.source(),
                             { "phase", "box", "sphere", "velocity" } );
        FluidBlockSpec block;
        block.phase = read_phase( spec, reader, true );
        block.shape = read_shape( reader, { "box", "sphere" } );
        if ( block.shape == "box" )
            block.box = read_box( reader, "box", spec.dim );
        else
        {
            ObjectReader sphere( reader.get( "sphere", "an object" ), reader.child_path( "sphere" ),
                                 root.source(), { "center", "radius" } );
            block.center = sphere.vector( "center", spec.dim );
            block.radius = sphere.number( "radius", positive() );
        }
        block.velocity = reader.vector( "velocity", spec.dim, any_number(),
                                        std::vector<double>( spec.dim, 0.0 ) );
        check_inside_domain( spec, reader, block );

        const Lattice lattice = fluid_lattice( spec );
        IndexRange bound = block.shape == "box"
                               ? cells_inside_box( lattice, block.box )
                               : cells_around_sphere( lattice, block.center, block.radius );
        double estimate = 1.0;
        for ( int d = 0; d < spec.dim; ++d )
            estimate *= static_cast<double>( bound.extent( d ) );
        if ( estimate > max_block_particles )
            throw_field_error( root.source(), reader.path(),
                               "expected at most 2^31-1 particles per block, got about " +
                                   format_number( estimate ) +
                                   " (particle_spacing too small for this block?)" );
        std::size_t count = 0;
        for_each_fluid_block_point(
            spec, block, [&]( const std::array<std::int64_t, 3>&, const double* ) { ++count; } );
        if ( count == 0 )
            throw_field_error( root.source(), reader.path(),
                               "no fluid particles: the block holds no lattice cell at "
                               "particle_spacing " +
                                   format_number( spec.particle_spacing ) );
        spec.fluid_blocks.push_back( block );
    }
}

inline void read_solid_blocks( SceneSpec& spec, const ObjectReader& root )
{
    if ( !root.has( "solid_blocks" ) )
        return;
    const nlohmann::json& blocks = root.array( "solid_blocks" );
    const double dx = spec.particle_spacing;
    for ( std::size_t b = 0; b < blocks.size(); ++b )
    {
        ObjectReader reader( blocks[b], "solid_blocks[" + std::to_string( b ) + "]", root.source(),
                             { "phase", "container", "box", "sphere_shell" } );
        SolidBlockSpec block;
        block.phase = read_phase( spec, reader, false );
        block.shape = read_shape( reader, { "container", "box", "sphere_shell" } );
        double estimate = 1.0;
        if ( block.shape == "container" )
        {
            ObjectReader shape( reader.get( "container", "an object" ),
                                reader.child_path( "container" ), root.source(),
                                { "min", "max", "layers", "open_top" } );
            block.box = read_box_fields( shape, spec.dim );
            block.layers = shape.integer( "layers", 1, 1000, 3 );
            block.open_top = shape.boolean( "open_top", true );
            for ( int d = 0; d < spec.dim; ++d )
            {
                double cells = ( block.box.max[d] - block.box.min[d] ) / dx;
                if ( std::fabs( cells - std::round( cells ) ) > 1e-6 * std::max( 1.0, cells ) )
                    shape.fail( "max[" + std::to_string( d ) + "]",
                                "expected max - min a whole multiple of particle_spacing = " +
                                    format_number( dx ) + " (walls sit on the lattice), got " +
                                    format_number( cells ) + " cells" );
                estimate *= cells + 2.0 * block.layers;
            }
        }
        else if ( block.shape == "box" )
        {
            block.box = read_box( reader, "box", spec.dim );
            for ( int d = 0; d < spec.dim; ++d )
            {
                double cells =
                    static_cast<double>( whole_cells( block.box.max[d] - block.box.min[d], dx ) );
                if ( cells < 1.0 )
                    throw_field_error( root.source(), reader.child_path( "box" ),
                                       "expected a box at least one particle_spacing wide "
                                       "along axis " +
                                           std::to_string( d ) + ", got " +
                                           format_number( block.box.max[d] - block.box.min[d] ) );
                estimate *= cells;
            }
        }
        else
        {
            ObjectReader shape( reader.get( "sphere_shell", "an object" ),
                                reader.child_path( "sphere_shell" ), root.source(),
                                { "center", "radius", "layers" } );
            block.center = shape.vector( "center", spec.dim );
            block.radius = shape.number( "radius", positive() );
            block.layers = shape.integer( "layers", 1, 1000, 3 );
            for ( int d = 0; d < spec.dim; ++d )
                estimate *= 2.0 * ( block.radius / dx + block.layers ) + 1.0;
        }
        if ( estimate > max_block_particles )
            throw_field_error( root.source(), reader.path(),
                               "expected at most 2^31-1 particles per block, got about " +
                                   format_number( estimate ) );
        spec.solid_blocks.push_back( block );
    }
}

inline void read_time( SceneSpec& spec, const ObjectReader& root )
{
    ObjectReader reader( root.get( "time", "an object { \"end\": ... }" ), "time", root.source(),
                         { "end", "cfl", "dt_max", "dt_min", "dt", "pair_force_safety" } );
    TimeSpec& time = spec.time;
    time.end = reader.number( "end", positive() );
    time.cfl = reader.number( "cfl", interval( 0.0, 1.0, false, true ), time.cfl );
    time.dt_max = reader.number( "dt_max", positive(), time.dt_max );
    time.pair_force_safety = reader.number( "pair_force_safety", interval( 0.0, 1.0, false, true ),
                                            time.pair_force_safety );
    time.dt_min = reader.number( "dt_min", positive(), std::min( time.dt_min, time.dt_max ) );
    if ( !( time.dt_min <= time.dt_max ) )
        reader.fail( "dt_min",
                     "expected a number <= time.dt_max = " + format_number( time.dt_max ) +
                         ", got " + format_number( time.dt_min ) );
    if ( reader.has( "dt" ) )
    {
        NumberRule rule = interval( 0.0, time.end, false, true );
        rule.expected = "a positive number <= time.end = " + format_number( time.end );
        time.dt = reader.number( "dt", rule );
    }
}

inline void read_models( SceneSpec& spec, const ObjectReader& root )
{
    if ( root.has( "solver" ) )
    {
        const nlohmann::json& solver_json = root.get( "solver", "an object" );
        if ( solver_json.is_object() && solver_json.contains( "warm_start" ) )
            throw_field_error( root.source(), "solver.warm_start",
                               "unknown key (expected one of: id, density_tolerance, "
                               "min_iterations, max_iterations, solid_volume, boundary_pressure, "
                               "local_gradient_normalisation, cache_kernel_gradients, "
                               "particle_shifting, shifting_velocity_correction): PCISPH warm "
                               "start was removed from the solver (measured to be unstable); "
                               "delete this key" );
        ObjectReader reader( root.get( "solver", "an object" ), "solver", root.source(),
                             { "id", "density_tolerance", "min_iterations", "max_iterations",
                               "solid_volume", "boundary_pressure", "local_gradient_normalisation",
                               "cache_kernel_gradients", "particle_shifting",
                               "shifting_velocity_correction" } );
        SolverSpec& solver = spec.solver;
        solver.id = reader.choice( "id", { "pcisph" }, solver.id );
        solver.density_tolerance = reader.number(
            "density_tolerance", interval( 0.0, 1.0, false, false ), solver.density_tolerance );
        solver.min_iterations = reader.integer( "min_iterations", 1, 1000000, 2 );
        solver.max_iterations =
            reader.integer( "max_iterations", solver.min_iterations, 1000000,
                            std::max( solver.min_iterations, solver.max_iterations ) );
        solver.solid_volume = reader.choice( "solid_volume", { "rest", "akinci" }, "rest" );
        solver.boundary_pressure =
            reader.choice( "boundary_pressure", { "akinci", "extrapolated" }, "akinci" );
        solver.local_gradient_normalisation =
            reader.boolean( "local_gradient_normalisation", false );
        if ( reader.has( "cache_kernel_gradients" ) )
            solver.cache_kernel_gradients = reader.boolean( "cache_kernel_gradients", true );
        solver.particle_shifting =
            reader.number( "particle_shifting", interval( 0.0, 1.0, true, true ), 0.0 );
        solver.shifting_velocity_correction =
            reader.boolean( "shifting_velocity_correction", false );
    }
    if ( root.has( "viscosity" ) )
    {
        ObjectReader reader( root.get( "viscosity", "an object" ), "viscosity", root.source(),
                             { "id", "nu", "boundary_nu", "wall_velocity" } );
        if ( !reader.has( "id" ) )
            reader.fail( "id", "required field missing: expected \"none\" | \"morris\"" );
        spec.viscosity.id = reader.choice( "id", { "none", "morris" }, "none" );
        spec.viscosity.nu = reader.number( "nu", non_negative(), 0.0 );
        spec.viscosity.boundary_nu = reader.number( "boundary_nu", non_negative(), 0.0 );
        spec.viscosity.wall_velocity =
            reader.choice( "wall_velocity", { "rigid", "extrapolated" }, "rigid" );
    }
}

inline void read_output( SceneSpec& spec, const ObjectReader& root )
{
    OutputSpec& output = spec.output;
    output.directory = "out/" + spec.name;
    output.interval = spec.time.end / 100.0;
    output.png = spec.dim == 2;
    if ( !root.has( "output" ) )
        return;
    ObjectReader reader(
        root.get( "output", "an object" ), "output", root.source(),
        { "directory", "interval", "vtk", "png", "csv", "image_width", "interaction_energy" } );
    output.directory = reader.string( "directory", output.directory );
    output.interval = reader.number( "interval", positive(), output.interval );
    output.vtk = reader.boolean( "vtk", output.vtk );
    output.png = reader.boolean( "png", output.png );
    output.csv = reader.boolean( "csv", output.csv );
    output.image_width = reader.integer( "image_width", 16, 16384, output.image_width );
    output.interaction_energy = reader.boolean( "interaction_energy", output.interaction_energy );
}

//! Reads a phase name at `value` (field `path`) that must name a fluid phase.
inline int read_fluid_phase_name( const SceneSpec& spec, const nlohmann::json& value,
                                  const std::string& path, const std::string& source )
{
    std::string list;
    for ( const PhaseSpec& phase : spec.phases )
        if ( phase.is_fluid() )
            list += ( list.empty() ? "" : ", " ) + phase.name;
    if ( !value.is_string() )
        throw_field_error( source, path,
                           "expected the name of a fluid phase (" + list + "), got " +
                               describe_value( value ) );
    const std::string name = value.get<std::string>();
    const int index = spec.phase_index( name );
    if ( index < 0 || !spec.phases[index].is_fluid() )
        throw_field_error( source, path,
                           "expected the name of a fluid phase (" + list + "), got \"" + name +
                               "\"" + ( index < 0 ? "" : ", a solid phase" ) );
    return index;
}

inline void read_diagnostics( SceneSpec& spec, const ObjectReader& root )
{
    if ( !root.has( "diagnostics" ) )
        return;
    ObjectReader reader( root.get( "diagnostics", "an object" ), "diagnostics", root.source(),
                         { "track" } );
    if ( !reader.has( "track" ) )
        return;
    const nlohmann::json& track = reader.array( "track" );
    for ( std::size_t t = 0; t < track.size(); ++t )
    {
        const std::string path = reader.child_path( "track" ) + "[" + std::to_string( t ) + "]";
        TrackSpec body;
        if ( track[t].is_string() )
        {
            body.phases.push_back( read_fluid_phase_name( spec, track[t], path, root.source() ) );
            body.name = spec.phases[body.phases[0]].name;
        }
        else
        {
            if ( !track[t].is_object() )
                throw_field_error( root.source(), path,
                                   "expected a fluid phase name or an object { \"name\": ..., "
                                   "\"phases\": [...] }, got " +
                                       describe_value( track[t] ) );
            ObjectReader item( track[t], path, root.source(), { "name", "phases" } );
            body.name = item.string( "name" );
            for ( char c : body.name )
                if ( !( std::isalnum( static_cast<unsigned char>( c ) ) || c == '_' ) )
                    item.fail( "name",
                               "expected letters, digits and '_' only, got \"" + body.name + "\"" );
            const nlohmann::json& phases = item.array( "phases" );
            if ( phases.empty() )
                item.fail( "phases", "expected at least one fluid phase, got []" );
            for ( std::size_t p = 0; p < phases.size(); ++p )
            {
                const std::string ppath =
                    item.child_path( "phases" ) + "[" + std::to_string( p ) + "]";
                const int index = read_fluid_phase_name( spec, phases[p], ppath, root.source() );
                if ( std::find( body.phases.begin(), body.phases.end(), index ) !=
                     body.phases.end() )
                    throw_field_error( root.source(), ppath,
                                       "expected distinct phases, got \"" +
                                           spec.phases[index].name + "\" a second time" );
                body.phases.push_back( index );
            }
        }
        for ( const TrackSpec& other : spec.diagnostics.track )
            if ( other.name == body.name )
                throw_field_error( root.source(), path,
                                   "expected a unique tracked body name, got \"" + body.name +
                                       "\" a second time" );
        spec.diagnostics.track.push_back( body );
    }
}

inline void read_bubbles_in_air( SceneSpec& spec, const ObjectReader& root )
{
    if ( !root.has( "bubbles_in_air" ) )
        return;
    ObjectReader reader( root.get( "bubbles_in_air", "an object" ), "bubbles_in_air", root.source(),
                         { "coefficients", "bubbles", "between_bubbles" } );
    BubblesInAirSpec& air = spec.bubbles_in_air;
    air.enabled = true;
    if ( spec.interaction.force == "none" )
        root.fail( "bubbles_in_air",
                   "the film of bubbles in air acts through the interaction force: expected "
                   "interaction.force \"cosine\" | \"akinci\", got \"none\"" );
    ObjectReader c(
        reader.get( "coefficients",
                    "an object { \"liquid\": c_ll, \"liquid_gas\": c_lg, \"gas\": c_gg }" ),
        reader.child_path( "coefficients" ), root.source(), { "liquid", "liquid_gas", "gas" } );
    air.c_liquid = c.number( "liquid", non_negative() );
    air.c_liquid_gas = c.number( "liquid_gas", non_negative() );
    air.c_gas = c.number( "gas", non_negative() );
    air.between_bubbles = reader.number( "between_bubbles", interval( 0.0, 1.0, true, true ), 1.0 );
    const nlohmann::json& bubbles = reader.array( "bubbles" );
    if ( bubbles.empty() )
        reader.fail( "bubbles", "expected at least one bubble, got []" );
    std::vector<int> owner( spec.phases.size(), -1 );
    for ( std::size_t k = 0; k < bubbles.size(); ++k )
    {
        const std::string path = reader.child_path( "bubbles" ) + "[" + std::to_string( k ) + "]";
        ObjectReader item( bubbles[k], path, root.source(),
                           { "surface_phase", "interior_phase", "liquid_fraction" } );
        FilmBubbleSpec bubble;
        for ( const char* key : { "surface_phase", "interior_phase" } )
        {
            const int p = read_fluid_phase_name( spec, item.get( key, "the name of a fluid phase" ),
                                                 item.child_path( key ), root.source() );
            if ( owner[static_cast<std::size_t>( p )] >= 0 )
                item.fail( key, "expected a phase of this bubble only, got \"" +
                                    spec.phases[p].name + "\", which bubble " +
                                    std::to_string( owner[static_cast<std::size_t>( p )] ) +
                                    " uses already" );
            owner[static_cast<std::size_t>( p )] = static_cast<int>( k );
            ( std::string( key ) == "surface_phase" ? bubble.surface_phase
                                                    : bubble.interior_phase ) = p;
        }
        if ( spec.phases[bubble.surface_phase].rest_density !=
             spec.phases[bubble.interior_phase].rest_density )
            item.fail( "interior_phase",
                       "expected the rest density of surface_phase \"" +
                           spec.phases[bubble.surface_phase].name + "\" = " +
                           format_number( spec.phases[bubble.surface_phase].rest_density ) +
                           " (particles move between the two), got " +
                           format_number( spec.phases[bubble.interior_phase].rest_density ) );
        bubble.liquid_fraction =
            item.number( "liquid_fraction", interval( 0.0, 1.0, false, true ), 0.5 );
        air.bubbles.push_back( bubble );
    }
    const std::size_t n = spec.phases.size();
    for ( std::size_t a = 0; a < n; ++a )
        for ( std::size_t b = a; b < n; ++b )
            if ( owner[a] >= 0 && owner[b] >= 0 && spec.interaction.coefficients[a * n + b] != 0.0 )
                throw_field_error( root.source(),
                                   "interaction.coefficients." + spec.phases[a].name + "-" +
                                       spec.phases[b].name,
                                   "expected no coefficient between two bubble phases "
                                   "(bubbles_in_air sets them from Eq. 24), got " +
                                       format_number( spec.interaction.coefficients[a * n + b] ) );
}

inline void read_emitters( SceneSpec& spec, const ObjectReader& root )
{
    if ( root.has( "emitters" ) )
    {
        const nlohmann::json& emitters = root.array( "emitters" );
        for ( std::size_t e = 0; e < emitters.size(); ++e )
        {
            ObjectReader reader( emitters[e], "emitters[" + std::to_string( e ) + "]",
                                 root.source(),
                                 { "phase", "position", "direction", "speed", "radius", "start",
                                   "stop", "modulation", "frequency", "liquid_fraction" } );
            EmitterSpec emitter;
            emitter.phase = read_phase( spec, reader, true );
            EmitterGeometry& g = emitter.geometry;
            g.position = reader.vector( "position", spec.dim );
            for ( int d = 0; d < spec.dim; ++d )
                if ( g.position[d] < spec.domain.min[d] || g.position[d] > spec.domain.max[d] )
                    throw_field_error( root.source(),
                                       reader.child_path( "position" ) + "[" + std::to_string( d ) +
                                           "]",
                                       "expected a point inside the domain [" +
                                           format_number( spec.domain.min[d] ) + ", " +
                                           format_number( spec.domain.max[d] ) + "], got " +
                                           format_number( g.position[d] ) );
            g.direction = reader.vector( "direction", spec.dim );
            double norm = 0.0;
            for ( double c : g.direction )
                norm += c * c;
            if ( !( norm > 0.0 ) )
                reader.fail( "direction", "expected a non-zero vector, got zeros" );
            g.speed = reader.number( "speed", positive() );
            g.radius = reader.number( "radius", positive() );
            g.start = reader.number( "start", non_negative(), 0.0 );
            NumberRule rule = non_negative();
            rule.expected = "a number >= start = " + format_number( g.start );
            g.stop = reader.number( "stop", rule, std::max( g.start, spec.time.end ) );
            if ( g.stop < g.start )
                reader.fail( "stop", "expected a number >= start = " + format_number( g.start ) +
                                         ", got " + format_number( g.stop ) );
            g.modulation = reader.number( "modulation", interval( 0.0, 1.0, true, false ), 0.0 );
            if ( g.modulation > 0.0 )
                g.frequency = reader.number( "frequency", positive() );
            else if ( reader.has( "frequency" ) )
                reader.fail( "frequency", "expected it only with a modulation > 0 (the speed's "
                                          "relative amplitude), got no modulation" );
            if ( reader.has( "liquid_fraction" ) )
            {
                bool bubble_phase = false;
                for ( const FilmBubbleSpec& b : spec.bubbles_in_air.bubbles )
                    bubble_phase = bubble_phase || emitter.phase == b.surface_phase ||
                                   emitter.phase == b.interior_phase;
                if ( !bubble_phase )
                    reader.fail( "liquid_fraction",
                                 "expected only on an emitter of a bubbles_in_air phase (it is "
                                 "the film fraction of the jet's rim), got it on phase \"" +
                                     spec.phases[static_cast<std::size_t>( emitter.phase )].name +
                                     "\"" );
                emitter.liquid_fraction =
                    reader.number( "liquid_fraction", interval( 0.0, 1.0, true, true ) );
            }
            spec.emitters.push_back( emitter );
        }
    }
    if ( root.has( "fluid_capacity" ) )
        spec.fluid_capacity = root.integer( "fluid_capacity", 1, 2147483647, 1 );
}

} // namespace scene

//! Validates a parsed scene document; `source_name` (a file name) prefixes every message.
inline SceneSpec parse_scene( const nlohmann::json& document, const std::string& source_name )
{
    using namespace scene;
    ObjectReader root( document, "", source_name,
                       { "name",           "description",    "dim",
                         "scalar",         "domain",         "particle_spacing",
                         "kernel",         "support_factor", "gravity",
                         "time",           "solver",         "viscosity",
                         "interaction",    "phases",         "fluid_blocks",
                         "solid_blocks",   "output",         "diagnostics",
                         "bubbles_in_air", "emitters",       "fluid_capacity" } );
    SceneSpec spec;
    spec.source = source_name;
    spec.name = root.string( "name" );
    spec.description = root.has( "description" ) ? root.string( "description" ) : "";
    if ( !root.has( "dim" ) )
        root.fail( "dim", "required field missing: expected 2 or 3" );
    spec.dim = root.integer( "dim", 2, 3, 2 );
    spec.scalar = root.choice( "scalar", { "float", "double" }, "double" );
    spec.domain = read_box( root, "domain", spec.dim );
    spec.particle_spacing = root.number( "particle_spacing", positive() );
    spec.kernel = root.choice( "kernel", { "cubic_spline", "wendland_c2" }, "cubic_spline" );
    spec.support_factor = root.number( "support_factor", greater_than( 1.0 ), 2.0 );
    spec.gravity =
        root.vector( "gravity", spec.dim, any_number(), std::vector<double>( spec.dim, 0.0 ) );
    read_time( spec, root );
    read_models( spec, root );
    read_phases( spec, root );
    read_interaction( spec, root );
    read_fluid_blocks( spec, root );
    read_solid_blocks( spec, root );
    read_output( spec, root );
    read_diagnostics( spec, root );
    read_bubbles_in_air( spec, root );
    read_emitters( spec, root );
    return spec;
}

namespace scene
{

//! Parses JSON text (comments allowed), rejecting duplicate keys; errors name `source_name`.
inline nlohmann::json parse_json_text( const std::string& text, const std::string& source_name )
{
    struct Frame
    {
        bool array = false;
        std::size_t index = 0;
        std::string key;
        std::set<std::string> keys;
    };
    std::vector<Frame> frames;
    auto path_to = [&]( const std::string& key ) {
        std::string path;
        for ( std::size_t f = 0; f + 1 < frames.size(); ++f )
            path += frames[f].array ? "[" + std::to_string( frames[f].index ) + "]"
                                    : ( path.empty() ? "" : "." ) + frames[f].key;
        return path + ( path.empty() ? "" : "." ) + key;
    };
    auto next_element = [&]() {
        if ( !frames.empty() && frames.back().array )
            ++frames.back().index;
    };
    nlohmann::json::parser_callback_t callback = [&]( int, nlohmann::json::parse_event_t event,
                                                      nlohmann::json& parsed ) {
        using event_t = nlohmann::json::parse_event_t;
        switch ( event )
        {
            case event_t::object_start:
                frames.push_back( Frame{} );
                break;
            case event_t::array_start:
                frames.push_back( Frame{} );
                frames.back().array = true;
                break;
            case event_t::key:
                frames.back().key = parsed.get<std::string>();
                if ( !frames.back().keys.insert( frames.back().key ).second )
                    throw_field_error( source_name, path_to( frames.back().key ),
                                       "duplicate key (each key may appear once per object)" );
                break;
            case event_t::object_end:
            case event_t::array_end:
                frames.pop_back();
                next_element();
                break;
            case event_t::value:
                next_element();
                break;
        }
        return true;
    };
    try
    {
        return nlohmann::json::parse( text, callback, true, true );
    }
    catch ( const nlohmann::json::exception& error )
    {
        // what() reads "[json.exception.parse_error.101] parse error at line 3, column 5: ..."
        // (or "[json.exception.out_of_range.406] number overflow parsing '1e999'")
        std::string message = error.what();
        std::size_t start = message.find( "] " );
        throw SceneError( source_name + ": malformed JSON: " +
                          ( start == std::string::npos ? message : message.substr( start + 2 ) ) );
    }
}

} // namespace scene

//! Reads and parses (but does not validate) the scene file `path`: the JSON document, for
//! callers that change fields before `parse_scene` (the runner's `--end`).
inline nlohmann::json read_scene_document( const std::string& path )
{
    std::ifstream file( path, std::ios::binary );
    if ( !file )
        throw SceneError( path + ": cannot open scene file (" + std::strerror( errno ) + ")" );
    std::ostringstream text;
    text << file.rdbuf();
    if ( file.bad() )
        throw SceneError( path + ": cannot read scene file (" + std::strerror( errno ) + ")" );
    return scene::parse_json_text( text.str(), path );
}

//! Reads, parses and validates the scene file `path`.
inline SceneSpec load_scene( const std::string& path )
{
    return parse_scene( read_scene_document( path ), path );
}

} // namespace pfsph
