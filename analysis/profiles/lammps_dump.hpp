// Reader for LAMMPS `dump custom` text files (plain or gzip; docs/ANALYSIS.md, "LAMMPS runs"),
// one frame at a time so memory does not grow with the length of the run. Errors name the file
// and line. The box is converted to densus' convention: edges, the lower corner, and the
// Lees–Edwards offset from LAMMPS' xy tilt (the image above the box sits at +xy in x).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace densus::analysis {

struct LammpsBox {
  std::array<double, 3> lo{}, edges{};
  double xy = 0;  // tilt; xz and yz must be 0 (a Lees–Edwards box shears in xy only)
  bool triclinic = false;
};

// One dump frame, rows in ascending atom id (whatever order the dump has them in).
struct LammpsFrame {
  std::int64_t step = 0;
  std::optional<double> time;  // `ITEM: TIME` (dump_modify time yes)
  LammpsBox box;
  std::vector<std::int64_t> id;
  std::vector<double> radius;    // [n] (radius, or diameter / 2)
  std::vector<double> position;  // [n][3] as dumped (x y z or xu yu zu)
  std::vector<double> velocity;  // [n][3]
  std::vector<double> stress;    // [n][6] compute stress/atom: xx yy zz xy xz yz
  std::size_t size() const { return id.size(); }
};

// True when the file (plain or gzip) starts like a LAMMPS text dump ("ITEM: ...").
bool looks_like_lammps_dump(const std::string& filename);

class LammpsDumpReader {
 public:
  // stress_compute: ID of the compute stress/atom whose c_ID[1..6] columns hold the stress;
  // empty: the only compute in the dump with six such columns.
  explicit LammpsDumpReader(const std::string& filename, std::string stress_compute = "");
  ~LammpsDumpReader();
  LammpsDumpReader(const LammpsDumpReader&) = delete;
  LammpsDumpReader& operator=(const LammpsDumpReader&) = delete;

  // Reads the next frame into `frame`; false at the end of the file. Throws InputError
  // "<file>:<line>: <what>" on malformed input (a frame cut short by a killed run included).
  bool next(LammpsFrame& frame);
  const std::string& filename() const { return filename_; }

 private:
  struct Columns;
  bool getline(std::string& line);
  [[noreturn]] void fail(const std::string& what) const;
  void read_box(const std::string& header, LammpsBox& box);
  void read_atoms(const std::string& header, std::size_t n, LammpsFrame& frame);
  Columns parse_columns(const std::vector<std::string>& names) const;
  void read_rows(const Columns& c, const std::vector<std::string>& names, std::size_t n,
                 std::int64_t step, std::vector<std::int64_t>& id, std::vector<double>& row);

  std::string filename_, stress_compute_;
  void* gz_ = nullptr;  // gzFile (zlib reads plain files too), kept out of this header
  std::size_t line_no_ = 0;
  std::vector<char> buf_;
};

}  // namespace densus::analysis
