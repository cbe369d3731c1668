#pragma once
//! \file pfsph.hpp
//! Umbrella header of the pfsph core (device code; no I/O).

#include <pfsph/core/compat.hpp>
#include <pfsph/core/eigen.hpp>
#include <pfsph/core/vec.hpp>
#include <pfsph/kernels/cubic_spline.hpp>
#include <pfsph/kernels/wendland.hpp>
#include <pfsph/models/anisotropic_filter.hpp>
#include <pfsph/models/coefficients.hpp>
#include <pfsph/models/interaction_force.hpp>
#include <pfsph/models/surface_area_minimisation.hpp>
#include <pfsph/models/surface_detection.hpp>
#include <pfsph/neighbours/cell_grid.hpp>
#include <pfsph/neighbours/neighbour_list.hpp>
#include <pfsph/particles/particles.hpp>
#include <pfsph/solvers/pcisph.hpp>
#include <pfsph/solvers/pcisph_config.hpp>
