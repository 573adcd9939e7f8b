# cmake -DIN=x.spv -DOUT=x.cpp -DSYMBOL=name -P embed_spirv.cmake
# Turns a SPIR-V binary into a uint32 array (SPIR-V is a stream of little-endian words).
file(READ ${IN} hex HEX)
string(LENGTH "${hex}" n)
math(EXPR rem "${n} % 8")
if(NOT rem EQUAL 0 OR n EQUAL 0)
  message(FATAL_ERROR "${IN}: not a whole number of 32-bit words")
endif()
# Reorder each little-endian byte quadruple aabbccdd into the word 0xddccbbaa.
string(REGEX REPLACE "(..)(..)(..)(..)" "0x\\4\\3\\2\\1u," words "${hex}")
string(REGEX REPLACE "((0x[0-9a-f]+u,){8})" "\\1\n" words "${words}")
math(EXPR count "${n} / 8")
file(WRITE ${OUT} "// Generated from ${IN}\n#include <cstddef>\n#include <cstdint>\nnamespace semap::gpu::embedded {\nextern const std::uint32_t spv_${SYMBOL}[] = {\n${words}\n};\nextern const std::size_t spv_${SYMBOL}_words = ${count};\n}\n")
