# Run with -DDIR=<folder of lcm-gen C++ headers>. lcm-gen's decoders resize a vector to a count
# read from the message before they read its elements, so a garbage message that claims 2^31
# elements makes them allocate gigabytes. Every element takes at least its smallest encoding on
# the wire (a scalar's size, 5 bytes for a string, a default message's size for a struct), so a
# count larger than the bytes left divided by that is impossible: this inserts that check before
# each resize, and the decoder refuses such a message before allocating anything. What a decode
# may allocate is then bounded by the message's own size times the ratio of an element's memory
# to its smallest encoding (about 1.3 for a plan's actions).
file(GLOB headers ${DIR}/pushgrasp/*.hpp)
set(helper [=[
#ifndef PUSHGRASP_LCM_MIN_WIRE_SIZE
#define PUSHGRASP_LCM_MIN_WIRE_SIZE
#include <string>
#include <type_traits>
#include <vector>
namespace pushgrasp_lcm_guard {
// the fewest bytes one element of v takes on the wire (pushgrasp: tools/cmake/LcmGuardArrays.cmake)
template <class T>
inline int minWireSize(const std::vector<T>&) {
  if constexpr (std::is_arithmetic_v<T>) {
    return static_cast<int>(sizeof(T));
  } else if constexpr (std::is_same_v<T, std::string>) {
    return 5;
  } else if constexpr (requires(const T& t) { t._getEncodedSizeNoHash(); }) {
    const int n = T{}._getEncodedSizeNoHash();
    return n > 0 ? n : 1;
  } else {
    return 1;
  }
}
}  // namespace pushgrasp_lcm_guard
#endif
]=])
foreach(h IN LISTS headers)
  file(READ ${h} text)
  if(text MATCHES "pushgrasp: impossible count")
    continue()  # already guarded
  endif()
  string(REPLACE "#include <lcm/lcm_coretypes.h>\n" "#include <lcm/lcm_coretypes.h>\n${helper}" text "${text}")
  string(REGEX REPLACE
    "\n([ ]*)this->([A-Za-z0-9_]+(\\[a[0-9]+\\])?)\\.resize\\(this->([A-Za-z0-9_]+)\\);"
    "\n\\1if (this->\\4 < 0 || this->\\4 > (maxlen - pos) / pushgrasp_lcm_guard::minWireSize(this->\\2)) return -1;  // pushgrasp: impossible count\n\\1this->\\2.resize(this->\\4);"
    text "${text}")
  # strings: a length below 1 (it counts the terminating NUL) makes `len - 1` overflow or
  # std::string::assign throw; refuse it like a count beyond the bytes left
  string(REGEX REPLACE
    "if\\((__[A-Za-z0-9_]+) > maxlen - pos\\) return -1;"
    "if(\\1 < 1 || \\1 > maxlen - pos) return -1;"
    text "${text}")
  file(WRITE ${h} "${text}")
endforeach()
