#pragma once
// The byte form in which the decoder process (io/isolated.h) sends DICOM results back.
#include <cstdint>
#include <cstring>
#include <string>

#include <glm/glm.hpp>

#include "io/error.h"

namespace incise::dicom {

class Writer {
 public:
  template <typename T>
  void put(const T& v) {
    bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void put(const std::string& s) {
    put(uint64_t(s.size()));
    bytes += s;
  }
  void put(const glm::dvec3& v) {
    put(v.x);
    put(v.y);
    put(v.z);
  }
  std::string bytes;
};

class Reader {
 public:
  Reader(const std::string& bytes, std::string file) : bytes_(bytes), file_(std::move(file)) {}
  template <typename T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, bytes_.data() + at_, sizeof v);
    at_ += sizeof v;
    return v;
  }
  std::string string() {
    const uint64_t n = get<uint64_t>();
    need(n);
    std::string s = bytes_.substr(at_, n);
    at_ += n;
    return s;
  }
  glm::dvec3 vec3() {
    const double x = get<double>(), y = get<double>(), z = get<double>();
    return {x, y, z};
  }
  void need(uint64_t n) const {
    if (n > bytes_.size() - at_) throw InputError(file_, "DICOM", "the decoder process sent a truncated result");
  }

 private:
  const std::string& bytes_;
  std::string file_;
  size_t at_ = 0;
};

}  // namespace incise::dicom
