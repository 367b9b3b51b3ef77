// Constants of the model that more than one layer needs: the engine's defaults (contact
// stiffness, bidisperse size ratio), the run-parameter table (params/parameter_table.hpp),
// the Python bindings and, through them, the scene scripts and yade-pkg. They live here, and
// nowhere else, because the analysis reads the table without linking the engine.
#pragma once

namespace densus::model {

// Contact stiffness k_n = k_t (force per overlap, units eta a^2 / t): stiff enough that
// overlaps stay below ~1e-3 a at the stresses of interest (SPEC §1's hard-sphere limit).
inline constexpr double contact_stiffness = 7000.0;
// Small radius a (the length unit) and large / small radius of the bidisperse spheres,
// mixed in equal numbers (SPEC §2).
inline constexpr double radius_small = 1.0;
inline constexpr double size_ratio = 1.4;

}  // namespace densus::model
