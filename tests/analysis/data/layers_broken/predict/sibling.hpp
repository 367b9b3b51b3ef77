// Fixture of the layering check: predict/ must not include its sibling collapse/.
#pragma once

#include "collapse/relations.hpp"
