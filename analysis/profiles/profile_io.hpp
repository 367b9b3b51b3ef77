// Profile files written by `densus-analyze profiles` (HDF5; layout in docs/ANALYSIS.md) and
// their CSV companions.
#pragma once

#include <string>

#include "profiles/profiles.hpp"

namespace densus::analysis {

void write_profiles_h5(const std::string& filename, const ProfileResult& r,
                       const ProfileRunInfo& info);
void write_profiles_csv(const std::string& filename, const ProfileResult& r);

// Reads a profile file back; throws InputError when `filename` is not one.
void read_profiles_h5(const std::string& filename, ProfileResult& r, ProfileRunInfo& info);
bool is_profile_file(const std::string& filename);

// The note read_profiles_h5 adds to info.notes when the file has no /@drag_length (older
// profile files); ProfileResult::drag_length is then NaN.
extern const char* const kNoDragLength;

}  // namespace densus::analysis
