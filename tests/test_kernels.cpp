//! Tests of the numerical building blocks: the smoothing kernels (partition of unity on
//! lattices, normalisation, continuity, compact support, gradient against finite
//! differences, antisymmetry), the small vector type and the symmetric eigen-decomposition
//! (run inside a Kokkos::parallel_for, the device code path the anisotropic filter uses).
//! 2D and 3D, double and float.

#include "test_support.hpp"

#include <pfsph/core/eigen.hpp>
#include <pfsph/core/vec.hpp>
#include <pfsph/kernels/cubic_spline.hpp>
#include <pfsph/kernels/wendland.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace
{

using pfsph_test::tolerance;

// ---------------------------------------------------------------------------------------------
// Kernels
// ---------------------------------------------------------------------------------------------

template <int Dim, class Scalar, template <int, class> class Kernel>
struct KernelCase
{
    static constexpr int dim = Dim;
    using scalar_type = Scalar;
    using kernel_type = Kernel<Dim, Scalar>;
    using vec_type = pfsph::Vec<Dim, Scalar>;
};

struct KernelCaseNames
{
    template <class T>
    static std::string GetName( int )
    {
        return std::string( T::kernel_type::name ) + "_" + pfsph_test::CaseNames::GetName<T>( 0 );
    }
};

template <class T>
class KernelTest : public ::testing::Test
{};

using KernelCases = ::testing::Types<
    KernelCase<2, double, pfsph::CubicSpline>, KernelCase<3, double, pfsph::CubicSpline>,
    KernelCase<2, float, pfsph::CubicSpline>, KernelCase<3, float, pfsph::CubicSpline>,
    KernelCase<2, double, pfsph::WendlandC2>, KernelCase<3, double, pfsph::WendlandC2>,
    KernelCase<2, float, pfsph::WendlandC2>, KernelCase<3, float, pfsph::WendlandC2>>;
TYPED_TEST_SUITE( KernelTest, KernelCases, KernelCaseNames );

template <class Kernel>
constexpr bool is_cubic =
    std::is_same<Kernel, pfsph::CubicSpline<Kernel::dim, typename Kernel::scalar_type>>::value;

//! sum_j dx^Dim W(x0 - x_j) over the infinite lattice dx Z^Dim (all points within reach).
template <int Dim, class Kernel>
double lattice_sum( const Kernel& w, double dx, const double ( &x0 )[3] )
{
    using Scalar = typename Kernel::scalar_type;
    const int reach = static_cast<int>( double( w.h ) / dx ) + 2;
    const int kz = Dim == 3 ? reach : 0;
    double sum = 0;
    for ( int a = -reach; a <= reach; ++a )
        for ( int b = -reach; b <= reach; ++b )
            for ( int c = -kz; c <= kz; ++c )
            {
                pfsph::Vec<Dim, Scalar> d = pfsph_test::make_vec<Dim, Scalar>(
                    x0[0] - a * dx, x0[1] - b * dx, Dim == 3 ? x0[2] - c * dx : 0.0 );
                sum += double( w.value( pfsph::norm( d ) ) );
            }
    return sum * std::pow( dx, Dim );
}

// Partition of unity: sum_j V_j W(x - x_j) = 1 on a lattice of spacing dx, V_j = dx^Dim, at the
// lattice points and at random points between them, for several support factors h/dx. Neither
// kernel is exact on a lattice. Measured worst cases over 5000 points (double):
//   h/dx          2        2.5      3        4
//   cubic 2D   3.9e-3   2.7e-3   3.8e-3   8.8e-5
//   cubic 3D   2.1e-3   5.2e-3   1.8e-3   8.4e-5
//   Wendland   3.8e-2   1.4e-2   5.1e-3   1.2e-3   (2D; 3D slightly smaller)
// The bounds below are these rounded up; the solver normalises the lattice sum away
// (V0 = 1 / sum W), so this is a property of the kernels, not of the solver.
TYPED_TEST( KernelTest, PartitionOfUnityOnLattices )
{
    using Scalar = typename TypeParam::scalar_type;
    using Kernel = typename TypeParam::kernel_type;
    constexpr int Dim = TypeParam::dim;
    const double dx = 0.01;
    struct Bound
    {
        double factor, cubic, wendland;
    };
    const Bound bounds[] = {
        { 2.0, 5e-3, 5e-2 }, { 2.5, 7e-3, 2e-2 }, { 3.0, 5e-3, 7e-3 }, { 4.0, 1.5e-4, 2e-3 } };
    std::mt19937 rng( 7 );
    std::uniform_real_distribution<double> u( 0.0, dx );
    double first_worst = 0, last_worst = 0;
    for ( const Bound& b : bounds )
    {
        const Kernel w = Kernel::with_support( Scalar( b.factor * dx ) );
        const double bound = is_cubic<Kernel> ? b.cubic : b.wendland;
        double worst = 0;
        for ( int t = 0; t < 100; ++t )
        {
            double x0[3] = { 0, 0, 0 };
            if ( t > 0 )
                x0[0] = u( rng ), x0[1] = u( rng ), x0[2] = u( rng );
            const double sum = lattice_sum<Dim>( w, dx, x0 );
            worst = std::max( worst, std::fabs( sum - 1.0 ) );
            EXPECT_NEAR( sum, 1.0, bound ) << "h/dx = " << b.factor << " at (" << x0[0] << ", "
                                           << x0[1] << ", " << x0[2] << ")";
        }
        if ( b.factor == 2.0 )
            first_worst = worst;
        last_worst = worst;
    }
    // More neighbours, better partition of unity.
    EXPECT_LT( last_worst, first_worst );
}

// Normalisation: the radial integral of W over its support is 1 (composite Simpson on
// [0, h/2] and [h/2, h], so the cubic spline's break point is a node).
TYPED_TEST( KernelTest, IntegratesToOne )
{
    using Scalar = typename TypeParam::scalar_type;
    using Kernel = typename TypeParam::kernel_type;
    constexpr int Dim = TypeParam::dim;
    for ( const double h : { 0.02, 1.0, 3.5 } )
    {
        const Kernel w = Kernel::with_support( Scalar( h ) );
        auto f = [&]( double r ) {
            const double shell =
                Dim == 2 ? 2.0 * pfsph::pi<double> * r : 4.0 * pfsph::pi<double> * r * r;
            return shell * double( w.value( Scalar( r ) ) );
        };
        double integral = 0;
        const int n = 2000; // intervals per half, even
        for ( int half = 0; half < 2; ++half )
        {
            const double a = half * 0.5 * h;
            const double step = 0.5 * h / n;
            double s = f( a ) + f( a + 0.5 * h );
            for ( int k = 1; k < n; ++k )
                s += ( k % 2 ? 4.0 : 2.0 ) * f( a + k * step );
            integral += s * step / 3.0;
        }
        EXPECT_NEAR( integral, 1.0, tolerance<Scalar>( 1e-10, 2e-5 ) ) << "h = " << h;
    }
}

// W and dW/dr are continuous everywhere (in particular at the cubic spline's break point
// q = 1/2 and at the support radius q = 1) and vanish for r >= h: Lipschitz bounds with the
// kernels' derivative maxima (|W'| <= 2.2 sigma/h, |W''| <= 20 sigma/h^2 for both).
TYPED_TEST( KernelTest, ContinuousAndCompactlySupported )
{
    using Scalar = typename TypeParam::scalar_type;
    using Kernel = typename TypeParam::kernel_type;
    const double h = 0.04;
    const Kernel w = Kernel::with_support( Scalar( h ) );
    const double sigma = double( w.sigma );
    const double eps = std::numeric_limits<Scalar>::epsilon();
    const double delta = tolerance<Scalar>( 1e-9, 1e-4 ) * h;
    auto check_at = [&]( double r ) {
        const Scalar a = Scalar( r - delta ), b = Scalar( r + delta );
        const double gap = double( b ) - double( a );
        const double dw = std::fabs( double( w.value( b ) ) - double( w.value( a ) ) );
        const double dd = std::fabs( double( w.derivative( b ) ) - double( w.derivative( a ) ) );
        EXPECT_LE( dw, 2.2 * sigma / h * gap + 16 * eps * sigma ) << "W jumps at q = " << r / h;
        EXPECT_LE( dd, 20 * sigma / ( h * h ) * gap + 16 * eps * sigma / h )
            << "dW/dr jumps at q = " << r / h;
    };
    check_at( 0.5 * h );
    check_at( h );
    for ( int k = 1; k < 400; ++k )
        check_at( k * 1.25 * h / 400 );

    // Both branches of the cubic spline give W = sigma/4 and dW/dr = -1.5 sigma/h at q = 1/2.
    if ( is_cubic<Kernel> )
    {
        EXPECT_NEAR( double( w.value( Scalar( 0.5 * h ) ) ), 0.25 * sigma, 8 * eps * sigma );
        EXPECT_NEAR( double( w.derivative( Scalar( 0.5 * h ) ) ), -1.5 * sigma / h,
                     8 * eps * sigma / h );
    }
    EXPECT_EQ( double( w.value( Scalar( 0 ) ) ), sigma * 1.0 );
    EXPECT_EQ( double( w.derivative( Scalar( 0 ) ) ), 0.0 );
    for ( const double q : { 1.0, 1.0 + 1e-6, 1.5, 10.0, 1e30 } )
    {
        const Scalar r = Scalar( q * h );
        EXPECT_EQ( w.value( r ), Scalar( 0 ) ) << "q = " << q;
        EXPECT_EQ( w.derivative( r ), Scalar( 0 ) ) << "q = " << q;
    }
    // Values just inside the support are tiny and positive (no sign error near q = 1).
    const Scalar inside = Scalar( h * ( 1 - 1e-3 ) );
    EXPECT_GT( w.value( inside ), Scalar( 0 ) );
    EXPECT_LT( double( w.value( inside ) ), 1e-7 * sigma );
    EXPECT_LE( w.derivative( inside ), Scalar( 0 ) );
}

// grad W against central differences of W(|x|) at random points of the support, zero at
// r = 0 and outside; antisymmetric: grad W(x_ij) = -grad W(x_ji), bit for bit.
TYPED_TEST( KernelTest, GradientMatchesFiniteDifferencesAndIsAntisymmetric )
{
    using Scalar = typename TypeParam::scalar_type;
    using Kernel = typename TypeParam::kernel_type;
    using vec_type = typename TypeParam::vec_type;
    constexpr int Dim = TypeParam::dim;
    const double h = 0.05;
    const Kernel w = Kernel::with_support( Scalar( h ) );
    const double scale = double( w.sigma ) / h;
    const double e = tolerance<Scalar>( 1e-5, 3e-3 ) * h;
    const double tol = tolerance<Scalar>( 1e-7, 1e-3 ) * scale;
    std::mt19937 rng( 11 );
    std::uniform_real_distribution<double> u( -h, h );
    int tested = 0;
    while ( tested < 300 )
    {
        vec_type x = pfsph_test::make_vec<Dim, Scalar>( u( rng ), u( rng ), u( rng ) );
        const Scalar r = pfsph::norm( x );
        if ( double( r ) < 0.02 * h || std::fabs( double( r ) - h ) < 4 * e || double( r ) > h )
            continue;
        ++tested;
        const vec_type g = w.gradient( x, r );
        for ( int d = 0; d < Dim; ++d )
        {
            vec_type xp = x, xm = x;
            xp[d] = Scalar( double( x[d] ) + e );
            xm[d] = Scalar( double( x[d] ) - e );
            const double fd = ( double( w.value( pfsph::norm( xp ) ) ) -
                                double( w.value( pfsph::norm( xm ) ) ) ) /
                              ( double( xp[d] ) - double( xm[d] ) );
            EXPECT_NEAR( double( g[d] ), fd, tol ) << "component " << d << " at q = " << r / h;
        }
        // W decreases outwards: the gradient points towards the other particle.
        EXPECT_LE( double( pfsph::dot( g, x ) ), 0.0 );
        const vec_type g_back = w.gradient( -x, r );
        for ( int d = 0; d < Dim; ++d )
            EXPECT_EQ( g_back[d], -g[d] );
    }
    const vec_type zero = vec_type::zero();
    const vec_type g0 = w.gradient( zero, Scalar( 0 ) );
    vec_type far = zero;
    far[0] = Scalar( 1.5 * h );
    const vec_type g_far = w.gradient( far, Scalar( 1.5 * h ) );
    for ( int d = 0; d < Dim; ++d )
    {
        EXPECT_EQ( g0[d], Scalar( 0 ) );
        EXPECT_EQ( g_far[d], Scalar( 0 ) );
    }
}

// ---------------------------------------------------------------------------------------------
// Small vectors and matrices
// ---------------------------------------------------------------------------------------------

template <class T>
class AlgebraTest : public ::testing::Test
{};

using AlgebraCases = ::testing::Types<pfsph_test::Case2d, pfsph_test::Case3d, pfsph_test::Case2f,
                                      pfsph_test::Case3f>;
TYPED_TEST_SUITE( AlgebraTest, AlgebraCases, pfsph_test::CaseNames );

TYPED_TEST( AlgebraTest, VectorArithmetic )
{
    using Scalar = typename TypeParam::scalar_type;
    constexpr int Dim = TypeParam::dim;
    using vec_type = pfsph::Vec<Dim, Scalar>;
    using mat_type = pfsph::Mat<Dim, Scalar>;
    static_assert( std::is_trivially_copyable<vec_type>::value, "Vec must be a value type" );
    static_assert( std::is_trivially_copyable<mat_type>::value, "Mat must be a value type" );
    static_assert( sizeof( vec_type ) == Dim * sizeof( Scalar ), "Vec holds exactly Dim scalars" );

    const vec_type a = pfsph_test::make_vec<Dim, Scalar>( 1, 2, 3 );
    const vec_type b = pfsph_test::make_vec<Dim, Scalar>( -4, 0.5, 2 );
    const double a2 = Dim == 3 ? 14 : 5;
    const double ab = Dim == 3 ? -4 + 1 + 6 : -4 + 1;
    EXPECT_EQ( double( pfsph::dot( a, b ) ), ab );
    EXPECT_EQ( double( pfsph::squared_norm( a ) ), a2 );
    EXPECT_NEAR( double( pfsph::norm( a ) ), std::sqrt( a2 ), tolerance<Scalar>( 1e-15, 1e-6 ) );
    const vec_type s = a + b, m = a - b, n = -a, k = Scalar( 2 ) * a, k2 = a * Scalar( 2 );
    for ( int d = 0; d < Dim; ++d )
    {
        EXPECT_EQ( s[d], a[d] + b[d] );
        EXPECT_EQ( m[d], a[d] - b[d] );
        EXPECT_EQ( n[d], -a[d] );
        EXPECT_EQ( k[d], 2 * a[d] );
        EXPECT_EQ( k2[d], k[d] );
        EXPECT_EQ( vec_type::zero()[d], Scalar( 0 ) );
    }
    vec_type c = a;
    c += b;
    c -= b;
    c *= Scalar( 3 );
    for ( int d = 0; d < Dim; ++d )
        EXPECT_EQ( c[d], 3 * a[d] );

    // Mat: identity, outer products, matrix-vector product, scaling.
    mat_type mm = mat_type::identity();
    const vec_type ia = mm * a;
    for ( int d = 0; d < Dim; ++d )
        EXPECT_EQ( ia[d], a[d] );
    mm = mat_type::zero();
    mm.add_outer( a, b, Scalar( 2 ) ); // 2 a b^T
    mm *= Scalar( 0.5 );               // a b^T
    for ( int r = 0; r < Dim; ++r )
        for ( int col = 0; col < Dim; ++col )
            EXPECT_EQ( mm( r, col ), a[r] * b[col] );
    const vec_type y = mm * b; // a (b . b)
    const double bb = double( pfsph::squared_norm( b ) );
    for ( int d = 0; d < Dim; ++d )
        EXPECT_NEAR( double( y[d] ), double( a[d] ) * bb, tolerance<Scalar>( 1e-14, 1e-5 ) * bb );
}

// ---------------------------------------------------------------------------------------------
// Symmetric eigen-decomposition, inside a parallel_for
// ---------------------------------------------------------------------------------------------

//! One test matrix and, where known, its eigenvalues (sorted descending).
template <int Dim>
struct EigenProblem
{
    double a[Dim][Dim];
    double values[Dim];
    bool values_known;
    const char* what;
};

//! A random orthogonal matrix (Gram-Schmidt of a random matrix), columns orthonormal.
template <int Dim>
void random_rotation( std::mt19937& rng, double ( &q )[Dim][Dim] )
{
    std::normal_distribution<double> g( 0.0, 1.0 );
    for ( int c = 0; c < Dim; ++c )
    {
        double v[Dim];
        for ( int r = 0; r < Dim; ++r )
            v[r] = g( rng );
        for ( int p = 0; p < c; ++p )
        {
            double proj = 0;
            for ( int r = 0; r < Dim; ++r )
                proj += v[r] * q[r][p];
            for ( int r = 0; r < Dim; ++r )
                v[r] -= proj * q[r][p];
        }
        double n = 0;
        for ( int r = 0; r < Dim; ++r )
            n += v[r] * v[r];
        n = std::sqrt( n );
        for ( int r = 0; r < Dim; ++r )
            q[r][c] = v[r] / n;
    }
}

//! Q diag(values) Q^T with a random Q; values given in any order.
template <int Dim>
EigenProblem<Dim> with_spectrum( std::mt19937& rng, std::vector<double> values, const char* what )
{
    values.resize( Dim ); // 2D problems use the first two of three listed values
    EigenProblem<Dim> p{};
    double q[Dim][Dim];
    random_rotation<Dim>( rng, q );
    for ( int r = 0; r < Dim; ++r )
        for ( int c = 0; c < Dim; ++c )
        {
            double s = 0;
            for ( int k = 0; k < Dim; ++k )
                s += q[r][k] * values[k] * q[c][k];
            p.a[r][c] = s;
        }
    for ( int r = 0; r < Dim; ++r ) // exactly symmetric
        for ( int c = r + 1; c < Dim; ++c )
            p.a[c][r] = p.a[r][c];
    std::sort( values.begin(), values.end(), std::greater<double>() );
    for ( int d = 0; d < Dim; ++d )
        p.values[d] = values[d];
    p.values_known = true;
    p.what = what;
    return p;
}

template <int Dim>
EigenProblem<Dim> diagonal( std::vector<double> values, const char* what )
{
    values.resize( Dim );
    EigenProblem<Dim> p{};
    for ( int d = 0; d < Dim; ++d )
        p.a[d][d] = values[d];
    std::sort( values.begin(), values.end(), std::greater<double>() );
    for ( int d = 0; d < Dim; ++d )
        p.values[d] = values[d];
    p.values_known = true;
    p.what = what;
    return p;
}

template <int Dim>
std::vector<EigenProblem<Dim>> eigen_problems()
{
    std::mt19937 rng( 2024 + Dim );
    std::vector<EigenProblem<Dim>> problems;
    const std::vector<double> ones( Dim, 1.0 ), zeros( Dim, 0.0 );
    problems.push_back( diagonal<Dim>( ones, "identity" ) );
    problems.push_back( diagonal<Dim>( zeros, "zero" ) );
    problems.push_back( diagonal<Dim>( { 1, 3, 2 }, "diagonal, unsorted" ) );
    problems.push_back( diagonal<Dim>( { -1, 5, 0 }, "diagonal, indefinite" ) );
    problems.push_back( diagonal<Dim>( { 2e-6, 3e-6, 1e-6 }, "diagonal, covariance scale" ) );
    problems.push_back( with_spectrum<Dim>( rng, { 2, 2, -1 }, "repeated largest" ) );
    problems.push_back( with_spectrum<Dim>( rng, { 3, 1, 1 }, "repeated smallest" ) );
    problems.push_back( with_spectrum<Dim>( rng, { 1, 1 + 1e-9, 0.5 }, "nearly repeated" ) );
    problems.push_back( with_spectrum<Dim>( rng, { 4, 4, 4 }, "rotated multiple of I" ) );
    problems.push_back( with_spectrum<Dim>( rng, { 1, 0, 0 }, "rank one (one neighbour)" ) );
    problems.push_back( with_spectrum<Dim>( rng, { 1e3, 1, 1e-3 }, "wide spread" ) );
    problems.push_back( with_spectrum<Dim>( rng, { -1, -2, -3 }, "negative definite" ) );
    std::uniform_real_distribution<double> u( -1.0, 1.0 ), e( -6.0, 3.0 );
    for ( int t = 0; t < 200; ++t )
    {
        std::vector<double> values( Dim );
        for ( double& v : values )
            v = u( rng ) * std::pow( 10.0, e( rng ) );
        problems.push_back( with_spectrum<Dim>( rng, values, "random spectrum" ) );
    }
    for ( int t = 0; t < 200; ++t )
    {
        EigenProblem<Dim> p{};
        const double scale = std::pow( 10.0, e( rng ) );
        for ( int r = 0; r < Dim; ++r )
            for ( int c = r; c < Dim; ++c )
                p.a[r][c] = p.a[c][r] = scale * u( rng );
        p.values_known = false;
        p.what = "random symmetric";
        problems.push_back( p );
    }
    return problems;
}

// The decomposition reconstructs the matrix (A = V diag(s) V^T), the eigenvectors are
// orthonormal, the eigenvalues are sorted descending and match the known spectrum; every
// decomposition runs in a Kokkos::parallel_for on the default execution space. Errors are
// relative to the Frobenius norm of A (exact zero for the zero matrix).
// The kernel lives in a free function: CUDA forbids extended device lambdas inside the
// (private) TestBody of a GoogleTest test.
template <int Dim, class Scalar>
void check_symmetric_eigen_in_kernels()
{
    using mat_type = pfsph::Mat<Dim, Scalar>;
    using exec = Kokkos::DefaultExecutionSpace;
    const auto problems = eigen_problems<Dim>();
    const int n = static_cast<int>( problems.size() );

    Kokkos::View<mat_type*, Kokkos::LayoutRight, exec::memory_space> a( "eigen::a", n );
    Kokkos::View<double* [5], Kokkos::LayoutRight, exec::memory_space> result( "eigen::result", n );
    Kokkos::View<double* [Dim], Kokkos::LayoutRight, exec::memory_space> values( "eigen::values",
                                                                                 n );
    {
        auto ah = Kokkos::create_mirror_view( a );
        for ( int i = 0; i < n; ++i )
            for ( int r = 0; r < Dim; ++r )
                for ( int c = 0; c < Dim; ++c )
                    ah( i ).a[r][c] = Scalar( problems[i].a[r][c] );
        Kokkos::deep_copy( a, ah );
    }
    Kokkos::parallel_for(
        "test::symmetric_eigen", Kokkos::RangePolicy<exec>( 0, n ), KOKKOS_LAMBDA( const int i ) {
            const mat_type m = a( i );
            const pfsph::SymmetricEigen<Dim, Scalar> e = pfsph::symmetric_eigen( m );
            double recon = 0, ortho = 0, fro = 0;
            bool sorted = true, finite = true;
            for ( int r = 0; r < Dim; ++r )
                for ( int c = 0; c < Dim; ++c )
                {
                    double s = 0, g = 0;
                    for ( int k = 0; k < Dim; ++k )
                    {
                        s += double( e.vectors( r, k ) ) * double( e.values[k] ) *
                             double( e.vectors( c, k ) );
                        g += double( e.vectors( k, r ) ) * double( e.vectors( k, c ) );
                    }
                    const double dr = s - double( m( r, c ) );
                    const double dg = g - ( r == c ? 1.0 : 0.0 );
                    recon = dr * dr > recon ? dr * dr : recon;
                    ortho = dg * dg > ortho ? dg * dg : ortho;
                    fro += double( m( r, c ) ) * double( m( r, c ) );
                    finite = finite && pfsph::is_finite( e.vectors( r, c ) );
                }
            for ( int d = 0; d < Dim; ++d )
            {
                values( i, d ) = double( e.values[d] );
                finite = finite && pfsph::is_finite( e.values[d] );
                if ( d > 0 && e.values[d] > e.values[d - 1] )
                    sorted = false;
            }
            result( i, 0 ) = pfsph::kmath::sqrt( recon );
            result( i, 1 ) = pfsph::kmath::sqrt( ortho );
            result( i, 2 ) = pfsph::kmath::sqrt( fro );
            result( i, 3 ) = sorted ? 1.0 : 0.0;
            result( i, 4 ) = finite ? 1.0 : 0.0;
        } );
    const auto rh = pfsph_test::host_copy( result );
    const auto vh = pfsph_test::host_copy( values );
    const double tol = tolerance<Scalar>( 1e-13, 2e-6 );
    for ( int i = 0; i < n; ++i )
    {
        const auto& p = problems[i];
        const double fro = rh( i, 2 );
        SCOPED_TRACE( std::string( p.what ) + " #" + std::to_string( i ) );
        EXPECT_EQ( rh( i, 4 ), 1.0 ) << "non-finite eigen-decomposition";
        EXPECT_EQ( rh( i, 3 ), 1.0 ) << "eigenvalues not sorted descending";
        EXPECT_LE( rh( i, 0 ), tol * fro ) << "A != V diag(s) V^T";
        EXPECT_LE( rh( i, 1 ), tol ) << "V not orthonormal";
        if ( p.values_known )
        {
            // The input was rounded to Scalar: the spectrum moves by up to eps * |A|.
            for ( int d = 0; d < Dim; ++d )
                EXPECT_NEAR( vh( i, d ), p.values[d], tol * fro ) << "eigenvalue " << d;
        }
    }
}

// Host and kernel give the same result (one source for both), and the asymmetric part of the
// input is ignored.

TYPED_TEST( AlgebraTest, SymmetricEigenInKernels )
{
    check_symmetric_eigen_in_kernels<TypeParam::dim, typename TypeParam::scalar_type>();
}

TYPED_TEST( AlgebraTest, SymmetricEigenUsesSymmetricPart )
{
    using Scalar = typename TypeParam::scalar_type;
    constexpr int Dim = TypeParam::dim;
    using mat_type = pfsph::Mat<Dim, Scalar>;
    mat_type m = mat_type::zero(), sym = mat_type::zero();
    std::mt19937 rng( 5 );
    std::uniform_real_distribution<double> u( -1.0, 1.0 );
    for ( int r = 0; r < Dim; ++r )
        for ( int c = r; c < Dim; ++c )
        {
            const Scalar s = Scalar( u( rng ) ), k = Scalar( u( rng ) );
            sym( r, c ) = sym( c, r ) = s;
            m( r, c ) = r == c ? s : s + k;
            m( c, r ) = r == c ? s : s - k;
        }
    const auto e = pfsph::symmetric_eigen( m );
    const auto f = pfsph::symmetric_eigen( sym );
    for ( int d = 0; d < Dim; ++d )
        EXPECT_NEAR( double( e.values[d] ), double( f.values[d] ),
                     tolerance<Scalar>( 1e-14, 1e-6 ) );
}

} // namespace
