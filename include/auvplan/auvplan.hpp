// auvplan: time-optimal path planning for AUVs in time-varying, depth-dependent
// currents. The umbrella header of the public API.
#pragma once

#include "auvplan/diagnose.hpp"
#include "auvplan/error.hpp"
#include "auvplan/export.hpp"
#include "auvplan/field.hpp"
#include "auvplan/geometry.hpp"
#include "auvplan/grid.hpp"
#include "auvplan/guidance.hpp"
#include "auvplan/io.hpp"
#include "auvplan/mission.hpp"
#include "auvplan/option_values.hpp"
#include "auvplan/planner.hpp"
#include "auvplan/profiles.hpp"
#include "auvplan/safe_io.hpp"
#include "auvplan/progress.hpp"
#include "auvplan/scenarios.hpp"
#include "auvplan/refine.hpp"
#include "auvplan/search.hpp"
#include "auvplan/times.hpp"
#include "auvplan/traverse.hpp"
#include "auvplan/version.hpp"
