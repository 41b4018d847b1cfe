#pragma once
// A minimal DICOM writer for tests (explicit VR little endian, defined lengths): hand-made
// files, element by element, so the tests do not trust the reader they check. Enough for
// single-frame images, enhanced multi-frame images and SEG objects with functional groups.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace incise::test::dcm {

class DataSet {
 public:
  // Text VRs (CS DS IS LO SH UI PN DA TM ...): padded to even length ('\0' for UI, else ' ').
  DataSet& text(uint16_t g, uint16_t e, const std::string& vr, std::string value) {
    if (value.size() % 2) value += vr == "UI" ? '\0' : ' ';
    return raw(g, e, vr, value);
  }
  DataSet& us(uint16_t g, uint16_t e, const std::vector<uint16_t>& values) {
    std::string b;
    for (uint16_t v : values) b += char(v & 0xff), b += char(v >> 8);
    return raw(g, e, "US", b);
  }
  DataSet& ul(uint16_t g, uint16_t e, uint32_t v) {
    std::string b;
    for (int i = 0; i < 4; ++i) b += char((v >> (8 * i)) & 0xff);
    return raw(g, e, "UL", b);
  }
  DataSet& sequence(uint16_t g, uint16_t e, const std::vector<DataSet>& items) {
    std::string b;
    for (const auto& item : items) {
      const std::string body = item.encode();
      b += tag(0xfffe, 0xe000) + u32(uint32_t(body.size())) + body;
    }
    return raw(g, e, "SQ", b);
  }
  // Binary VRs (OB, OW, ...) and anything already encoded.
  DataSet& raw(uint16_t g, uint16_t e, const std::string& vr, std::string value) {
    if (value.size() % 2) value += '\0';
    elements_.erase(std::remove_if(elements_.begin(), elements_.end(),
                                   [&](const Element& x) { return x.group == g && x.element == e; }),
                    elements_.end());
    elements_.push_back({g, e, vr, value});
    return *this;
  }
  DataSet& remove(uint16_t g, uint16_t e) {
    elements_.erase(std::remove_if(elements_.begin(), elements_.end(),
                                   [&](const Element& x) { return x.group == g && x.element == e; }),
                    elements_.end());
    return *this;
  }

  std::string encode() const {
    std::vector<Element> sorted = elements_;
    std::sort(sorted.begin(), sorted.end(), [](const Element& a, const Element& b) {
      return a.group != b.group ? a.group < b.group : a.element < b.element;
    });
    std::string out;
    for (const auto& x : sorted) {
      out += tag(x.group, x.element) + x.vr;
      static const std::vector<std::string> longForm = {"OB", "OW", "OF", "SQ", "UT", "UN", "OD", "OL", "UC", "UR"};
      if (std::find(longForm.begin(), longForm.end(), x.vr) != longForm.end())
        out += std::string(2, '\0') + u32(uint32_t(x.value.size()));
      else
        out += char(x.value.size() & 0xff), out += char(x.value.size() >> 8);
      out += x.value;
    }
    return out;
  }

  // A Part 10 file: preamble, DICM, the meta group (explicit VR little endian), the data set.
  void writeFile(const std::filesystem::path& path, const std::string& sopClass, const std::string& sopInstance) const {
    DataSet meta;
    meta.raw(0x0002, 0x0001, "OB", std::string("\0\1", 2))
        .text(0x0002, 0x0002, "UI", sopClass)
        .text(0x0002, 0x0003, "UI", sopInstance)
        .text(0x0002, 0x0010, "UI", "1.2.840.10008.1.2.1")
        .text(0x0002, 0x0012, "UI", "1.2.826.0.1.3680043.9.7777.1");
    const std::string body = meta.encode();
    DataSet group;
    group.ul(0x0002, 0x0000, uint32_t(body.size()));
    std::ofstream out(path, std::ios::binary);
    out << std::string(128, '\0') << "DICM" << group.encode() << body << encode();
  }

  static std::string u32(uint32_t v) {
    std::string b;
    for (int i = 0; i < 4; ++i) b += char((v >> (8 * i)) & 0xff);
    return b;
  }

 private:
  struct Element {
    uint16_t group, element;
    std::string vr, value;
  };
  static std::string tag(uint16_t g, uint16_t e) {
    return {char(g & 0xff), char(g >> 8), char(e & 0xff), char(e >> 8)};
  }
  std::vector<Element> elements_;
};

// "a\b\c" for DS/IS multi-values.
inline std::string ds(const std::vector<double>& values) {
  std::string s;
  for (size_t i = 0; i < values.size(); ++i) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", values[i]);
    s += (i ? "\\" : "") + std::string(buf);
  }
  return s;
}

inline std::string int16Pixels(const std::vector<int16_t>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * 2);
}

// 0/1 pixels packed 8 to a byte, little-endian bit order, frames back to back (PS3.5 8.1.1).
inline std::string packBits(const std::vector<uint8_t>& bits) {
  std::string b((bits.size() + 7) / 8, '\0');
  for (size_t i = 0; i < bits.size(); ++i)
    if (bits[i]) b[i / 8] = char(uint8_t(b[i / 8]) | (1u << (i % 8)));
  return b;
}

}  // namespace incise::test::dcm
