#pragma once
// Everything of dtrrt::core in one include.
#include "dtrrt/core/distance_field.hpp"
#include "dtrrt/core/dtrrt.hpp"
#include "dtrrt/core/dynamics.hpp"
#include "dtrrt/core/edge.hpp"
#include "dtrrt/core/map_loader.hpp"
#include "dtrrt/core/occupancy_grid.hpp"
#include "dtrrt/core/params.hpp"
#include "dtrrt/core/planner.hpp"
#include "dtrrt/core/rrt.hpp"
#include "dtrrt/core/scenario.hpp"
#include "dtrrt/core/types.hpp"
