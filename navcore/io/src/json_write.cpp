// json_write.cpp: JSON writing helpers.
#include "navcore/io/json_write.h"

#include <charconv>
#include <cmath>

namespace navcore::io {

void append_json_number(std::string* out, double v) {
  if (!std::isfinite(v)) {
    *out += "null";
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out->append(buf, r.ptr);
}

}  // namespace navcore::io
