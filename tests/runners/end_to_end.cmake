# The example runners as a user chains them (README): lpvimo_sim → lpvimo_run → lpvimo_eval on
# 10 s of scene a with configs/liomo.yaml (IMU, LiDAR, magnetometer, flow, range), then the
# outputs, the summary's health lines and the accuracy are checked; a missing dataset must be a
# clear error. Variables: SIM, RUN, EVAL (executables), CONFIG, WORK_DIR.
cmake_minimum_required(VERSION 3.19)  # string(JSON)

function(run_step name)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${name} failed (${rc}):\n${out}\n${err}")
  endif()
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
run_step(lpvimo_sim ${SIM} --scene a --seed 1 --duration 10 --no-camera --out ${WORK_DIR}/dataset)
run_step(lpvimo_run ${RUN} --dataset ${WORK_DIR}/dataset --config ${CONFIG} --out ${WORK_DIR}/run
         --quiet --set pose_graph.enabled=true)

foreach(f trajectory.tum trajectory_smoothed.tum keyframes.tum map.pcd timing.csv health.csv
          states.csv magnetometer.csv summary.txt)
  if(NOT EXISTS ${WORK_DIR}/run/${f})
    message(FATAL_ERROR "lpvimo_run wrote no ${f}")
  endif()
endforeach()
file(STRINGS ${WORK_DIR}/run/trajectory.tum poses REGEX "^[0-9]")
list(LENGTH poses n_poses)
if(n_poses LESS 80)  # 10 Hz scans from the first state at 0.5 s
  message(FATAL_ERROR "trajectory.tum has ${n_poses} poses, expected >= 80")
endif()
file(READ ${WORK_DIR}/run/summary.txt summary)
foreach(expected "initialized from a static window" "static init over" "duration_s = "
                 "reinitializations 0" "magnetometer gates: evaluated" "flow gates: evaluated"
                 "accelerometer fault test: tested" "override: pose_graph.enabled=true")
  string(FIND "${summary}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "summary.txt lacks \"${expected}\":\n${summary}")
  endif()
endforeach()

run_step(lpvimo_eval ${EVAL} --ref ${WORK_DIR}/dataset/state_groundtruth_estimate0/data.csv
         --est ${WORK_DIR}/run/trajectory.tum --align origin --no-plots --out ${WORK_DIR}/eval)
file(READ ${WORK_DIR}/eval/stats.json stats)
string(JSON rmse GET "${stats}" estimates 0 ape_translation_m rmse)
message(STATUS "LIOMO on 10 s of scene a: ${n_poses} poses, first-pose aligned ATE RMSE ${rmse} m")
if(NOT rmse LESS 0.05)
  message(FATAL_ERROR "ATE RMSE ${rmse} m, expected < 0.05 m")
endif()

# Bad input: a dataset folder that does not exist is refused with a message, not a crash.
execute_process(COMMAND ${RUN} --dataset ${WORK_DIR}/no_such_dataset --config ${CONFIG}
                        --out ${WORK_DIR}/run_missing
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT rc MATCHES "^[0-9]+$")
  message(FATAL_ERROR "lpvimo_run on a missing dataset: exit '${rc}', expected a non-zero code")
endif()
string(FIND "${out}${err}" "no_such_dataset" named)
if(named EQUAL -1)
  message(FATAL_ERROR "lpvimo_run on a missing dataset does not name it:\n${out}\n${err}")
endif()

# An output folder that cannot be created (a file is in its way): the std::filesystem error is a
# message and exit code 1, not an abort.
execute_process(COMMAND ${RUN} --dataset ${WORK_DIR}/dataset --config ${CONFIG}
                        --out ${WORK_DIR}/run/summary.txt/sub --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(FIND "${err}" "lpvimo_run: " named)
if(NOT rc EQUAL 1 OR named EQUAL -1)
  message(FATAL_ERROR "lpvimo_run with --out under a file: exit '${rc}', expected 1 and a "
                      "message:\n${out}\n${err}")
endif()

# A misspelt override is refused with the key's name (the config's unknown-key check).
execute_process(COMMAND ${RUN} --dataset ${WORK_DIR}/dataset --config ${CONFIG}
                        --out ${WORK_DIR}/run_typo --set pose_grap.enabled=true
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(FIND "${out}${err}" "pose_grap" named)
if(rc EQUAL 0 OR named EQUAL -1)
  message(FATAL_ERROR "lpvimo_run with a misspelt --set: exit '${rc}':\n${out}\n${err}")
endif()
