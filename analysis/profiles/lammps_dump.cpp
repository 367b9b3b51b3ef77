#include "profiles/lammps_dump.hpp"

#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <map>
#include <numeric>
#include <sstream>

#include "core/error.hpp"

namespace densus::analysis {

namespace {

gzFile gz(void* p) { return static_cast<gzFile>(p); }

std::vector<std::string> split(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string t; in >> t;) out.push_back(t);
  return out;
}

bool parse_double(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && errno != ERANGE;
}

bool parse_int(const std::string& s, std::int64_t& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtoll(s.c_str(), &end, 10);
  return end == s.c_str() + s.size() && errno != ERANGE;
}

bool starts_with(const std::string& s, const char* p) { return s.rfind(p, 0) == 0; }

}  // namespace

// Column indices of the quantities the analysis needs, from the `ITEM: ATOMS` header.
struct LammpsDumpReader::Columns {
  int id = -1, radius = -1, diameter = -1;
  std::array<int, 3> x{-1, -1, -1}, v{-1, -1, -1};
  std::array<int, 6> s{-1, -1, -1, -1, -1, -1};
  std::size_t count = 0;
};

bool looks_like_lammps_dump(const std::string& filename) {
  gzFile f = gzopen(filename.c_str(), "rb");
  if (!f) return false;
  char head[7] = {};
  const int n = gzread(f, head, 6);
  gzclose(f);
  return n == 6 && std::strcmp(head, "ITEM: ") == 0;
}

LammpsDumpReader::LammpsDumpReader(const std::string& filename, std::string stress_compute)
    : filename_(filename), stress_compute_(std::move(stress_compute)), buf_(1 << 16) {
  gz_ = gzopen(filename.c_str(), "rb");
  if (!gz_) throw InputError(filename + ": cannot open (" + std::strerror(errno) + ")");
  gzbuffer(gz(gz_), 1 << 18);
}

LammpsDumpReader::~LammpsDumpReader() {
  if (gz_) gzclose(gz(gz_));
}

void LammpsDumpReader::fail(const std::string& what) const {
  throw InputError(filename_ + ":" + std::to_string(line_no_) + ": " + what);
}

bool LammpsDumpReader::getline(std::string& line) {
  line.clear();
  // gzgets stops at the buffer's end: long lines (many columns) come in pieces
  while (gzgets(gz(gz_), buf_.data(), static_cast<int>(buf_.size()))) {
    line += buf_.data();
    if (!line.empty() && line.back() == '\n') {
      line.pop_back();
      if (!line.empty() && line.back() == '\r') line.pop_back();
      ++line_no_;
      return true;
    }
  }
  int err = 0;
  const char* msg = gzerror(gz(gz_), &err);
  if (err != Z_OK && err != Z_STREAM_END) fail(std::string("read error: ") + msg);
  if (line.empty()) return false;
  ++line_no_;  // last line without a newline
  return true;
}

void LammpsDumpReader::read_box(const std::string& header, LammpsBox& box) {
  // "ITEM: BOX BOUNDS [xy xz yz] pp pp pp": bounds lines "lo hi [tilt]"
  const auto words = split(header.substr(std::strlen("ITEM: BOX BOUNDS")));
  box.triclinic = words.size() >= 3 && words[0] == "xy" && words[1] == "xz" && words[2] == "yz";
  const std::size_t first_flag = box.triclinic ? 3 : 0;
  for (std::size_t k = first_flag; k < words.size(); ++k)
    if (words[k] != "pp")
      fail("boundary '" + words[k] +
           "' is not periodic (pp): the profiles assume a fully periodic box");
  std::array<double, 3> lo{}, hi{}, tilt{};
  for (std::size_t k = 0; k < 3; ++k) {
    std::string line;
    if (!getline(line)) fail("file ends inside ITEM: BOX BOUNDS");
    const auto t = split(line);
    if (t.size() != (box.triclinic ? 3u : 2u) || !parse_double(t[0], lo[k]) ||
        !parse_double(t[1], hi[k]) || (box.triclinic && !parse_double(t[2], tilt[k])))
      fail("expected " + std::string(box.triclinic ? "'lo hi tilt'" : "'lo hi'") +
           " bounds, got '" + line + "'");
  }
  const double xy = tilt[0], xz = tilt[1], yz = tilt[2];
  if (xz != 0 || yz != 0)
    fail("box tilt xz = " + std::to_string(xz) + ", yz = " + std::to_string(yz) +
         ": only an xy tilt (Lees–Edwards shear in x with gradient in y) is supported");
  // LAMMPS writes the bounding box of the tilted cell: xlo_bound = xlo + min(0, xy, xz,
  // xy + xz), xhi_bound = xhi + max(0, xy, xz, xy + xz), and likewise y with yz
  const double xmin = std::min({0.0, xy, xz, xy + xz}), xmax = std::max({0.0, xy, xz, xy + xz});
  lo[0] -= xmin;
  hi[0] -= xmax;
  lo[1] -= std::min(0.0, yz);
  hi[1] -= std::max(0.0, yz);
  for (std::size_t k = 0; k < 3; ++k) {
    box.lo[k] = lo[k];
    box.edges[k] = hi[k] - lo[k];
    if (!(box.edges[k] > 0)) fail("box edge " + std::to_string(k) + " is not positive");
  }
  box.xy = xy;
}

