# SPDX-License-Identifier: MIT
# ctest docs.adding_a_block: every block has the places docs/blocks.md ("Adding a block") lists.
# A block is a parameter struct in a layer of include/ptp (not sim/, the host plants) that declares
# `static constexpr const char* block = "Name"`. Four places by hand:
#   1. its header <layer>/<h>.hpp, whose NameParams has a `summary` that names that header (the
#      generated reference of docs/blocks.md prints it: the block's entry in the docs);
#   2. ptp/ptp.hpp: the header's #include and NameParams in ptp::AllParams (and so its table in the
#      generated parameter reference);
#   3. its test file tests/test_<h>.cpp;
#   4. a counted kernel: bench/kernels.hpp steps ptp::Name (the kernel list drives the counts, and a
#      count without a budget line in bench/budgets.csv fails: tools/set_budgets.py writes it).
# The exceptions are listed below with their reasons; anything else missing fails, named.
# Inputs: SRC (repository root).
cmake_minimum_required(VERSION 3.25)
# not blocks of their own (1 still holds): the queue's scale, the generators' sampling, the composer
set(not_a_block CountScale Sampling PositionLoop)
set(why_CountScale "LookaheadQueue's unit (counted in every '+ queue' kernel, documented in Positions)")
set(why_Sampling "how PathGenerator and PeriodicGenerator sample (the gen_* kernels)")
set(why_PositionLoop "the composer (docs/blocks.md, Composition; the *_loop and pfirsmc_* kernels)")
# blocks without a kernel of their own, and where their cost is counted
set(no_kernel ZeroPhaseLowpass)
set(why_ZeroPhaseLowpass "Ilc's learning band, run on the cycle by Ilc::end_cycle (the ilc kernels)")

file(GLOB headers ${SRC}/include/ptp/*/*.hpp)
list(FILTER headers EXCLUDE REGEX "/include/ptp/sim/")
file(READ ${SRC}/include/ptp/ptp.hpp umbrella)
string(FIND "${umbrella}" "using AllParams" at)
string(SUBSTRING "${umbrella}" ${at} -1 all_params)
file(READ ${SRC}/docs/blocks.md doc)
file(READ ${SRC}/bench/kernels.hpp kernels)
set(missing "")
set(blocks "")
foreach(path IN LISTS headers)
  get_filename_component(h ${path} NAME_WE)
  file(RELATIVE_PATH rel ${SRC}/include ${path})  # ptp/<layer>/<h>.hpp
  file(RELATIVE_PATH in_umbrella ${SRC}/include/ptp ${path})  # <layer>/<h>.hpp
  file(READ ${path} text)
  file(STRINGS ${path} lines REGEX "^ *static constexpr const char\\* block = \"[A-Za-z0-9_]+\"")
  foreach(l IN LISTS lines)
    string(REGEX MATCH "block = \"([A-Za-z0-9_]+)\"" m "${l}")
    set(b ${CMAKE_MATCH_1})
    if(NOT umbrella MATCHES "#include \"${in_umbrella}\"")
      list(APPEND missing "${b}: ptp/ptp.hpp does not include ${in_umbrella}")
    endif()
    if(NOT text MATCHES "summary =[ \n]*\"`${rel}`: ")
      list(APPEND missing "${b}: ${b}Params has no `summary` naming its header (\"`${rel}`: what it is.\")")
    endif()
    if(NOT all_params MATCHES "[ <,]${b}Params[<,>]")
      list(APPEND missing "${b}: ${b}Params is not in ptp::AllParams (ptp/ptp.hpp)")
    endif()
    if(NOT doc MATCHES "### `${b}Params")
      list(APPEND missing "${b}: no table in the parameter reference (run tools/make_docs.sh)")
    endif()
    if(b IN_LIST not_a_block)
      message("${b} (${h}.hpp): not a block of its own: ${why_${b}}")
      continue()
    endif()
    list(APPEND blocks ${b})
    if(NOT EXISTS ${SRC}/tests/test_${h}.cpp)
      list(APPEND missing "${b}: no test file tests/test_${h}.cpp")
    endif()
    if(b IN_LIST no_kernel)
      message("${b} (${h}.hpp): no kernel of its own: ${why_${b}}")
    elseif(NOT kernels MATCHES "ptp::${b}[< ]")
      list(APPEND missing "${b}: no kernel in bench/kernels.hpp steps ptp::${b}")
    endif()
  endforeach()
endforeach()
if(missing)
  list(JOIN missing "\n  " text)
  message(FATAL_ERROR "a block lacks a place of docs/blocks.md's 'Adding a block':\n  ${text}")
endif()
list(LENGTH blocks n)
message("each of the ${n} blocks has its header with a summary, its include and parameters in ptp.hpp "
        "(and so its table and summary in the reference), its test file and a counted kernel")
