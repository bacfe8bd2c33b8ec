# ctest cli.case_reference: docs/case_reference.md must be what `panto keys --markdown` writes,
# so that the reference cannot drift from the key table the readers validate with.
execute_process(COMMAND ${PANTO} keys --markdown OUTPUT_VARIABLE generated RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "panto keys --markdown failed with exit code ${rc}")
endif()
file(READ ${REFERENCE} committed)
if(NOT generated STREQUAL committed)
  message(FATAL_ERROR "${REFERENCE} differs from `panto keys --markdown`; regenerate it with\n"
                      "  build/app/panto keys --markdown > docs/case_reference.md")
endif()
