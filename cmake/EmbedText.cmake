# Writes a C++ source that returns the bytes of IN as a std::string_view (hex-escaped, any content).
file(READ ${IN} content HEX)
string(LENGTH "${content}" hex_len)
math(EXPR n "${hex_len} / 2")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "'\\\\x\\1'," bytes "${content}")
file(WRITE ${OUT} "// Generated from ${IN}; do not edit.\n#include <string_view>\n"
  "namespace morphnav::embedded {\nnamespace { const char kData[] = {${bytes} '\\0'}; }\n"
  "std::string_view ${SYMBOL}() { return std::string_view(kData, ${n}); }\n}\n")
