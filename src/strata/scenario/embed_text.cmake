# cmake -DINPUT=file -DOUTPUT=file.cc -DSYMBOL=name -P embed_text.cmake
# Writes a C++ source defining `std::string_view strata::detail::<SYMBOL>()`
# that returns INPUT's bytes, so shipped files (scenarios/kitchen.yaml) are
# part of the binary. Bytes go in as hex so no character needs escaping.
file(READ "${INPUT}" content HEX)
string(LENGTH "${content}" hex_length)
math(EXPR byte_count "${hex_length} / 2")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "'\\\\x\\1'," bytes "${content}")
string(REGEX REPLACE "(('\\\\x[0-9a-f][0-9a-f]',){16})" "\\1\n    " bytes "${bytes}")
file(WRITE "${OUTPUT}.tmp"
"// Generated from ${INPUT} by embed_text.cmake. Do not edit.\n"
"#include <cstddef>\n#include <string_view>\n\n"
"namespace strata::detail {\n"
"namespace {\nconstexpr char kBytes[] = {\n    ${bytes}'\\0'};\n}  // namespace\n\n"
"std::string_view ${SYMBOL}() { return {kBytes, ${byte_count}}; }\n\n"
"}  // namespace strata::detail\n")
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUTPUT}.tmp")
