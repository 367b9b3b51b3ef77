// Small text helpers: CSV tables (read with a header row, write with one) and a minimal JSON
// emitter for result files. No JSON parsing: machine-readable results go to HDF5.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace densus::analysis {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  // index of a column by (case-insensitive) name, -1 if absent
  int column(const std::string& name) const;
  double number(std::size_t row, int col) const;  // throws InputError naming cell
  std::string source;
};

CsvTable read_csv(const std::string& filename);
void write_csv(const std::string& filename, const std::vector<std::string>& header,
               const std::vector<std::vector<double>>& columns);

// JSON object builder (keys kept in insertion order).
class Json {
 public:
  Json& num(const std::string& key, double v);
  Json& str(const std::string& key, const std::string& v);
  Json& nums(const std::string& key, const std::vector<double>& v);
  Json& obj(const std::string& key, const Json& v);
  std::string dump(int indent = 0) const;

 private:
  std::vector<std::pair<std::string, std::string>> items_;  // key -> encoded value
  std::vector<std::pair<std::string, Json>> objects_;
  std::vector<std::pair<int, std::size_t>> order_;  // 0 item / 1 object, index
};

std::string format_number(double v);
void write_text(const std::string& filename, const std::string& text);

}  // namespace densus::analysis
