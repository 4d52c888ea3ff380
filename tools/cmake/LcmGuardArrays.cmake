# Run with -DDIR=<folder of lcm-gen C++ headers>. lcm-gen's decoders resize a vector to a count
# read from the message before they read its elements, so a garbage message that claims 2^31
# elements makes them allocate gigabytes. Every element takes at least one byte on the wire, so
# a count larger than the bytes left is impossible: this inserts that check before each resize,
# and the decoder refuses such a message before allocating anything.
file(GLOB headers ${DIR}/pushgrasp/*.hpp)
foreach(h IN LISTS headers)
  file(READ ${h} text)
  string(REGEX REPLACE
    "\n([ ]*)this->([A-Za-z0-9_]+(\\[a[0-9]+\\])?)\\.resize\\(this->([A-Za-z0-9_]+)\\);"
    "\n\\1if (this->\\4 < 0 || this->\\4 > maxlen - pos) return -1;  // pushgrasp: impossible count\n\\1this->\\2.resize(this->\\4);"
    text "${text}")
  # strings: a length below 1 (it counts the terminating NUL) makes `len - 1` overflow or
  # std::string::assign throw; refuse it like a count beyond the bytes left
  string(REGEX REPLACE
    "if\\((__[A-Za-z0-9_]+) > maxlen - pos\\) return -1;"
    "if(\\1 < 1 || \\1 > maxlen - pos) return -1;"
    text "${text}")
  file(WRITE ${h} "${text}")
endforeach()
