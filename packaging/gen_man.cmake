# Writes a man page from the help text of the built executable, so the page always lists what
# the program's --help says (run at build time by packaging/CMakeLists.txt):
#   cmake -DEXE=path/to/maxq-cli -DKIND=cli|gui -DOUT=maxq-cli.1 -DVERSION=0.1.0 -DDATE=2026-12-18
#         -DEXAMPLES=/usr/share/maxq/examples -DDOCS=/usr/share/doc/maxq -P gen_man.cmake
# KIND cli: the verbs of `maxq-cli --help` ("  verb  synopsis" lines after "verbs:") and its
# exit-status line. KIND gui: the options and arguments of `maxq --help` (QCommandLineParser;
# run with QT_QPA_PLATFORM=offscreen). The result is OUT (roff) and OUT.gz (gzip -9n).
cmake_minimum_required(VERSION 3.25)
foreach(v EXE KIND OUT VERSION DATE EXAMPLES DOCS)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "gen_man.cmake: -D${v}=... missing")
  endif()
endforeach()

execute_process(COMMAND ${EXE} --help OUTPUT_VARIABLE help RESULT_VARIABLE rc ERROR_VARIABLE errtext)
if(NOT rc EQUAL 0 OR help STREQUAL "")
  message(FATAL_ERROR "gen_man.cmake: '${EXE} --help' failed (${rc}): ${errtext}")
endif()

# roff escapes: backslash, minus signs, and a leading dot or quote.
function(roff out text)
  string(REPLACE "\\" "\\e" text "${text}")
  string(REPLACE "-" "\\-" text "${text}")
  string(REGEX REPLACE "^([.'])" "\\\\&\\1" text "${text}")
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

string(REPLACE ";" "\\;" help "${help}")
string(REPLACE "\n" ";" lines "${help}")

