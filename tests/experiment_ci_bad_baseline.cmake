# Bad baselines for the CI gate are refused before the first trial: exit 2,
# one message naming the problem, no output folder, no baseline file left.
# Run by ctest: cmake -DTRIGRASP=... -DSPEC=... -DBASELINE=... -DOUT=... -P this.
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT}/baselines)
file(READ ${BASELINE} good)
string(LENGTH "${good}" length)
math(EXPR half "${length} / 2")
string(SUBSTRING "${good}" 0 ${half} truncated)
file(WRITE ${OUT}/baselines/truncated.json "${truncated}")
string(REPLACE "\"alpha\": 0.01" "\"alpha\": 0" zero_alpha "${good}")
file(WRITE ${OUT}/baselines/zero_alpha.json "${zero_alpha}")
string(REPLACE "\"alpha\": 0.01" "\"alpha\": 0.7" big_alpha "${good}")
file(WRITE ${OUT}/baselines/big_alpha.json "${big_alpha}")
string(REPLACE "\"fault\": \"\"" "\"fault\": \"preload_low\"" faulty "${good}")
file(WRITE ${OUT}/baselines/faulty.json "${faulty}")
string(REPLACE "\"hold_time\": 1.0" "\"hold_time\": 0.5" other_protocol "${good}")
file(WRITE ${OUT}/baselines/other_protocol.json "${other_protocol}")
string(REPLACE "\"seed\": 20261213" "\"seed\": 1" other_spec "${good}")
file(WRITE ${OUT}/baselines/other_spec.json "${other_spec}")
file(WRITE ${OUT}/baselines/no_rows.json "{\"format\": \"trigrasp regression gate 4\", \"alpha\": 0.01, \"fault\": \"\", \"identity\": {}, \"plans\": [], \"columns\": \"trial,seed,s1,s2,s3,status,held,held_directions,directions,max_displacement,max_rotation_deg,held_by_direction,breaking_magnitude,breaking_by_direction\", \"rows\": []}")
file(WRITE ${OUT}/baselines/old_format.json "{\"alpha\": 0.01, \"rows\": []}")
# The gate's previous format (no breaking magnitudes): rewritten, not read.
string(REPLACE "trigrasp regression gate 4" "trigrasp regression gate 3" gate2 "${good}")
file(WRITE ${OUT}/baselines/gate2.json "${gate2}")
# (No brackets in the patterns: they would change how CMake splits the list.)
set(cases
  "truncated|not valid JSON"
  "zero_alpha|alpha must be a number in .0, 0.5., got 0"
  "big_alpha|alpha must be a number in .0, 0.5., got 0.7"
  "faulty|written with the fault 'preload_low' active"
  "other_protocol|another spec or protocol.*identity.protocol.hold_time is 0.5 in the baseline, 1.0 in the spec"
  "other_spec|another spec or protocol.*identity.seed is 1 in the baseline, 20261213 in the spec"
  "no_rows|rows must be a non-empty array"
  "old_format|not a baseline of this gate"
  "gate2|not a baseline of this gate.*rewrite it with trigrasp experiment SPEC --write-baseline"
  "missing|baseline file does not exist")
foreach(c IN LISTS cases)
  string(REPLACE "|" ";" parts "${c}")
  list(GET parts 0 name)
  list(GET parts 1 pattern)
  execute_process(COMMAND ${TRIGRASP} experiment ${SPEC} --out ${OUT}/run_${name} --quiet
                          --check ${OUT}/baselines/${name}.json
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 2 OR NOT err MATCHES "${pattern}")
    message(FATAL_ERROR "baseline ${name}: exit ${rc}, expected 2 and /${pattern}/: ${err}")
  endif()
  if(EXISTS ${OUT}/run_${name})
    message(FATAL_ERROR "baseline ${name}: the refused run left ${OUT}/run_${name}")
  endif()
endforeach()
# --write-baseline with a fault active writes nothing.
execute_process(COMMAND ${CMAKE_COMMAND} -E env TRIGRASP_FAULT=damping_low
                        ${TRIGRASP} experiment ${SPEC} --out ${OUT}/run_write --quiet
                        --write-baseline ${OUT}/baselines/written.json
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "TRIGRASP_FAULT='damping_low' is active" OR EXISTS ${OUT}/baselines/written.json)
  message(FATAL_ERROR "--write-baseline with a fault: exit ${rc}: ${err}")
endif()