// Which column holds what, from the `ITEM: ATOMS` header; the stress compute chosen.
LammpsDumpReader::Columns LammpsDumpReader::parse_columns(
    const std::vector<std::string>& names) const {
  Columns c;
  c.count = names.size();
  std::map<std::string, std::array<int, 6>> computes;  // c_ID[k] columns, k = 1..6
  for (std::size_t k = 0; k < names.size(); ++k) {
    const auto& w = names[k];
    const int i = static_cast<int>(k);
    if (w == "id") c.id = i;
    if (w == "radius") c.radius = i;
    if (w == "diameter") c.diameter = i;
    for (std::size_t d = 0; d < 3; ++d) {
      const std::string axis(1, "xyz"[d]);
      // wrapped coordinates first; unwrapped ones are wrapped later, the same thing
      if (w == axis || (w == axis + "u" && c.x[d] < 0)) c.x[d] = i;
      if (w == "v" + axis) c.v[d] = i;
    }
    const auto open = w.find('[');
    if (starts_with(w, "c_") && open != std::string::npos && w.size() == open + 3 &&
        w.back() == ']' && w[open + 1] >= '1' && w[open + 1] <= '6') {
      auto& a =
          computes.try_emplace(w.substr(2, open - 2), std::array<int, 6>{-1, -1, -1, -1, -1, -1})
              .first->second;
      a[static_cast<std::size_t>(w[open + 1] - '1')] = i;
    }
  }
  const char* need =
      " (a dump for densus-analyze needs id, radius or diameter, x y z (or xu yu zu), vx vy vz "
      "and the six columns c_ID[1]..c_ID[6] of a compute stress/atom; see docs/ANALYSIS.md)";
  if (c.id < 0) fail("ITEM: ATOMS has no column 'id'" + std::string(need));
  if (c.radius < 0 && c.diameter < 0)
    fail("ITEM: ATOMS has no column 'radius' or 'diameter'" + std::string(need));
  for (std::size_t d = 0; d < 3; ++d) {
    const std::string axis(1, "xyz"[d]);
    if (c.x[d] < 0) fail("ITEM: ATOMS has no column '" + axis + "' (or '" + axis + "u')" + need);
    if (c.v[d] < 0) fail("ITEM: ATOMS has no column 'v" + axis + "'" + std::string(need));
  }
  std::vector<std::string> full;
  for (const auto& [id, a] : computes)
    if (std::all_of(a.begin(), a.end(), [](int i) { return i >= 0; })) full.push_back(id);
  if (!stress_compute_.empty()) {
    if (std::find(full.begin(), full.end(), stress_compute_) == full.end())
      fail("ITEM: ATOMS has no columns c_" + stress_compute_ + "[1]..c_" + stress_compute_ +
           "[6] (--lammps-stress " + stress_compute_ + ")");
    c.s = computes[stress_compute_];
  } else if (full.size() == 1) {
    c.s = computes[full.front()];
  } else if (full.empty()) {
    fail("ITEM: ATOMS has no per-atom stress columns c_ID[1]..c_ID[6]" + std::string(need));
  } else {
    std::string list;
    for (const auto& id : full) list += (list.empty() ? "" : ", ") + id;
    fail("several computes with six columns (" + list +
         "): choose the stress/atom one with "
         "--lammps-stress ID");
  }

  return c;
}

