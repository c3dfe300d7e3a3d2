# cmake -DIN=file -DOUT=file.inc -P embed.cmake: the bytes of IN as a C initializer list
# (0x3c,0x21,...), for compiling a text file into a program (cli/view_template.html)
file(READ "${IN}" hex HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," hex "${hex}")
string(REGEX REPLACE ",$" "" hex "${hex}")
string(REGEX REPLACE "((0x..,){32})" "\\1\n" hex "${hex}")
file(WRITE "${OUT}.new" "${hex}\n")
file(COPY_FILE "${OUT}.new" "${OUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUT}.new")
