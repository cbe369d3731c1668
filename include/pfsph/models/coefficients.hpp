#pragma once
//! \file coefficients.hpp
//! The symmetric interaction coefficient matrix c_ab over all phases, fluids and solids
//! (paper Section 4.1). One mechanism gives cohesion (c_aa: surface tension), interfacial
//! forces between fluids (c_ab) and adhesion to solids (c_aw).

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace pfsph
{

//! A validated, symmetric, non-negative phases x phases matrix (host side).
class CoefficientMatrix
{
  public:
    CoefficientMatrix() = default;

    //! All zero.
    explicit CoefficientMatrix( int phases )
        : _phases( phases ), _c( static_cast<std::size_t>( phases ) * phases, 0.0 )
    {
        if ( phases <= 0 )
            throw std::invalid_argument( "pfsph::CoefficientMatrix: need at least one phase" );
    }

    //! From a row-major list of phases*phases values; throws on wrong size, asymmetry,
    //! negative or non-finite entries, naming the offending entry.
    CoefficientMatrix( int phases, const std::vector<double>& values ) : CoefficientMatrix( phases )
    {
        if ( values.size() != _c.size() )
        {
            std::ostringstream s;
            s << "pfsph::CoefficientMatrix: expected " << phases << "x" << phases << " = "
              << _c.size() << " coefficients, got " << values.size();
            throw std::invalid_argument( s.str() );
        }
        for ( int a = 0; a < phases; ++a )
            for ( int b = 0; b < phases; ++b )
            {
                const double v = values[static_cast<std::size_t>( a ) * phases + b];
                const double w = values[static_cast<std::size_t>( b ) * phases + a];
                if ( !std::isfinite( v ) || v < 0.0 )
                    throw std::invalid_argument(
                        entry_message( a, b, v, "must be finite and >= 0" ) );
                if ( v != w )
                    throw std::invalid_argument( entry_message(
                        a, b, v,
                        "must equal c(" + std::to_string( b ) + "," + std::to_string( a ) +
                            ") = " + std::to_string( w ) + " (the matrix is symmetric)" ) );
            }
        _c = values;
    }

    int phases() const { return _phases; }
    double operator()( int a, int b ) const
    {
        return _c[static_cast<std::size_t>( a ) * _phases + b];
    }
    //! Sets c_ab and c_ba.
    void set( int a, int b, double value )
    {
        if ( a < 0 || b < 0 || a >= _phases || b >= _phases )
            throw std::out_of_range( "pfsph::CoefficientMatrix::set: phase index out of range" );
        if ( !std::isfinite( value ) || value < 0.0 )
            throw std::invalid_argument( entry_message( a, b, value, "must be finite and >= 0" ) );
        _c[static_cast<std::size_t>( a ) * _phases + b] = value;
        _c[static_cast<std::size_t>( b ) * _phases + a] = value;
    }
    bool all_zero() const
    {
        for ( double v : _c )
            if ( v != 0.0 )
                return false;
        return true;
    }

  private:
    static std::string entry_message( int a, int b, double v, const std::string& what )
    {
        std::ostringstream s;
        s << "pfsph::CoefficientMatrix: c(" << a << "," << b << ") = " << v << " " << what;
        return s.str();
    }

    int _phases = 0;
    std::vector<double> _c;
};

} // namespace pfsph
