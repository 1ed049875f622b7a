# hover_after_error.cmake — The failsafe hover after a mission error, read from a summary's
# `after_first_error`: there was an error, enough ticks followed it to see the hover, and
# every one of them was a hover. Used by check_sim.cmake and tests/attacks/check_attack.cmake.
function(check_hover_after_error summary)
  string(JSON type TYPE "${summary}" after_first_error)
  if(NOT type STREQUAL "OBJECT")
    message(FATAL_ERROR "no mission error, so no hover after one to observe")
  endif()
  string(JSON ticks GET "${summary}" after_first_error ticks)
  string(JSON hovers GET "${summary}" after_first_error hover_ticks)
  if(ticks LESS 50)
    message(FATAL_ERROR "only ${ticks} ticks after the first error: too few to see a hover")
  endif()
  if(NOT hovers EQUAL ticks)
    message(FATAL_ERROR "after the first error ${hovers} of ${ticks} ticks hovered: the failsafe hover was late")
  endif()
endfunction()