// The n atom lines as read: ids and rows of radius, x[3], v[3], s[6].
void LammpsDumpReader::read_rows(const Columns& c, const std::vector<std::string>& names,
                                 std::size_t n, std::int64_t step, std::vector<std::int64_t>& id,
                                 std::vector<double>& row) {
  id.assign(n, 0);
  row.assign(n * 13, 0.0);
  std::string line;
  std::vector<std::string> t;
  for (std::size_t r = 0; r < n; ++r) {
    if (!getline(line))
      fail("file ends after " + std::to_string(r) + " of the " + std::to_string(n) +
           " atoms of step " + std::to_string(step) + " (run killed while dumping?)");
    t = split(line);
    if (t.size() != c.count)
      fail("atom line has " + std::to_string(t.size()) + " values, ITEM: ATOMS names " +
           std::to_string(c.count) + " columns");
    auto num = [&](int col, double& v) {
      if (!parse_double(t[static_cast<std::size_t>(col)], v))
        fail("column '" + names[static_cast<std::size_t>(col)] + "': '" +
             t[static_cast<std::size_t>(col)] + "' is not a number");
    };
    if (!parse_int(t[static_cast<std::size_t>(c.id)], id[r]))
      fail("column 'id': '" + t[static_cast<std::size_t>(c.id)] + "' is not an integer");
    double* out = &row[13 * r];
    if (c.radius >= 0) {
      num(c.radius, out[0]);
    } else {
      num(c.diameter, out[0]);
      out[0] *= 0.5;
    }
    for (std::size_t d = 0; d < 3; ++d) {
      num(c.x[d], out[1 + d]);
      num(c.v[d], out[4 + d]);
    }
    for (std::size_t q = 0; q < 6; ++q) num(c.s[q], out[7 + q]);
    if (!(out[0] > 0)) fail("radius " + std::to_string(out[0]) + " is not positive");
  }
}

void LammpsDumpReader::read_atoms(const std::string& header, std::size_t n, LammpsFrame& frame) {
  const auto names = split(header.substr(std::strlen("ITEM: ATOMS")));
  const Columns c = parse_columns(names);
  // rows, then sorted by id (dump_modify sort id is optional)
  std::vector<std::int64_t> id;
  std::vector<double> row;
  read_rows(c, names, n, frame.step, id, row);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return id[a] < id[b]; });
  frame.id.resize(n);
  frame.radius.resize(n);
  frame.position.resize(3 * n);
  frame.velocity.resize(3 * n);
  frame.stress.resize(6 * n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t r = order[k];
    if (k > 0 && id[r] == frame.id[k - 1])
      fail("atom id " + std::to_string(id[r]) + " appears twice in step " +
           std::to_string(frame.step));
    frame.id[k] = id[r];
    const double* in = &row[13 * r];
    frame.radius[k] = in[0];
    for (std::size_t d = 0; d < 3; ++d) {
      frame.position[3 * k + d] = in[1 + d];
      frame.velocity[3 * k + d] = in[4 + d];
    }
    for (std::size_t q = 0; q < 6; ++q) frame.stress[6 * k + q] = in[7 + q];
  }
}

bool LammpsDumpReader::next(LammpsFrame& frame) {
  std::string line;
  bool have_step = false, have_box = false;
  std::optional<std::size_t> n;
  frame.time.reset();
  while (getline(line)) {
    if (line.empty() && !have_step && !frame.time) continue;
    if (!starts_with(line, "ITEM: ")) fail("expected an 'ITEM: ...' line, got '" + line + "'");
    std::string value;
    if (line == "ITEM: TIMESTEP") {
      if (!getline(value) || !parse_int(split(value).empty() ? "" : split(value)[0], frame.step))
        fail("ITEM: TIMESTEP is not followed by an integer step");
      have_step = true;
    } else if (line == "ITEM: TIME") {
      double t = 0;
      if (!getline(value) || !parse_double(split(value).empty() ? "" : split(value)[0], t))
        fail("ITEM: TIME is not followed by a number");
      frame.time = t;
    } else if (line == "ITEM: UNITS") {
      if (!getline(value)) fail("file ends after ITEM: UNITS");
    } else if (line == "ITEM: NUMBER OF ATOMS") {
      std::int64_t count = 0;
      if (!getline(value) || !parse_int(split(value).empty() ? "" : split(value)[0], count) ||
          count <= 0)
        fail("ITEM: NUMBER OF ATOMS is not followed by a positive integer");
      n = static_cast<std::size_t>(count);
    } else if (starts_with(line, "ITEM: BOX BOUNDS")) {
      read_box(line, frame.box);
      have_box = true;
    } else if (starts_with(line, "ITEM: ATOMS")) {
      if (!have_step) fail("ITEM: ATOMS before ITEM: TIMESTEP");
      if (!n) fail("ITEM: ATOMS before ITEM: NUMBER OF ATOMS");
      if (!have_box) fail("ITEM: ATOMS before ITEM: BOX BOUNDS");
      read_atoms(line, *n, frame);
      return true;
    } else {
      fail("unknown item '" + line + "' (not a LAMMPS dump custom file?)");
    }
  }
  if (have_step || frame.time)
    fail("file ends inside the frame of step " + std::to_string(frame.step));
  return false;
}

}  // namespace densus::analysis
