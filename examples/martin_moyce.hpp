#pragma once
//! \file martin_moyce.hpp
//! Martin & Moyce (1952), "An experimental study of the collapse of liquid columns on a rigid
//! horizontal plane", Phil. Trans. R. Soc. A 244: the surge front of their a = 2.25 in water
//! column, Z = x_front / a against T = t sqrt(2 g / a) (every Z is a quarter-inch mark divided
//! by 2.25 in). Used by benchmarks/dam_break.cpp and tests/test_validation.cpp. Not part of the
//! library.

#include <cstddef>
#include <utility>
#include <vector>

namespace martin_moyce
{

//! The 13 measured (T, Z) points, T <= 2.98.
inline const std::vector<std::pair<double, double>>& front_table()
{
    static const std::vector<std::pair<double, double>> table = {
        { 0.41, 1.11 }, { 0.84, 1.22 }, { 1.19, 1.44 }, { 1.43, 1.67 }, { 1.63, 1.89 },
        { 1.83, 2.11 }, { 1.98, 2.33 }, { 2.20, 2.56 }, { 2.32, 2.78 }, { 2.51, 3.00 },
        { 2.65, 3.22 }, { 2.83, 3.44 }, { 2.98, 3.67 } };
    return table;
}

//! Z at T by linear interpolation in the table; (T = 0, Z = 1) is prepended, beyond 2.98 the
//! last segment is extrapolated.
inline double front( const double T )
{
    std::vector<std::pair<double, double>> t = front_table();
    t.insert( t.begin(), { 0.0, 1.0 } );
    std::size_t k = 1;
    while ( k + 1 < t.size() && t[k].first < T )
        ++k;
    const auto& a = t[k - 1];
    const auto& b = t[k];
    return a.second + ( b.second - a.second ) * ( T - a.first ) / ( b.first - a.first );
}

} // namespace martin_moyce
