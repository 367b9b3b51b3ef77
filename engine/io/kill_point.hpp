// Fault injection for the kill campaign (tools/kill_campaign.py): with
// DENSUS_KILL_AT=checkpoint:K (or snapshot:K) the process SIGKILLs itself in the middle of
// its K-th checkpoint write (or snapshot append), with part of the data already on disk:
// the worst moments for a node failure, which a random kill hits only by luck. Unset, it
// costs one comparison per call.
#pragma once

#include <csignal>
#include <cstdlib>
#include <string>

namespace densus {

inline void kill_point(const char* where) {
  struct Target {
    std::string where;
    long count = 0;
  };
  static const Target target = [] {
    Target t;
    const char* env = std::getenv("DENSUS_KILL_AT");
    if (!env) return t;
    const std::string s(env);
    const auto colon = s.find(':');
    t.where = s.substr(0, colon);
    t.count = colon == std::string::npos ? 1 : std::strtol(s.c_str() + colon + 1, nullptr, 10);
    return t;
  }();
  static long seen = 0;
  if (target.count > 0 && target.where == where && ++seen == target.count) std::raise(SIGKILL);
}

}  // namespace densus
