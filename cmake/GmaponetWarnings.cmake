# PRIVATE warning flags for our own targets; dependencies are included as SYSTEM so they stay quiet.
function(gmaponet_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
endfunction()
