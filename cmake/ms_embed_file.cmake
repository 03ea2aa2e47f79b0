# cmake -DIN=FILE -DOUT=SOURCE.c -DSYMBOL=NAME -P ms_embed_file.cmake: writes SOURCE.c
# defining `const char NAME[]`, FILE's bytes and a final NUL, as hex bytes (a string
# literal would pass the 4095 characters C11 promises; bytes have no such limit).
file(READ ${IN} hex HEX)
string(LENGTH "${hex}" n)
math(EXPR size "${n} / 2")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
# 16 bytes a line
string(REGEX REPLACE "((0x[0-9a-f][0-9a-f],){16})" "\\1\n  " bytes "${bytes}")
file(WRITE ${OUT}.tmp
  "/* Generated from ${IN} by cmake/ms_embed_file.cmake: do not edit. */\n"
  "#include <stddef.h>\n"
  "extern const char ${SYMBOL}[];\nextern const size_t ${SYMBOL}_size;\n"
  "const char ${SYMBOL}[] = {\n  ${bytes}0x00};\n"
  "const size_t ${SYMBOL}_size = ${size};\n")
file(RENAME ${OUT}.tmp ${OUT})
