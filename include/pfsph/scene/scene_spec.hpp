#pragma once

//! \file scene_spec.hpp
//! The host-side description of a scene, as read from a scene file (scene_loader.hpp).
//!
//! Plain data only: no templates, no Kokkos. Every model choice is kept as the validated string
//! id of the scene file; the runner turns these ids into template arguments once, in one flat
//! `switch`, so the library core never sees them. All quantities are SI units.
//!
//! Conventions shared by every field:
//! - a point or vector has exactly `dim` components;
//! - the last axis is "up" (y in 2D, z in 3D): `open_top` of a container refers to it;
//! - `h = support_factor * particle_spacing` is the SPH support radius (the symbol `h` of the
//!   whole library), and `k * h` the enlarged radius of the interaction force.

#include "pfsph/scene/emitter.hpp"

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace pfsph
{

//! A scene file that cannot be used. The message names the file, the JSON field path (for
//! example `fluid_blocks[1].box.max[0]`) and what was expected.
class SceneError : public std::runtime_error
{
  public:
    using std::runtime_error::runtime_error;
};

//! An axis-aligned box `[min, max]`, `dim` components each, `max > min` componentwise.
struct BoxSpec
{
    std::vector<double> min;
    std::vector<double> max;
};

//! A prescribed motion of a solid phase (pfsph::SolidMotion): `"id": "linear"` (from rest at
//! `start`, accelerating over `ramp` s to `velocity`, stopping after `distance` m),
//! `"id": "oscillation"` (`amplitude` sin(2 pi (t - start) / `period`), the amplitude growing
//! from 0 over `ramp` s), `"id": "rotation"` (about `axis` through `pivot`, spinning up over
//! `ramp` s to `angular_velocity`, stopping after `angle` rad) or `"id": "rocking"` (the angle
//! `angle` sin(2 pi (t - start) / `period`) about `axis` through `pivot`, ramped as an
//! oscillation: a flap wave maker).
struct MotionSpec
{
    std::string id;                //!< "linear" | "oscillation" | "rotation" | "rocking"
    double start = 0.0;            //!< s
    std::vector<double> velocity;  //!< linear, m/s (dim components)
    double ramp = 0.0;             //!< s
    double distance = 0.0;         //!< linear, m; infinity when the key is absent
    std::vector<double> amplitude; //!< oscillation, m (dim components)
    double period = 0.0;           //!< oscillation and rocking, s
    std::vector<double> pivot;     //!< rotation and rocking, m (dim components)
    //! rotation and rocking: 3 components (right-hand rule); in 2D [0, 0, 1] (the default,
    //! counter-clockwise) or [0, 0, -1]
    std::vector<double> axis{ 0.0, 0.0, 1.0 };
    double angular_velocity = 0.0; //!< rotation, rad/s
    //! rotation: rad turned before it stops (infinity when the key is absent); rocking: the
    //! amplitude, rad
    double angle = 0.0;
};

//! A solid phase that the fluid moves (pfsph::FloatingBody): a rigid body of `density`, its
//! mass and inertia from its particles (a body filled with particles on the lattice), starting
//! at `velocity` and `angular_velocity`, with Coulomb `friction` in its contacts.
struct FloatingSpec
{
    double density = 0.0;                 //!< kg/m^dim of the body's material, > 0
    double friction = 0.0;                //!< Coulomb coefficient against other solids, >= 0
    std::vector<double> velocity;         //!< m/s, dim components (default zero)
    std::vector<double> angular_velocity; //!< rad/s, 3 components (2D: [0, 0, w]; default zero)
};

//! One phase (material). Phases are referred to by index into `SceneSpec::phases`.
struct PhaseSpec
{
    std::string name;                 //!< unique; letters, digits and '_' only
    std::string kind;                 //!< "fluid" | "solid"
    double rest_density = 0.0;        //!< kg/m^dim; > 0 for fluids; 0 for a solid that gives none
    std::optional<MotionSpec> motion; //!< solids only: moved by a prescribed motion
    std::optional<FloatingSpec> floating; //!< solids only: moved by the fluid (not with motion)

    bool is_fluid() const { return kind == "fluid"; }
};

//! Time integration: adaptive CFL step in [dt_min, dt_max] unless a fixed `dt` is requested.
struct TimeSpec
{
    double end = 0.0;               //!< simulated time, > 0
    double cfl = 0.4;               //!< Courant number, in (0, 1]
    double dt_max = 1e-3;           //!< upper bound of the adaptive step
    double dt_min = 1e-8;           //!< lower bound of the adaptive step, < dt_max
    double pair_force_safety = 0.4; //!< PcisphConfig::pair_force_safety, in (0, 1]
    std::optional<double> dt;       //!< fixed step request; empty = adaptive
};

//! Pressure solver parameters.
struct SolverSpec
{
    std::string id = "pcisph";       //!< "pcisph"
    double density_tolerance = 0.01; //!< max relative density error, in (0, 1)
    int min_iterations = 2;          //!< 1 <= min_iterations <= max_iterations
    int max_iterations = 50;
    //! Volume of solid particles: "rest" (the fluid's rest volume; walls of several layers on
    //! the fluid lattice, `layers >= support_factor`) | "akinci" (1 / sum of solid kernel
    //! weights; walls of one layer). Every step solves for the pressure from zero (no warm
    //! start: carrying pressures over was measured to pump energy into the fluid).
    std::string solid_volume = "rest";
    //! Wall pressure: "akinci" (the boundary term carries p_i alone) | "extrapolated" (Adami et
    //! al. 2012: p_b from the surrounding fluid plus the hydrostatic head, a symmetric term;
    //! hydrostatic pressure within 0.5% (2D) / 1.1% (3D) of rho g H, docs/SOLVER.md).
    std::string boundary_pressure = "akinci";
    //! Per-particle gradient normalisation gamma_i instead of the lattice constant.
    bool local_gradient_normalisation = false;
    //! Store grad W_ij per pair for the pressure passes (Dim scalars per pair within h;
    //! PcisphConfig::cache_kernel_gradients); false evaluates them in every pass; unset: on
    //! for CPU backends, off for GPUs.
    std::optional<bool> cache_kernel_gradients;
    //! D of the particle shifting after each step, in [0, 1] (0: off; PcisphConfig, see
    //! models/particle_shifting.hpp and docs/PAIRWISE_FORCE.md 6c)
    double particle_shifting = 0.0;
    bool shifting_velocity_correction = false; //!< with shifting: v += grad v . delta r
};

//! Viscosity model.
struct ViscositySpec
{
    std::string id = "none";  //!< "none" | "morris"
    double nu = 0.0;          //!< kinematic viscosity of the fluid, m^2/s, >= 0
    double boundary_nu = 0.0; //!< kinematic viscosity against solid particles, >= 0
    //! the solids' velocity in the wall term (pfsph::WallVelocity): "rigid" | "extrapolated"
    std::string wall_velocity = "rigid";
};

//! Anisotropic filter of the interaction force (paper Section 3.3, Eqs. 7-12).
struct FilterSpec
{
    bool enabled = false;
    double eta = 0.2;   //!< blend towards the anisotropic transform, in [0, 1] (Eq. 11)
    double s_min = 0.5; //!< eigenvalue clamp, in (0, 1] (Eq. 9)
};

//! Pairwise interaction force (paper Section 3, Eqs. 2-6). `force == "none"` when the scene
//! file has no `interaction` block. The coefficient of a pair comes either from
//! `"coefficients": { "water-wall": c }` or from a physical target, designed through
//! models/calibration.hpp for the scene's dimension, force, kernel, spacing, h/dx and k:
//! `"surface_tension": { "water": 0.0728 }` (fluid against void; N/m in 3D, N in 2D),
//! `"interfacial_tension": { "oil-water": 0.03 }` (two fluids with a cohesion), and
//! `"contact_angle": { "water-wall": 60 }` (degrees in (0, 180), the fluid on the solid in
//! void: the setting's measured map where calibration.hpp has one, else Eq. 21; assumes a wall
//! of at least H / dx particle layers on the fluid lattice).
//! A pair set twice is an error.
struct InteractionSpec
{
    std::string force = "none";    //!< "none" | "cosine" | "akinci"
    double k = 1.3867225487012693; //!< enlarged radius factor, > 1; (80/30)^(1/dim) by default
    std::string evaluation = "per_iteration"; //!< "per_iteration" | "once_per_step"
    //! Symmetric matrix over phases, row-major, `phases.size()^2` entries, all >= 0; pairs the
    //! scene file does not name are 0. Read it through `SceneSpec::coefficient( a, b )`.
    std::vector<double> coefficients;
    //! With `surface_tension` or `interfacial_tension` targets: the lambda
    //! ratio (measured / mean field) that designed them and where it came from ("measured":
    //! a table entry for this force, kernel, k and h/dx; "mean_field_ratio": the mean field
    //! times the default setting's ratio, not validated); empty without targets.
    double lambda_ratio = 0.0;
    std::string lambda_source;
    //! With `contact_angle` targets: "measured" (the setting's measured map from adhesion to
    //! angle, calibration.hpp) or "mean_field" (Eq. 21); empty without them.
    std::string contact_angle_source;
    //! gamma of Akinci et al. 2013's curvature force, m/s^2, >= 0 (0: off): a_i = -gamma sum_j
    //! K_ij (n_i - n_j) within each fluid phase (models/surface_area_minimisation.hpp; the
    //! paper's Fig. 1 (e); akinci_gamma( c_aa, H ) = 2 pi H^3 c_aa is Akinci's choice)
    double surface_area_minimisation = 0.0;
    FilterSpec filter;
};

//! A block of fluid particles: exactly one shape, `box` or `sphere` (a disc in 2D).
struct FluidBlockSpec
{
    int phase = -1;               //!< index into `SceneSpec::phases`, a fluid phase
    std::string shape;            //!< "box" | "sphere"
    BoxSpec box;                  //!< shape "box"
    std::vector<double> center;   //!< shape "sphere"
    double radius = 0.0;          //!< shape "sphere", > 0
    std::vector<double> velocity; //!< initial velocity, `dim` components (zeros by default)
};

//! A block of solid (boundary) particles: exactly one shape.
//! - "container": walls of `layers` particle layers around the interior `box`, corners filled,
//!   the top (max of the last axis) left open if `open_top`;
//! - "box": a filled solid box;
//! - "sphere_shell": a shell of thickness `layers * particle_spacing` outside `radius`.
struct SolidBlockSpec
{
    int phase = -1;             //!< index into `SceneSpec::phases`, any phase kind
    std::string shape;          //!< "container" | "box" | "sphere_shell"
    BoxSpec box;                //!< "container" (interior) and "box"
    int layers = 3;             //!< "container" and "sphere_shell", >= 1
    bool open_top = true;       //!< "container"
    std::vector<double> center; //!< "sphere_shell"
    double radius = 0.0;        //!< "sphere_shell", > 0
};

//! A body the runner follows over time: the particles of one or more fluid phases (a bubble:
//! its gas, or the film and gas phases of a bubble in air). diagnostics.csv gets its centre of
//! mass, mean rise velocity, contour size, circularity (2D) / sphericity (3D) and clusters.
struct TrackSpec
{
    std::string name;        //!< column prefix `track_<name>_`; letters, digits and '_' only
    std::vector<int> phases; //!< indices into `SceneSpec::phases`, fluid phases, distinct
};

//! Extra diagnostics. Scene file: `"diagnostics": { "track": [ "gas", { "name": "pair",
//! "phases": ["film", "gas"] } ] }` (a string is a body of that one phase, named after it).
struct DiagnosticsSpec
{
    std::vector<TrackSpec> track;
};

//! One bubble in air (Section 4.2.2): two fluid phases of one rest density.
struct FilmBubbleSpec
{
    int surface_phase = -1;       //!< its outer layer, liquid film fraction a (Eq. 24)
    int interior_phase = -1;      //!< its gas interior
    double liquid_fraction = 0.5; //!< a at the start, in (0, 1]: fixes the liquid volume
};

//! Bubbles in air (paper Section 4.2.2, Eq. 24; pfsph::FilmBubbles): each step the runner
//! relabels every bubble's surface and sets the coefficients between bubble phases from Eq. 24
//! with the uniform film fraction that conserves its liquid volume. Scene file:
//! `"bubbles_in_air": { "coefficients": { "liquid": c_ll, "liquid_gas": c_lg, "gas": c_gg },
//! "bubbles": [ { "surface_phase": "film_a", "interior_phase": "gas_a", "liquid_fraction":
//! 0.5 } ], "between_bubbles": 1.0 }`. Needs an interaction force; `interaction.coefficients`
//! must not name pairs of bubble phases (Eq. 24 sets them). `between_bubbles` (optional, in
//! [0, 1], default 1: the paper) multiplies the coefficients between phases of two different
//! bubbles; 0.5 gives their shared wall the tension of an outer film (bubbles_in_air.hpp).
//! diagnostics.csv gets, per bubble, `film_S_fraction`, `film_S_surface_count`,
//! `film_S_liquid_volume`, `film_S_gas_volume` (S its surface phase).
struct BubblesInAirSpec
{
    bool enabled = false;
    double c_liquid = 0.0;        //!< c_ll, >= 0
    double c_liquid_gas = 0.0;    //!< c_lg, >= 0
    double c_gas = 0.0;           //!< c_gg, >= 0
    double between_bubbles = 1.0; //!< factor on Eq. 24 between two bubbles' phases, [0, 1]
    std::vector<FilmBubbleSpec> bubbles;
};

//! A nozzle that adds fluid particles at run time (pfsph::Emitter, emitter.hpp). Scene file:
//! `"emitters": [ { "phase": "liquid", "position": [...], "direction": [...], "speed": 0.5,
//! "radius": 0.002, "start": 0.0, "stop": 0.1 } ]` (start default 0, stop default time.end),
//! with room reserved by the top-level `"fluid_capacity"` (default: the initial fluid plus
//! every layer the emitters will emit by time.end). When the capacity is full the runner adds
//! what fits, says so once, and reports the particles left out (summary.json `emitters`;
//! diagnostics.csv `emitted`, `not_emitted`). `"modulation": eps, "frequency": f` make a forced
//! jet (nozzle speed `speed (1 + eps sin(2 pi f (t - start)))`, eps in [0, 1)). An emitter of a
//! bubble's phase (bubbles_in_air) may blow bubble material: `"liquid_fraction": a` gives the outer
//! ring of every layer (Emitter::rim_per_layer) the film fraction a, so each layer adds `a rim V0`
//! to the bubble's liquid volume (default 0: gas only, blown into the film).
struct EmitterSpec
{
    int phase = -1;               //!< a fluid phase
    EmitterGeometry geometry;     //!< position inside the domain, direction, speed, radius, times
    double liquid_fraction = 0.0; //!< film fraction of the jet's rim, [0, 1]; bubble phases only
};

//! What the runner writes, and where.
struct OutputSpec
{
    std::string directory; //!< default "out/<name>"
    double interval = 0.0; //!< simulated time between frames, > 0; default end / 100
    bool vtk = true;       //!< VTK XML snapshots with a .pvd series
    bool png = true;       //!< PNG images (default true in 2D, false in 3D: a side view)
    bool csv = true;       //!< diagnostics CSV
    int image_width = 800; //!< PNG width in pixels, in [16, 16384]
    //! an `interaction_energy` column in the CSV: the pair forces' potential energy (0 without
    //! them); off by default (a binning and a pass over the neighbours per output row)
    bool interaction_energy = false;
};

//! A whole scene. Produced and fully validated by `parse_scene` / `load_scene`.
struct SceneSpec
{
    std::string source; //!< where it came from (file name), for messages
    std::string name;
    std::string description;             //!< optional free text
    int dim = 2;                         //!< 2 or 3
    std::string scalar = "double";       //!< "float" | "double"
    BoxSpec domain;                      //!< region the fluid may occupy; solids may lie outside it
    double particle_spacing = 0.0;       //!< dx, > 0
    std::string kernel = "cubic_spline"; //!< "cubic_spline" | "wendland_c2"
    double support_factor = 2.0;         //!< h / dx, > 1
    std::vector<double> gravity;         //!< `dim` components
    TimeSpec time;
    SolverSpec solver;
    ViscositySpec viscosity;
    InteractionSpec interaction;
    std::vector<PhaseSpec> phases;
    std::vector<FluidBlockSpec> fluid_blocks;
    std::vector<SolidBlockSpec> solid_blocks;
    OutputSpec output;
    DiagnosticsSpec diagnostics;
    BubblesInAirSpec bubbles_in_air;
    std::vector<EmitterSpec> emitters;
    long long fluid_capacity = 0; //!< room for fluid particles; 0: automatic (see EmitterSpec)

    //! SPH support radius `h = support_factor * particle_spacing`.
    double support_radius() const { return support_factor * particle_spacing; }

    //! Interaction coefficient `c_ab` of phases `a` and `b` (indices), symmetric.
    double coefficient( int a, int b ) const
    {
        return interaction.coefficients.at( static_cast<std::size_t>( a ) * phases.size() +
                                            static_cast<std::size_t>( b ) );
    }

    //! Index of the phase called `phase_name`, or -1.
    int phase_index( const std::string& phase_name ) const
    {
        for ( std::size_t p = 0; p < phases.size(); ++p )
            if ( phases[p].name == phase_name )
                return static_cast<int>( p );
        return -1;
    }
};

} // namespace pfsph
