# Verification tests (design.md section 7, label "verification"): each runs the csph binary on a
# deck from decks/, compares with the analytic solution (physics-notes.md section 12) and writes
# result.json and a figure into build/verification/NAME. docs/verification.md has the results.
#
#   ctest -L verification --output-on-failure          # all cases
#   ctest -L verification -R sod                       # one case
#
# Each case is sized to run in under 2 minutes on 2 cores (Release build). Cases run on one
# thread each: ctest -j2 runs two at once, and two 2-thread runs on 2 cores lose most of their
# time in OpenMP barriers (measured: 2.2x slower wall for the B4C plate impact). The TIMEOUT leaves
# room for a loaded machine; it is not the budget.
set(CSPH_VERIFICATION_CASES sod noh sedov flyer)
# The same criteria with a scheme option instead of the run defaults (docs/verification.md, "One
# default scheme"): density by summation (E80) for Sod, the pair-mean continuity (E47) for Noh and
# the planar detonation. They verify the options; the cases above verify the defaults
# (he_planar_mean misses its 1 % by 0.05 point with E72 and is a known failure below).
list(APPEND CSPH_VERIFICATION_CASES sod_summation noh_mean he_planar_mean)
# Solids (issue 3): tests/verification/cases_solids.py
list(APPEND CSPH_VERIFICATION_CASES elastic_wave elastic_plastic plate_oscillation plate_impact_b4c)

# Explosive (issue 4): tests/verification/cases_explosive.py
list(APPEND CSPH_VERIFICATION_CASES he_planar he_spherical he_shock_initiation he_inert_shock
     inert_shock_materials)

# Programmed burn and the curved layer (issue 10): tests/verification/cases_burn.py and
# he_planar_programmed. he_curved_ig (ignition and growth at 0.5 mm, about 4 minutes of CPU)
# misses its target (docs/verification.md): it is a known failure, and "long". he_det1d_reference
# runs the 1-D detonation reference csph_det1d (tools/det1d.cpp), about 25 s.
list(APPEND CSPH_VERIFICATION_CASES he_planar_programmed he_curved_programmed
     he_curved_programmed_spacings he_curved_ig he_det1d_reference)

# Packing and the shell (issue 9): tests/verification/cases_packing.py, cases_shell.py
list(APPEND CSPH_VERIFICATION_CASES isotropy shell shell_1mm)
# Imploding lead shells against the 1-D Lagrangian reference csph_shell1d (tools/shell1d.cpp, E114):
# tests/verification/cases_implosion.py, about 25 s each. pb_implosion (the paper's thin shell)
# is a known failure below: from 12 us its particles converge without the 1-D pressure.
list(APPEND CSPH_VERIFICATION_CASES pb_implosion pb_implosion_thick)

# Cases that do not reach their targets yet (docs/verification.md gives the numbers). They keep
# their criteria unchanged but carry the label "known_failure" instead of "verification", and
# scripts/test.sh leaves them out until the physics is fixed: `ctest -L known_failure` runs them.
set(CSPH_KNOWN_FAILURES sod noh he_planar he_planar_mean he_planar_programmed he_spherical
    he_curved_ig he_inert_shock pb_implosion)
# Cases beyond the 2-minute budget (label "long", not in CI): taylor_bar (two 3-D runs, about
# 5 min CPU on one thread), he_curved_ig (about 4 minutes of CPU, and a known failure),
# he_curved_programmed_spacings (the curved layer at 1.5, 0.5 and 0.2 mm, the last 1.3e5
# particles), shell_1mm (the shell at 1 mm to 40 us, about 12 minutes on 2 threads).
list(APPEND CSPH_VERIFICATION_CASES taylor_bar)
set(CSPH_LONG_CASES he_curved_ig he_curved_programmed_spacings taylor_bar shell_1mm)
foreach(case ${CSPH_VERIFICATION_CASES})
  set(_label verification)
  set(_timeout 400)
  if(case IN_LIST CSPH_LONG_CASES)
    set(_label long)
    set(_timeout 3600)  # shell_1mm and the 0.2 mm curved layer take 10-20 minutes
  elseif(case IN_LIST CSPH_KNOWN_FAILURES)
    set(_label known_failure)
  endif()
  add_test(NAME verification.${case}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/verify.py
                   --csph $<TARGET_FILE:csph> --case ${case}
                   --out ${CMAKE_BINARY_DIR}/verification/${case}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(verification.${case} PROPERTIES
                       LABELS ${_label}
                       TIMEOUT ${_timeout}
                       ENVIRONMENT "OMP_NUM_THREADS=1;PYTHONDONTWRITEBYTECODE=1")
endforeach()
