#include "io/label_table.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "io/error.h"

namespace incise {
namespace {

std::string attribute(const std::string& tag, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const size_t at = tag.find(key);
  if (at == std::string::npos) return {};
  const size_t start = at + key.size();
  const size_t end = tag.find('"', start);
  return end == std::string::npos ? std::string() : tag.substr(start, end - start);
}

uint8_t unitToByte(double v) { return uint8_t(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); }

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return {};
  return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

}  // namespace

LabelTable parseCaretLabelTable(const std::string& xml) {
  LabelTable table;
  size_t at = 0;
  while ((at = xml.find("<Label ", at)) != std::string::npos) {
    const size_t tagEnd = xml.find('>', at);
    const size_t close = xml.find("</Label>", at);
    if (tagEnd == std::string::npos || close == std::string::npos) break;
    const std::string tag = xml.substr(at, tagEnd - at);
    std::string name = xml.substr(tagEnd + 1, close - tagEnd - 1);
    if (name.rfind("<![CDATA[", 0) == 0 && name.size() >= 12) name = name.substr(9, name.size() - 12);
    at = close;
    const std::string key = attribute(tag, "Key");
    if (key.empty()) continue;
    try {
      LabelInfo info;
      info.name = trim(name);
      info.rgb = {unitToByte(std::stod(attribute(tag, "Red"))), unitToByte(std::stod(attribute(tag, "Green"))),
                  unitToByte(std::stod(attribute(tag, "Blue")))};
      table[int32_t(std::stol(key))] = info;
    } catch (const std::exception&) {
      if (!key.empty()) table[int32_t(std::atol(key.c_str()))].name = trim(name);
    }
  }
  return table;
}

LabelTable parseLabelTableText(const std::string& text, const std::string& file) {
  LabelTable table;
  std::istringstream in(text);
  std::string line;
  int lineNo = 0;
  std::vector<std::pair<int32_t, std::array<double, 3>>> colours;
  bool anyAboveOne = false;
  while (std::getline(in, line)) {
    ++lineNo;
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;
    // TSV: tab-separated (names may hold spaces); Slicer tables: whitespace-separated.
    std::vector<std::string> fields;
    if (line.find('\t') != std::string::npos) {
      std::istringstream cells(line);
      for (std::string cell; std::getline(cells, cell, '\t');) fields.push_back(trim(cell));
    } else {
      std::istringstream cells(line);
      for (std::string cell; cells >> cell;) fields.push_back(cell);
    }
    std::string valueText = fields.empty() ? std::string() : fields[0];
    LabelInfo info;
    if (fields.size() > 1) info.name = fields[1];
    std::string rest;
    for (size_t f = 2; f < fields.size(); ++f) rest += fields[f] + " ";
    std::istringstream row(rest);
    char* end = nullptr;
    const long value = std::strtol(valueText.c_str(), &end, 10);
    if (valueText.empty() || *end != '\0') {
      if (lineNo == 1 || table.empty()) continue;  // a header row such as "value name R G B"
      throw InputError(file, "line " + std::to_string(lineNo),
                       "expected an integer label value, got '" + valueText + "'");
    }
    std::array<double, 3> c{200, 200, 200};
    bool haveColour = bool(row >> c[0] >> c[1] >> c[2]);
    if (haveColour) {
      anyAboveOne = anyAboveOne || c[0] > 1.0 || c[1] > 1.0 || c[2] > 1.0;
      colours.push_back({int32_t(value), c});
    }
    table[int32_t(value)] = info;
  }
  // Colours are 0..1 (TSV from Python tools) or 0..255 (Slicer): decide per file.
  for (const auto& [value, c] : colours)
    for (int k = 0; k < 3; ++k)
      table[value].rgb[size_t(k)] =
          anyAboveOne ? uint8_t(std::clamp(std::lround(c[size_t(k)]), 0L, 255L)) : unitToByte(c[size_t(k)]);
  return table;
}

LabelTable readLabelTableFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), "file", "cannot open label table");
  std::stringstream s;
  s << in.rdbuf();
  return parseLabelTableText(s.str(), path.string());
}

std::string imageStem(const std::filesystem::path& image) {
  std::string name = image.filename().string();
  for (const char* ext : {".seg.nrrd", ".nii.gz", ".nii", ".nrrd", ".nhdr"}) {
    const std::string e = ext;
    if (name.size() > e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0)
      return name.substr(0, name.size() - e.size());
  }
  return image.stem().string();
}

std::optional<std::filesystem::path> findSidecarLabelTable(const std::filesystem::path& image) {
  const std::string stem = imageStem(image);
  for (const char* suffix : {".labels.tsv", ".ctbl", "_ColorTable.txt"}) {
    const auto candidate = image.parent_path() / (stem + suffix);
    if (std::filesystem::is_regular_file(candidate)) return candidate;
  }
  return std::nullopt;
}

std::string formatLabelTableTsv(const LabelTable& table, const std::string& comment) {
  std::ostringstream s;
  s << "# " << comment << "\n# value\tname\tR\tG\tB\n";
  for (const auto& [value, info] : table)
    s << value << "\t" << (info.name.empty() ? "label_" + std::to_string(value) : info.name) << "\t"
      << info.rgb[0] / 255.0 << "\t" << info.rgb[1] / 255.0 << "\t" << info.rgb[2] / 255.0 << "\n";
  return s.str();
}

}  // namespace incise
