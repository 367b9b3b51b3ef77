// Fixture of the layering check: includes name their stage.
#pragma once

#include "core/error.hpp"
#include "points.hpp"