set(body "")
if(KIND STREQUAL "cli")
  set(name "maxq-cli")
  set(summary "command line of the MaxQ launch-vehicle flight-control workbench")
  set(section "")
  set(exitline "")
  set(nverbs 0)
  foreach(line IN LISTS lines)
    if(line MATCHES "^verbs:")
      set(section verbs)
    elseif(section STREQUAL "verbs" AND line MATCHES "^  ([a-z-]+)  (.*)$")
      roff(verb "${CMAKE_MATCH_1}")
      roff(syn "${CMAKE_MATCH_2}")
      string(APPEND verbs ".TP\n.B ${verb}\n${syn}\n")
      math(EXPR nverbs "${nverbs} + 1")
    elseif(line STREQUAL "")
      set(section "")
    elseif(line MATCHES "Exit status: (.*)$")
      roff(exitline "${CMAKE_MATCH_1}")
    endif()
  endforeach()
  if(nverbs EQUAL 0 OR exitline STREQUAL "")
    message(FATAL_ERROR "gen_man.cmake: no verbs or no exit-status line in '${EXE} --help':\n${help}")
  endif()
  roff(ex "${EXAMPLES}/multi-engine-rlb")
  roff(docs "${DOCS}")
  set(body ".SH SYNOPSIS
.B maxq\\-cli
.I VERB
[\\fIoptions\\fR]
.br
.B maxq\\-cli \\-\\-help
.br
.B maxq\\-cli \\-\\-version
.SH DESCRIPTION
.B maxq\\-cli
runs the MaxQ engine core from the command line: it builds the linear state\\-space models of a
launch vehicle at one flight condition from an input file (.Inp) into a systems file (.Qdr),
analyses them (frequency responses, loop\\-at\\-a\\-time margins, singular values, simulations)
and exports them to Matlab/Octave. Diagnostics name the file and line
(\\fIfile.Inp:42: error: ...\\fR). Each verb's options are described in
.IR ${docs}/cli.md .
.SH VERBS
${verbs}.SH THE BUNDLED EXAMPLE
The Flixan Multi\\-Engine First\\-Stage Liquid Booster example is installed read\\-only in
.I ${ex}
(for the Debian package; \\fIPREFIX\\fR/share/maxq/examples for another installation prefix).
A verb never writes into that folder (nor into any read\\-only folder): copy the example
first, then run it in the copy:
.PP
.nf
.RS
maxq\\-cli example ~/Documents/MaxQ
cd ~/Documents/MaxQ/multi\\-engine\\-rlb
maxq\\-cli batch Multi\\-Eng\\-RLB.Inp \\-\\-overwrite
maxq\\-cli batch Eng\\-Out\\-RLB.Inp \\-\\-overwrite
maxq\\-cli analyze . \\-\\-out analysis
.RE
.fi
.PP
The workbench
.BR maxq (1)
makes the same copy in the user's documents folder on first start.
.SH EXIT STATUS
${exitline}
.SH SEE ALSO
.BR maxq (1),
.IR ${docs}/cli.md ,
.IR ${docs}/file\\-formats.md
")
elseif(KIND STREQUAL "gui")
  set(name "maxq")
  set(summary "the MaxQ launch-vehicle flight-control analysis workbench")
  set(section "")
  set(items "")
  set(args "")
  set(usage "")
  foreach(line IN LISTS lines)
    if(line MATCHES "^Usage: [^ ]+ (.*)$")
      roff(usage "${CMAKE_MATCH_1}")
    elseif(line MATCHES "^Options:")
      set(section options)
    elseif(line MATCHES "^Arguments:")
      set(section arguments)
    elseif(line MATCHES "^  ([^ ]+( [^ ]+)*)  +([^ ].*)$")
      roff(term "${CMAKE_MATCH_1}")
      roff(desc "${CMAKE_MATCH_3}")
      if(section STREQUAL "arguments")
        string(APPEND args ".TP\n.I ${term}\n${desc}\n")
      else()
        string(APPEND items ".TP\n.B ${term}\n${desc}\n")
      endif()
    elseif(line MATCHES "^      +([^ ].*)$")
      roff(more "${CMAKE_MATCH_1}")
      if(section STREQUAL "arguments")
        string(APPEND args "${more}\n")
      else()
        string(APPEND items "${more}\n")
      endif()
    endif()
  endforeach()
  if(items STREQUAL "" OR usage STREQUAL "")
    message(FATAL_ERROR "gen_man.cmake: no options or usage line in '${EXE} --help':\n${help}")
  endif()
  roff(ex "${EXAMPLES}/multi-engine-rlb")
  roff(docs "${DOCS}")
  set(body ".SH SYNOPSIS
.B maxq
${usage}
.SH DESCRIPTION
.B maxq
is the Qt desktop workbench of MaxQ: it models a launch vehicle at one flight condition from an
input file (.Inp) into state\\-space systems saved in a systems file (.Qdr), designs mixing logic,
interconnects systems, and shows Nichols, Bode and singular\\-value charts, margins tables and
simulations. Its menus follow the original Flixan program; see
.IR ${docs}/gui.md .
.PP
On first start (no project folder remembered yet) it copies the bundled Flixan Multi\\-Engine
First\\-Stage Liquid Booster example from
.I ${ex}
(read\\-only) into
.I MaxQ/multi\\-engine\\-rlb
under the user's documents folder (XDG_DOCUMENTS_DIR, by default ~/Documents) and opens that
copy. Later starts reopen the last project folder.
.SH OPTIONS
${items}.SH ARGUMENTS
${args}.SH FILES
.TP
.I ~/.config/MaxQ/MaxQ.conf
last project folder, recent files, window geometry
.SH SEE ALSO
.BR maxq\\-cli (1),
.IR ${docs}/gui.md
")
else()
  message(FATAL_ERROR "gen_man.cmake: KIND must be cli or gui, not '${KIND}'")
endif()

roff(summary_r "${summary}")
string(TOUPPER "${name}" upper)
roff(name_r "${name}")
roff(upper_r "${upper}")
file(WRITE ${OUT} ".\\\" Generated from '${name} --help' at build time by packaging/gen_man.cmake; do not edit.
.TH ${upper_r} 1 \"${DATE}\" \"MaxQ ${VERSION}\" \"User Commands\"
.SH NAME
${name_r} \\- ${summary_r}
${body}")
execute_process(COMMAND gzip -9nf -k ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gen_man.cmake: gzip ${OUT} failed")
endif()
