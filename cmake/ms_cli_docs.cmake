# Man pages and bash completion of the CLI, both read from the built binary's own
# --help texts, so a new command or option needs no edit here (docs/install.md).
# Script mode, run by the build when the binary changes:
#   cmake -DMOBSHIFT=bin/mobshift -DVERSION=0.1.0 -DHELP2MAN=/usr/bin/help2man
#         -DMAN_DIR=man/man1 -DCOMPLETION=completion/mobshift -DWORK_DIR=tmp
#         -DFILTER=cmake/ms_help2man_filter.awk -DSOURCE_DIR=. -P ms_cli_docs.cmake
# HELP2MAN empty: no man pages (said), the completion still.
cmake_minimum_required(VERSION 3.18)

function(ms_help out)
  execute_process(COMMAND ${MOBSHIFT} ${ARGN} --help OUTPUT_VARIABLE text
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0) # a command without --help: tests/cli/docs.sh fails on it
    message(WARNING "ms_cli_docs: '${MOBSHIFT} ${ARGN} --help' failed (${rc}): ${err}")
    set(text "")
  endif()
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

# The commands and their one-line summaries, from the "commands:" block of --help.
function(ms_commands help names summaries)
  string(REGEX MATCH "\ncommands:\n(  [a-z][^\n]*\n)+" block "${help}")
  string(REGEX MATCHALL "\n  [a-z][a-z0-9-]* +[^\n]*" lines "${block}")
  set(n "")
  set(s "")
  foreach(l ${lines})
    string(REGEX REPLACE "^\n  ([a-z][a-z0-9-]*) +(.*)$" "\\1" name "${l}")
    string(REGEX REPLACE "^\n  ([a-z][a-z0-9-]*) +(.*)$" "\\2" summary "${l}")
    list(APPEND n "${name}")
    string(REPLACE ";" "," summary "${summary}")
    list(APPEND s "${summary}")
  endforeach()
  set(${names} "${n}" PARENT_SCOPE)
  set(${summaries} "${s}" PARENT_SCOPE)
endfunction()

# The options of one command: every -x / --name in the option column of an option line
# (a line that starts with spaces then '-'; the column ends at two spaces), and for an
# option shown as `--name a|b|c` its choices, as "--name=a b c" entries.
function(ms_options help opts choices)
  string(REGEX MATCHALL "\n[ \t]+-[^\n]*" lines "${help}")
  set(o "")
  set(c "")
  foreach(l ${lines})
    string(REGEX REPLACE "^\n[ \t]+" "" l "${l}")
    string(REGEX REPLACE "   *.*$" "" col "${l}") # up to two spaces
    string(REGEX MATCHALL "(^|[ ,])(--?[a-zA-Z0-9][a-zA-Z0-9-]*)" toks "${col}")
    foreach(t ${toks})
      string(REGEX REPLACE "^[^-]+" "" t "${t}")
      list(APPEND o "${t}")
    endforeach()
    string(REGEX MATCHALL "--[a-z0-9-]+[ =][a-z0-9]+(\\|[a-z0-9]+)+" alts "${col}")
    foreach(a ${alts})
      string(REGEX REPLACE "^(--[a-z0-9-]+)[ =](.*)$" "\\1" name "${a}")
      string(REGEX REPLACE "^(--[a-z0-9-]+)[ =](.*)$" "\\2" vals "${a}")
      string(REPLACE "|" " " vals "${vals}")
      list(APPEND c "${name}=${vals}")
    endforeach()
  endforeach()
  # and those of the usage lines ([--max-cases N], -o FILE), up to the first blank line
  string(REGEX MATCH "usage:[^\n]*(\n[ \t]+[^\n]*)*" usage "${help}")
  # the MPI launcher's own options (mpirun -n K mobshift plan run) are not ours
  string(REGEX REPLACE "\n[ \t]+mpirun [^\n]*" "" usage "${usage}")
  # CMake does not split a list inside [ ]: brackets go before the list is made
  string(REGEX REPLACE "[][]" " " usage "${usage}")
  string(REGEX MATCHALL "[^a-zA-Z0-9_-]--?[a-zA-Z][a-zA-Z0-9-]*" toks "${usage}")
  foreach(t ${toks})
    string(REGEX REPLACE "^[^-]+" "" t "${t}")
    list(APPEND o "${t}")
  endforeach()
  list(APPEND o --help)
  list(REMOVE_DUPLICATES o)
  set(${opts} "${o}" PARENT_SCOPE)
  set(${choices} "${c}" PARENT_SCOPE)
endfunction()

# Sub-commands: the lowercase words after `mobshift CMD` in the usage lines.
function(ms_subcommands help cmd subs)
  string(REGEX MATCHALL "mobshift ${cmd} [a-z][a-z-]*[ \n]" uses "${help}")
  set(s "")
  foreach(u ${uses})
    string(REGEX REPLACE "^mobshift ${cmd} ([a-z-]+).*$" "\\1" w "${u}")
    list(APPEND s "${w}")
  endforeach()
  if(s)
    list(REMOVE_DUPLICATES s)
  endif()
  set(${subs} "${s}" PARENT_SCOPE)
endfunction()

ms_help(top)
ms_commands("${top}" names summaries)
if(NOT names)
  message(FATAL_ERROR "ms_cli_docs: no commands in '${MOBSHIFT} --help'")
endif()

