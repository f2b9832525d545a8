# Regeneration of generated/ and the checks that keep it honest.
set(HELI_GENERATOR ${CMAKE_CURRENT_SOURCE_DIR}/generate.py)

# `cmake --build build --target regenerate` rewrites generated/ from the models.
add_custom_target(regenerate
  COMMAND ${HELI_DERIVATION_PYTHON} ${HELI_GENERATOR} --out ${PROJECT_SOURCE_DIR}/generated
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  COMMENT "Regenerating generated/ from derivation/ with ${HELI_DERIVATION_PYTHON}"
  VERBATIM)

# Fails, showing a unified diff, when a committed generated file differs, is missing or
# is stale.
add_test(NAME codegen_up_to_date
  COMMAND ${HELI_DERIVATION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_generated.py
          up-to-date --committed ${PROJECT_SOURCE_DIR}/generated)
# Generates twice under different hash seeds and compares bytes.
add_test(NAME codegen_deterministic
  COMMAND ${HELI_DERIVATION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_generated.py
          deterministic)
set_tests_properties(codegen_up_to_date codegen_deterministic PROPERTIES
  LABELS codegen TIMEOUT 600)
# Printed C++ evaluates like the SymPy expression it came from (precedence, literals).
add_test(NAME codegen_printer
  COMMAND ${HELI_DERIVATION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_printer.py)
set_tests_properties(codegen_printer PROPERTIES LABELS codegen TIMEOUT 120)
# Shared symbolic pieces (frames, Euler kinematics, guards) and the memoized SymPy walks.
add_test(NAME codegen_symbolic
  COMMAND ${HELI_DERIVATION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_symbolic.py)
set_tests_properties(codegen_symbolic PROPERTIES LABELS codegen TIMEOUT 120)
