#include "core/text_io.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace densus::analysis {

namespace {
std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}
std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\"");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\"");
  return s.substr(b, e - b + 1);
}
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(trim(cell));
  return out;
}
}  // namespace

int CsvTable::column(const std::string& name) const {
  for (std::size_t k = 0; k < header.size(); ++k)
    if (lower(header[k]) == lower(name)) return static_cast<int>(k);
  return -1;
}

double CsvTable::number(std::size_t row, int col) const {
  const auto& cell = rows.at(row).at(static_cast<std::size_t>(col));
  try {
    std::size_t used = 0;
    const double v = std::stod(cell, &used);
    if (used != cell.size()) throw std::invalid_argument(cell);
    return v;
  } catch (const std::exception&) {
    if (lower(cell) == "nan") return std::nan("");
    throw InputError(source + ": row " + std::to_string(row + 2) + ", column '" +
                     header[static_cast<std::size_t>(col)] + "': '" + cell + "' is not a number");
  }
}

CsvTable read_csv(const std::string& filename) {
  std::ifstream in(filename);
  if (!in) throw InputError("cannot open CSV file " + filename);
  CsvTable t;
  t.source = filename;
  std::string line;
  while (std::getline(in, line)) {
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    if (t.header.empty()) {
      t.header = split(line);
      continue;
    }
    auto r = split(line);
    if (r.size() != t.header.size())
      throw InputError(filename + ": a row has " + std::to_string(r.size()) + " cells, the " +
                       "header " + std::to_string(t.header.size()));
    t.rows.push_back(std::move(r));
  }
  if (t.header.empty()) throw InputError(filename + ": empty CSV file (no header row)");
  return t;
}

std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

void write_text(const std::string& filename, const std::string& text) {
  std::ofstream out(filename);
  if (!out) throw InputError("cannot write " + filename);
  out << text;
  if (!out) throw InputError("error while writing " + filename);
}

void write_csv(const std::string& filename, const std::vector<std::string>& header,
               const std::vector<std::vector<double>>& columns) {
  if (header.size() != columns.size()) throw InputError("write_csv: header/column mismatch");
  std::ostringstream s;
  for (std::size_t k = 0; k < header.size(); ++k) s << (k ? "," : "") << header[k];
  s << "\n";
  const std::size_t n = columns.empty() ? 0 : columns[0].size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < columns.size(); ++k)
      s << (k ? "," : "") << format_number(columns[k].at(i));
    s << "\n";
  }
  write_text(filename, s.str());
}

namespace {
std::string json_num(double v) { return std::isfinite(v) ? format_number(v) : "null"; }
std::string json_str(const std::string& v) {
  std::string o = "\"";
  for (char c : v) {
    if (c == '"' || c == '\\') o += '\\';
    if (c == '\n') {
      o += "\\n";
      continue;
    }
    o += c;
  }
  return o + "\"";
}
}  // namespace

Json& Json::num(const std::string& k, double v) {
  order_.emplace_back(0, items_.size());
  items_.emplace_back(k, json_num(v));
  return *this;
}
Json& Json::str(const std::string& k, const std::string& v) {
  order_.emplace_back(0, items_.size());
  items_.emplace_back(k, json_str(v));
  return *this;
}
Json& Json::nums(const std::string& k, const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + json_num(v[i]);
  order_.emplace_back(0, items_.size());
  items_.emplace_back(k, s + "]");
  return *this;
}
Json& Json::obj(const std::string& k, const Json& v) {
  order_.emplace_back(1, objects_.size());
  objects_.emplace_back(k, v);
  return *this;
}
std::string Json::dump(int indent) const {
  const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
  std::string s = "{\n";
  for (std::size_t k = 0; k < order_.size(); ++k) {
    const auto [kind, i] = order_[k];
    s += pad;
    if (kind == 0)
      s += json_str(items_[i].first) + ": " + items_[i].second;
    else
      s += json_str(objects_[i].first) + ": " + objects_[i].second.dump(indent + 2);
    s += k + 1 < order_.size() ? ",\n" : "\n";
  }
  return s + std::string(static_cast<std::size_t>(indent), ' ') + "}";
}

}  // namespace densus::analysis
