# loopdyn_generate_c(<var> ROBOT <file relative to the source tree> ID <id> [REAL32] [PAYLOAD])
# Runs `loopdyn codegen --lang c` at build time into ${CMAKE_CURRENT_BINARY_DIR}/generated/<id>
# and sets <var> to the generated C sources and <var>_DIR to their directory. The files are
# build outputs (regenerated when the CLI or the description changes), never committed. The robot
# needs loops (a serial robot has no passive function) and base parameters.
function(loopdyn_generate_c var)
  cmake_parse_arguments(G "REAL32;PAYLOAD" "ROBOT;ID" "" ${ARGN})
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/generated/${G_ID})
  set(sources)
  set(outputs)
  set(functions feedforward regressor mass coriolis gravity passive base_parameters)
  if(G_PAYLOAD)
    list(APPEND functions payload_box)
  endif()
  foreach(fn ${functions})
    list(APPEND sources ${dir}/${G_ID}_${fn}.c)
    list(APPEND outputs ${dir}/${G_ID}_${fn}.c ${dir}/${G_ID}_${fn}.h)
  endforeach()
  set(flags)
  if(G_REAL32)
    list(APPEND flags --real32)
  endif()
  if(G_PAYLOAD)
    list(APPEND flags --payload-input)
  endif()
  add_custom_command(OUTPUT ${outputs}
    COMMAND loopdyn_cli codegen ${PROJECT_SOURCE_DIR}/${G_ROBOT} --lang c --out ${dir} --name ${G_ID} ${flags}
    DEPENDS loopdyn_cli ${PROJECT_SOURCE_DIR}/${G_ROBOT}
    COMMENT "loopdyn codegen ${G_ROBOT} -> ${G_ID} (C)"
    VERBATIM)
  set(${var} ${sources} PARENT_SCOPE)
  set(${var}_DIR ${dir} PARENT_SCOPE)
endfunction()

# Compiles generated C as strict C99 (warnings are errors: the generated code must be clean).
function(loopdyn_strict_c99 target)
  set_target_properties(${target} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE -Wall -Wextra -pedantic -Werror)
  target_link_libraries(${target} PUBLIC m)
endfunction()
