// navcore/navcore.h: the whole public API of the core library.
#pragma once

#include "navcore/eigen.h"
#include "navcore/grid.h"
#include "navcore/scene.h"
#include "navcore/status.h"
#include "navcore/types.h"
#include "navcore/world.h"
