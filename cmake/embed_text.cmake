# Turn a text file into a C++ source defining `extern const char <SYMBOL>[]` (raw string
# literals in chunks), so the program carries it (the 3D replay's bundled script).
# Usage: cmake -DINPUT=f.js -DOUTPUT=f.cc -DSYMBOL=kName -DNAMESPACE=ns -P embed_text.cmake
file(READ "${INPUT}" text)
string(FIND "${text}" ")twinpick_embed\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${INPUT} contains the raw-string delimiter )twinpick_embed\"")
endif()
string(FIND "${text}" "</script" script_end)
if(NOT script_end EQUAL -1)
  message(FATAL_ERROR "${INPUT} contains '</script', which would end the inline <script> early")
endif()
string(LENGTH "${text}" length)
set(body "")
set(offset 0)
while(offset LESS length)
  string(SUBSTRING "${text}" ${offset} 30000 chunk)
  string(APPEND body "R\"twinpick_embed(${chunk})twinpick_embed\"\n")
  math(EXPR offset "${offset} + 30000")
endwhile()
file(WRITE "${OUTPUT}.tmp" "// Generated from ${INPUT} by cmake/embed_text.cmake; do not edit.\n"
     "namespace ${NAMESPACE} {\nextern const char ${SYMBOL}[];\nconst char ${SYMBOL}[] =\n${body};\n"
     "extern const unsigned long ${SYMBOL}Size;\nconst unsigned long ${SYMBOL}Size = ${length};\n}\n")
file(RENAME "${OUTPUT}.tmp" "${OUTPUT}")
