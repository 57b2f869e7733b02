# Warnings are errors on our own code only; generated code and third-party headers are not ours to fix.
function(afford_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
endfunction()
