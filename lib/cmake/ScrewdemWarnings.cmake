# Compile flags shared by every screwdem target: warnings, sanitizers, speed.
add_library(screwdem_flags INTERFACE)
# -fno-math-errno and -fno-trapping-math keep IEEE results but let the compiler
# run the contact laws' roots and divisions in SIMD lanes (no errno to set, no
# trap to fear from a lane whose result is discarded).
target_compile_options(screwdem_flags INTERFACE -Wall -Wextra -Wpedantic
  -Wshadow -Wnon-virtual-dtor -Wconversion-null -fno-math-errno -fno-trapping-math
  $<$<BOOL:${SCREWDEM_WERROR}>:-Werror>
  $<$<CONFIG:Release>:-O3>
  $<$<BOOL:${SCREWDEM_NATIVE}>:-march=native>)
if(SCREWDEM_SANITIZE)
  target_compile_options(screwdem_flags INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(screwdem_flags INTERFACE -fsanitize=address,undefined)
endif()
