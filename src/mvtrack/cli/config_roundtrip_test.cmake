# config show > file; config check file; show it again and compare: the config round-trips.
# The shown config is the effective one: every stage section with all of its options, each
# with a one-line description.
execute_process(COMMAND ${MVTRACK} config show -o ${OUT} RESULT_VARIABLE rc1)
if(NOT rc1 EQUAL 0)
  message(FATAL_ERROR "config show failed: ${rc1}")
endif()
execute_process(COMMAND ${MVTRACK} config check --config ${OUT} RESULT_VARIABLE rc2 OUTPUT_VARIABLE out2)
if(NOT rc2 EQUAL 0 OR NOT out2 MATCHES "ok \\(6 cameras")
  message(FATAL_ERROR "config check failed: ${rc2} ${out2}")
endif()
execute_process(COMMAND ${MVTRACK} config show --config ${OUT} -o ${OUT}.2 RESULT_VARIABLE rc3)
file(READ ${OUT} a)
file(READ ${OUT}.2 b)
if(NOT a STREQUAL b)
  message(FATAL_ERROR "config did not round-trip")
endif()
# Every section is there with its options (not `{}`), and options carry their description.
foreach(section calibration detection tracking simulation evaluation plotting viewer annotate)
  if(NOT a MATCHES "\n${section}:[^\n]*\n  [a-z]")
    message(FATAL_ERROR "config show: section '${section}' is missing or empty:\n${a}")
  endif()
endforeach()
foreach(documented "match_threshold_m: 0.15  # CLEAR-MOT/IDF1 match distance"
                   "imgsz: 1280  # letterbox size \\[px\\]"
                   "max_rms_px: 10.0  # reject a trial"
                   "  checkerboard:  # `calibrate-intrinsics`"
                   "    port: 0  # TCP port")
  if(NOT a MATCHES "${documented}")
    message(FATAL_ERROR "config show: no '${documented}' in\n${a}")
  endif()
endforeach()
# Every option of the documented sections has a description (tracking's are the tracker's).
string(REGEX MATCHALL "\n(calibration|detection|simulation|evaluation|plotting|viewer|annotate):[^\n]*(\n  [^\n]*)*" documented_sections "${a}")
foreach(section_text ${documented_sections})
  string(REGEX MATCHALL "  [a-z_0-9]+: [^\n#]*\n" undocumented "${section_text}\n")
  if(undocumented)
    message(FATAL_ERROR "config show: options without a description: ${undocumented}")
  endif()
endforeach()
# A value set in the file is shown in place of the default.
file(WRITE ${OUT}.3.yaml "${a}")
file(READ ${OUT}.3.yaml c)
string(REPLACE "match_threshold_m: 0.15" "match_threshold_m: 0.3" c "${c}")
file(WRITE ${OUT}.3.yaml "${c}")
execute_process(COMMAND ${MVTRACK} config show -c ${OUT}.3.yaml RESULT_VARIABLE rc4 OUTPUT_VARIABLE out4)
if(NOT rc4 EQUAL 0 OR NOT out4 MATCHES "match_threshold_m: 0.3  #")
  message(FATAL_ERROR "config show -c: ${rc4} ${out4}")
endif()
