# ms_embed(TARGET FILE SYMBOL): FILE's bytes as `const char SYMBOL[]` (NUL-terminated) in
# a C source generated at build time and compiled into TARGET, so a page template kept
# readable in the repository (share/view/view.html.in) ships inside the library, with no
# file to find at run time. Regenerated whenever FILE changes.
function(ms_embed target file symbol)
  set(out ${CMAKE_BINARY_DIR}/generated/${symbol}.c)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DIN=${file} -DOUT=${out} -DSYMBOL=${symbol}
            -P ${CMAKE_SOURCE_DIR}/cmake/ms_embed_file.cmake
    DEPENDS ${file} ${CMAKE_SOURCE_DIR}/cmake/ms_embed_file.cmake
    COMMENT "Embedding ${file} as ${symbol}"
    VERBATIM)
  target_sources(${target} PRIVATE ${out})
endfunction()
