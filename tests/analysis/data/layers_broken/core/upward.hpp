// Fixture of the layering check: core/ must not include profiles/.
#pragma once

#include "profiles/profiles.hpp"
