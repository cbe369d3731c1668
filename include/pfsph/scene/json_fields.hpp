#pragma once

//! \file json_fields.hpp
//! Strict, path-aware reading of JSON objects for the scene loader.
//!
//! Every read names the field by its full path (`time.cfl`, `fluid_blocks[2].box.min[0]`), so
//! that an error says which file, which field and what was expected:
//!
//!     scenes/x.json: field "support_factor": expected a number > 1, got -1
//!
//! An `ObjectReader` is given the list of keys its object may hold; any other key is an error
//! (a typo must never be silently ignored). A JSON `null` counts as "not given".

#include "pfsph/scene/scene_spec.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace pfsph
{
namespace scene
{

//! Formats a number for a message: shortest readable form, up to 10 significant digits.
inline std::string format_number( double value )
{
    std::ostringstream out;
    out.precision( 10 );
    out << value;
    return out.str();
}

//! Throws `SceneError` with the library's message layout: `<source>: field "<path>": <what>`.
[[noreturn]] inline void throw_field_error( const std::string& source, const std::string& path,
                                            const std::string& what )
{
    if ( path.empty() )
        throw SceneError( source + ": " + what );
    throw SceneError( source + ": field \"" + path + "\": " + what );
}

//! A short rendering of a JSON value for "got ..." in messages.
inline std::string describe_value( const nlohmann::json& value )
{
    std::string text = value.dump();
    if ( text.size() > 60 )
        text = text.substr( 0, 57 ) + "...";
    return text;
}

//! An interval of admissible numbers with its description for messages.
struct NumberRule
{
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    bool lo_closed = false;
    bool hi_closed = false;
    std::string expected = "a number";

    bool admits( double x ) const
    {
        bool above = lo_closed ? x >= lo : x > lo;
        bool below = hi_closed ? x <= hi : x < hi;
        return above && below;
    }
};

//! Any finite number.
inline NumberRule any_number()
{
    return NumberRule{};
}

//! `x > 0`.
inline NumberRule positive()
{
    return NumberRule{ 0.0, std::numeric_limits<double>::infinity(), false, false,
                       "a positive number" };
}

//! `x >= 0`.
inline NumberRule non_negative()
{
    return NumberRule{ 0.0, std::numeric_limits<double>::infinity(), true, false,
                       "a non-negative number" };
}

//! `x > bound`.
inline NumberRule greater_than( double bound )
{
    return NumberRule{ bound, std::numeric_limits<double>::infinity(), false, false,
                       "a number > " + format_number( bound ) };
}

//! An interval with chosen closedness, described as `(lo, hi]` and so on.
inline NumberRule interval( double lo, double hi, bool lo_closed, bool hi_closed )
{
    std::string text = std::string( "a number in " ) + ( lo_closed ? "[" : "(" ) +
                       format_number( lo ) + ", " + format_number( hi ) + ( hi_closed ? "]" : ")" );
    return NumberRule{ lo, hi, lo_closed, hi_closed, text };
}

//! Tag: an object whose keys are data (a map), not a fixed list.
struct AnyKeys
{};

//! Reads one JSON object whose keys are known in advance.
class ObjectReader
{
  public:
    //! Reads an object whose keys are data; the caller validates each key.
    ObjectReader( const nlohmann::json& object, std::string path, const std::string& source,
                  AnyKeys )
        : _object( object ), _path( std::move( path ) ), _source( source )
    {
        if ( !_object.is_object() )
            throw_field_error( _source, _path,
                               "expected an object, got " + describe_value( _object ) );
    }

    //! `path` is the object's own path ("" for the document root). Throws unless `object` is a
    //! JSON object holding only keys out of `allowed`.
    ObjectReader( const nlohmann::json& object, std::string path, const std::string& source,
                  std::initializer_list<const char*> allowed )
        : _object( object ), _path( std::move( path ) ), _source( source )
    {
        if ( !_object.is_object() )
            throw_field_error( _source, _path,
                               "expected an object, got " + describe_value( _object ) );
        for ( const auto& item : _object.items() )
        {
            bool known = false;
            for ( const char* key : allowed )
                known = known || item.key() == key;
            if ( !known )
            {
                std::string list;
                for ( const char* key : allowed )
                    list += std::string( list.empty() ? "" : ", " ) + key;
                throw_field_error( _source, child_path( item.key() ),
                                   "unknown key (expected one of: " + list + ")" );
            }
        }
    }

    const std::string& path() const { return _path; }
    const nlohmann::json& json() const { return _object; }
    const std::string& source() const { return _source; }

    //! Full path of the member `key`.
    std::string child_path( const std::string& key ) const
    {
        return _path.empty() ? key : _path + "." + key;
    }

    //! Whether `key` is given (present and not null).
    bool has( const std::string& key ) const
    {
        auto it = _object.find( key );
        return it != _object.end() && !it->is_null();
    }

    //! The raw member `key`; throws if missing. `expected` describes it for the message.
    const nlohmann::json& get( const std::string& key, const std::string& expected ) const
    {
        if ( !has( key ) )
            fail( key, "required field missing: expected " + expected );
        return _object.at( key );
    }

    [[noreturn]] void fail( const std::string& key, const std::string& what ) const
    {
        throw_field_error( _source, child_path( key ), what );
    }

    //! Required number obeying `rule`.
    double number( const std::string& key, const NumberRule& rule ) const
    {
        return check_number( get( key, rule.expected ), child_path( key ), rule );
    }

    //! Optional number obeying `rule`, `fallback` when not given.
    double number( const std::string& key, const NumberRule& rule, double fallback ) const
    {
        return has( key ) ? number( key, rule ) : fallback;
    }

    //! Optional integer in `[lo, hi]`.
    int integer( const std::string& key, int lo, int hi, int fallback ) const
    {
        if ( !has( key ) )
            return fallback;
        const nlohmann::json& value = _object.at( key );
        std::string expected =
            "an integer in [" + std::to_string( lo ) + ", " + std::to_string( hi ) + "]";
        bool integral = value.is_number() && std::isfinite( value.get<double>() ) &&
                        std::floor( value.get<double>() ) == value.get<double>();
        if ( !integral || value.get<double>() < lo || value.get<double>() > hi )
            fail( key, "expected " + expected + ", got " + describe_value( value ) );
        return static_cast<int>( value.get<double>() );
    }

    //! Optional boolean.
    bool boolean( const std::string& key, bool fallback ) const
    {
        if ( !has( key ) )
            return fallback;
        const nlohmann::json& value = _object.at( key );
        if ( !value.is_boolean() )
            fail( key, "expected true or false, got " + describe_value( value ) );
        return value.get<bool>();
    }

    //! Required non-empty string.
    std::string string( const std::string& key ) const
    {
        const nlohmann::json& value = get( key, "a non-empty string" );
        if ( !value.is_string() || value.get<std::string>().empty() )
            fail( key, "expected a non-empty string, got " + describe_value( value ) );
        return value.get<std::string>();
    }

    //! Optional non-empty string.
    std::string string( const std::string& key, const std::string& fallback ) const
    {
        return has( key ) ? string( key ) : fallback;
    }

    //! Optional string out of `choices` (a model id), `fallback` when not given.
    std::string choice( const std::string& key, std::initializer_list<const char*> choices,
                        const std::string& fallback ) const
    {
        if ( !has( key ) )
            return fallback;
        const nlohmann::json& value = _object.at( key );
        std::string list;
        bool found = false;
        for ( const char* option : choices )
        {
            list += std::string( list.empty() ? "" : " | " ) + "\"" + option + "\"";
            found = found || ( value.is_string() && value.get<std::string>() == option );
        }
        if ( !found )
            fail( key, "expected one of " + list + ", got " + describe_value( value ) );
        return value.get<std::string>();
    }

    //! Required array of exactly `length` numbers, each obeying `rule`.
    std::vector<double> vector( const std::string& key, std::size_t length,
                                const NumberRule& rule = any_number() ) const
    {
        std::string expected = "an array of " + std::to_string( length ) + " numbers";
        const nlohmann::json& value = get( key, expected );
        if ( !value.is_array() || value.size() != length )
            fail( key, "expected " + expected + ", got " + describe_value( value ) );
        std::vector<double> result( length );
        for ( std::size_t i = 0; i < length; ++i )
            result[i] =
                check_number( value[i], child_path( key ) + "[" + std::to_string( i ) + "]", rule );
        return result;
    }

    //! Optional vector, `fallback` when not given.
    std::vector<double> vector( const std::string& key, std::size_t length, const NumberRule& rule,
                                const std::vector<double>& fallback ) const
    {
        return has( key ) ? vector( key, length, rule ) : fallback;
    }

    //! Required array (any length, elements unchecked).
    const nlohmann::json& array( const std::string& key ) const
    {
        const nlohmann::json& value = get( key, "an array" );
        if ( !value.is_array() )
            fail( key, "expected an array, got " + describe_value( value ) );
        return value;
    }

  private:
    double check_number( const nlohmann::json& value, const std::string& path,
                         const NumberRule& rule ) const
    {
        // Strings are never numbers here, and the parser turns overflowing literals
        // (1e999) into infinities: both are rejected.
        if ( !value.is_number() )
            throw_field_error( _source, path,
                               "expected " + rule.expected + ", got " + describe_value( value ) );
        if ( !std::isfinite( value.get<double>() ) )
            throw_field_error( _source, path,
                               "expected " + rule.expected +
                                   ", got a non-finite number (out of range)" );
        double x = value.get<double>();
        if ( !rule.admits( x ) )
            throw_field_error( _source, path,
                               "expected " + rule.expected + ", got " + format_number( x ) );
        return x;
    }

    const nlohmann::json& _object;
    std::string _path;
    std::string _source;
};

} // namespace scene
} // namespace pfsph
