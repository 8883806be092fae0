# SPDX-License-Identifier: MIT
# ctests docs.<name> (the parameter references, the demos' key tables): the section of DOC
# between `<!-- MARKER: begin -->` and `<!-- MARKER: end -->` is what CMD prints (tables generated
# from field lists), so a doc cannot restate a key, range or default that the code no longer has.
# Inputs: CMD (a command, ;-separated), DOC, MARKER.
cmake_minimum_required(VERSION 3.25)
execute_process(COMMAND ${CMD} OUTPUT_VARIABLE out RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${CMD} failed (${rc})")
endif()
file(READ ${DOC} doc)
set(b "<!-- ${MARKER}: begin -->\n")
set(e "<!-- ${MARKER}: end -->")
string(FIND "${doc}" "${b}" at)
string(FIND "${doc}" "${e}" to)
if(at EQUAL -1 OR to EQUAL -1 OR to LESS at)
  message(FATAL_ERROR "${DOC} has no '${MARKER}' section")
endif()
string(LENGTH "${b}" blen)
math(EXPR from "${at} + ${blen}")
math(EXPR len "${to} - ${from}")
string(SUBSTRING "${doc}" ${from} ${len} have)
if(NOT have STREQUAL out)
  message(FATAL_ERROR "the '${MARKER}' section of ${DOC} is stale: paste what `${MARKER}` prints "
                      "between its markers (tools/make_docs.sh does)")
endif()
message("the '${MARKER}' section of ${DOC} matches the code")