# ------------------------------------------------------------------ man pages --
file(MAKE_DIRECTORY ${WORK_DIR} ${MAN_DIR})
file(GLOB old ${MAN_DIR}/*.1)
if(old)
  file(REMOVE ${old})
endif()
# help2man runs NAME --help: a script that runs `mobshift CMD --help` through
# ms_help2man_filter.awk, so the page is named as git's are (mobshift-run(1)) and the
# usage lines become its synopsis.
function(ms_wrapper name cmd out)
  set(w ${WORK_DIR}/${name})
  file(WRITE ${w} "#!/bin/sh\n'${MOBSHIFT}' ${cmd} \"$@\" 2>&1 | awk -f '${FILTER}'\n")
  file(CHMOD ${w} PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE)
  set(${out} ${w} PARENT_SCOPE)
endfunction()

if(HELP2MAN)
  # The pages' date is the commit's (help2man reads SOURCE_DATE_EPOCH), not today's:
  # one commit, the same pages.
  if(NOT DEFINED ENV{SOURCE_DATE_EPOCH} AND SOURCE_DIR AND EXISTS ${SOURCE_DIR}/.git)
    execute_process(COMMAND git -C ${SOURCE_DIR} log -1 --format=%ct OUTPUT_VARIABLE epoch
                    RESULT_VARIABLE rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(rc EQUAL 0 AND epoch MATCHES "^[0-9]+$")
      set(ENV{SOURCE_DATE_EPOCH} ${epoch})
    endif()
  endif()
  set(see "")
  foreach(n ${names})
    string(APPEND see ".BR mobshift-${n} (1),\n")
  endforeach()
  string(REGEX REPLACE ",\n$" "\n" see "${see}")
  set(common "[SEE ALSO]\n.BR mobshift (1),\n${see}\nThe user guide is docs/ in the source tree; docs/cli.md holds what every command promises.\n")
  file(WRITE ${WORK_DIR}/see-also.h2m "${common}")
  ms_wrapper(mobshift "" main)
  execute_process(COMMAND ${HELP2MAN} --no-info --no-discard-stderr
                  --version-string=${VERSION}
                  "--name=simulation and evaluation of dynamic positioning for a Mobile Offshore Base"
                  --include=${WORK_DIR}/see-also.h2m --output=${MAN_DIR}/mobshift.1 ${main}
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "ms_cli_docs: help2man failed on ${MOBSHIFT}")
  endif()
  # One page per command.
  foreach(n ${names})
    list(FIND names "${n}" i)
    list(GET summaries ${i} summary)
    ms_wrapper(mobshift-${n} ${n} wrapper)
    execute_process(COMMAND ${HELP2MAN} --no-info --no-discard-stderr
                    --version-string=${VERSION} "--name=${summary}"
                    --include=${WORK_DIR}/see-also.h2m
                    --output=${MAN_DIR}/mobshift-${n}.1 ${wrapper}
                    RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "ms_cli_docs: help2man failed on mobshift ${n}")
    endif()
  endforeach()
else()
  message(STATUS "ms_cli_docs: help2man not found, no man pages (scripts/deps.sh installs it)")
endif()

# ----------------------------------------------------------- bash completion --
string(REPLACE ";" " " all "${names}")
set(cases "")
foreach(n ${names})
  ms_help(text ${n})
  ms_options("${text}" opts choices)
  ms_subcommands("${text}" ${n} subs)
  string(REPLACE ";" " " opts "${opts}")
  string(REPLACE ";" " " subs "${subs}")
  string(APPEND cases "    ${n}) opts='${opts}' subs='${subs}' ;;\n")
  foreach(c ${choices})
    string(REGEX REPLACE "^([^=]*)=(.*)$" "\\1" opt "${c}")
    string(REGEX REPLACE "^([^=]*)=(.*)$" "\\2" vals "${c}")
    string(APPEND values "    ${n}:${opt}) words='${vals}' ;;\n")
  endforeach()
endforeach()

file(WRITE ${COMPLETION} "# bash completion for mobshift ${VERSION}; generated by cmake/ms_cli_docs.cmake from
# `mobshift --help` and each command's --help. Do not edit.
#
# Completes the commands, a command's sub-commands (plan run|status|...), its options,
# the fixed values of options shown as --name a|b (shift --semantics), and file names
# everywhere else (-o default).
_mobshift() {
  local cur=\${COMP_WORDS[COMP_CWORD]} prev=\${COMP_WORDS[COMP_CWORD-1]}
  COMPREPLY=()
  if ((COMP_CWORD == 1)); then
    COMPREPLY=(\$(compgen -W '${all} --help --version' -- \"\$cur\"))
    return 0
  fi
  local cmd=\${COMP_WORDS[1]} opts='' subs='' words=''
  case \$cmd in
${cases}    *) return 0 ;;
  esac
  case \$cmd:\$prev in
${values}  esac
  if [[ -n \$words ]]; then
    COMPREPLY=(\$(compgen -W \"\$words\" -- \"\$cur\"))
  elif ((COMP_CWORD == 2)) && [[ -n \$subs && \$cur != -* ]]; then
    COMPREPLY=(\$(compgen -W \"\$subs\" -- \"\$cur\"))
  elif [[ \$cur == -* ]]; then
    COMPREPLY=(\$(compgen -W \"\$opts\" -- \"\$cur\"))
  fi
  return 0
}
complete -o default -F _mobshift mobshift
")
