include(GoogleTest)
add_subdirectory(unit)
add_subdirectory(integration)

# Command-line behaviour: bad input gives one clear line and a non-zero exit.
set(_expect ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh)
set(_bad ${CMAKE_CURRENT_SOURCE_DIR}/data/bad)
add_test(NAME cli.scenarios_check_ok COMMAND ${_expect} 0 "harbour.json: ok: 'harbour', 25 agents"
         -- $<TARGET_FILE:navint> scenarios check ${PROJECT_SOURCE_DIR}/scenarios/harbour.json)
add_test(NAME cli.scenarios_check_duplicate_id COMMAND ${_expect} 1
         "duplicate_id.json: /agents/1/id: duplicate agent id 1" -- $<TARGET_FILE:navint> scenarios check ${_bad}/duplicate_id.json)
add_test(NAME cli.scenarios_check_nan COMMAND ${_expect} 1 "nan.json: line 6, column [0-9]+: .*invalid literal"
         -- $<TARGET_FILE:navint> scenarios check ${_bad}/nan.json)
add_test(NAME cli.run_missing_file COMMAND ${_expect} 1 "navint run: error: /nonexistent.json: cannot open file"
         -- $<TARGET_FILE:navint> run /nonexistent.json)
add_test(NAME cli.bad_domain COMMAND ${_expect} 2 "NAVINT_DOMAIN='x' is not a DDS domain id"
         -- env NAVINT_DOMAIN=x $<TARGET_FILE:navint> run --mode fast --duration 1 ${PROJECT_SOURCE_DIR}/scenarios/harbour.json)
add_test(NAME cli.simulator_help COMMAND ${_expect} 0 "--mode" -- $<TARGET_FILE:navint-simulator> --help)
add_test(NAME cli.visibility_help COMMAND ${_expect} 0 "line of sight" -- $<TARGET_FILE:navint-visibility> --help)
add_test(NAME cli.bench_recognize_small COMMAND ${_expect} 0 "\"backend\":\"cpu\",.*\"pairs\":90"
         -- $<TARGET_FILE:navint> bench recognize --backends cpu --agents 10 --seconds 0.05 --json)
# Through the frame recognizer with a list of pairs in view, as the service with local views: each
# of 30 ships seen by 5 others (self-pairs drawn are left out), some pairs recognized; and the
# core's step alone over the same lists timed.
add_test(NAME cli.bench_recognize_in_view COMMAND ${_expect} 0
         "\"agents\":30,.*\"core_ms_per_frame\":[0-9.]*[1-9][0-9.]*,.*\"in_view\":5,.*\"pairs_in_view\":1[0-9][0-9],.*\"recognized\":[1-9][0-9.]*,"
         -- $<TARGET_FILE:navint> bench recognize --backends serial,cpu --agents 30 --in-view 5 --seconds 0.05 --json)
add_test(NAME cli.bench_recognize_bad_backend COMMAND ${_expect} 2 "--backends: unknown backend 'gpu'"
         -- $<TARGET_FILE:navint> bench recognize --backends gpu --agents 10 --seconds 0.05)
add_test(NAME cli.torch_peer_agrees COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/torch_peer_agrees.sh
         $<TARGET_FILE:navint> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.torch_peer_agrees PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
add_test(NAME cli.bench_visibility_small COMMAND ${_expect} 0 "\"agents\":20,\"frames\":[0-9]+,\"land_polygons\":5"
         -- $<TARGET_FILE:navint> bench visibility --agents 20 --seconds 0.05 --json)
add_test(NAME cli.bench_visibility_frames COMMAND ${_expect} 0 "\"agents\":20,\"frames\":7,"
         -- $<TARGET_FILE:navint> bench visibility --agents 20 --frames 7 --json)
add_test(NAME cli.bench_visibility_frames_and_seconds COMMAND ${_expect} 2 "--seconds excludes --frames"
         -- $<TARGET_FILE:navint> bench visibility --frames 7 --seconds 1)
set(_planner_parts "\"mean_ms\":\\{\"groups\":[0-9.]+,\"hiding\":[0-9.]+,\"intentions\":[0-9.]+,\"networks\":[0-9.]+\\}")
add_test(NAME cli.bench_planner_small COMMAND ${_expect} 0
         "\"agents\":100,\"follows_per_step\":[1-9][0-9.]*,\"group_events_per_step\":[0-9.]+,\"groups_beside_networks\":false,${_planner_parts},\"ms_per_step\":[0-9.]+,\"networks_threads\":1,\"pairs\":200,\"steps\":[0-9]+,\"targets\":\"naval vessels\",\"vessels\":10,\"views\":true"
         -- $<TARGET_FILE:navint> bench planner --agents 100 --pairs 200 --seconds 0.05 --views --json)
add_test(NAME cli.bench_planner_any_target COMMAND ${_expect} 0
         "\"agents\":100,\"follows_per_step\":[1-9][0-9.]*,\"group_events_per_step\":[0-9.]+,\"groups_beside_networks\":false,${_planner_parts},\"ms_per_step\":[0-9.]+,\"networks_threads\":1,\"pairs\":200,\"steps\":[0-9]+,\"targets\":\"any ship\",\"vessels\":10"
         -- $<TARGET_FILE:navint> bench planner --agents 100 --pairs 200 --seconds 0.05 --any-target --json)
# 100 vessels: over kParallelVessels, so the networks run on the threads asked for, and the groups
# (no shipped network reads them) beside them.
add_test(NAME cli.bench_planner_threads COMMAND ${_expect} 0
         "\"agents\":1000,\"follows_per_step\":[1-9][0-9.]*,\"group_events_per_step\":[0-9.]+,\"groups_beside_networks\":true,${_planner_parts},\"ms_per_step\":[0-9.]+,\"networks_threads\":3,\"pairs\":500"
         -- $<TARGET_FILE:navint> bench planner --agents 1000 --pairs 500 --seconds 0.05 --threads 3 --json)
add_test(NAME cli.bench_planner_bad_seconds COMMAND ${_expect} 2 "--seconds"
         -- $<TARGET_FILE:navint> bench planner --seconds 0)
foreach(_bench sim recognize visibility planner pipeline)
  add_test(NAME cli.bench_${_bench}_no_ships COMMAND ${_expect} 2 "--agents: Value 0 not in range 2 to 100000"
           -- $<TARGET_FILE:navint> bench ${_bench} --agents 0)
endforeach()
add_test(NAME cli.navint_help_lists_subcommands COMMAND ${_expect} 0 "run.*demo|demo.*run" -- $<TARGET_FILE:navint> --help)
add_test(NAME cli.scenarios_generate COMMAND ${_expect} 0 "wrote 3 scenarios to"
         -- $<TARGET_FILE:navint> scenarios generate --intention intercept --count 3 --seed 5
            --out ${CMAKE_CURRENT_BINARY_DIR}/generated_cli)
add_test(NAME cli.scenarios_generate_bad_intention COMMAND ${_expect} 2 "--intention: 'hide' is not one of"
         -- $<TARGET_FILE:navint> scenarios generate --intention hide --out ${CMAKE_CURRENT_BINARY_DIR}/generated_bad)
add_test(NAME cli.run_with_bad_policy COMMAND ${_expect} 1 "colour.json: /rules/0/colour: unknown field"
         -- $<TARGET_FILE:navint> run --mode fast --duration 1 --policy ${_bad}/colour.json ${PROJECT_SOURCE_DIR}/scenarios/harbour.json)
add_test(NAME cli.run_hide_story COMMAND ${_expect} 0 "TRUTH .*Go-Fast Boat.* begins hide toward .NV Sentinel"
         "ALERT .*restricted zone.*Go-Fast Boat"
         "ALERT .*hiding .*Go-Fast Boat .4. hides from NV Sentinel .1.: it makes for the cover of MV Maersk Hull"
         -- env NAVINT_DOMAIN=198 $<TARGET_FILE:navint> run --mode fast
         ${PROJECT_SOURCE_DIR}/scenarios/hide.json)
set_tests_properties(cli.run_hide_story PROPERTIES TIMEOUT 120 LABELS system)
# The whole system in fast mode, end to end through the launcher: ships move and alerts fire.
add_test(NAME cli.run_harbour_fast COMMAND ${_expect} 0 "9000 frames, 300.0 s simulated in" "restricted zone \\(100 m\\) +1" "ALERT .*Skiff Alpha.*within [0-9]+ m of naval vessel .NV Guardian"
         -- env NAVINT_DOMAIN=199 $<TARGET_FILE:navint> run --mode fast --duration 300 ${PROJECT_SOURCE_DIR}/scenarios/harbour.json)
set_tests_properties(cli.run_harbour_fast PROPERTIES TIMEOUT 120 LABELS system)

# Each service as its own process, over DDS only.
# A planner given intentions but never the ships' list warns and counts the frames it skips
# (tests/system/planner_without_ships.sh: navint run's intentions recorded, replayed on domain 177).
add_test(NAME system.planner_without_ships COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/planner_without_ships.sh
                                                   ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR}/scenarios/harbour.json 176)
set_tests_properties(system.planner_without_ships PROPERTIES TIMEOUT 180 LABELS system)
# A participant with no room in /dev/shm for its shared memory talks over UDP, warned, instead of
# dying of SIGBUS (tests/system/small_shm.sh: a mount namespace with a 20 MB /dev/shm; root only).
add_test(NAME system.small_shm COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/small_shm.sh ${CMAKE_BINARY_DIR}/bin
                                       ${PROJECT_SOURCE_DIR}/scenarios/harbour.json 178)
set_tests_properties(system.small_shm PROPERTIES TIMEOUT 120 LABELS system SKIP_RETURN_CODE 77)
add_test(NAME system.three_processes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/three_processes.sh ${CMAKE_BINARY_DIR}/bin
                 ${PROJECT_SOURCE_DIR}/scenarios/hide.json 196)
set_tests_properties(system.three_processes PROPERTIES TIMEOUT 150 LABELS system)

# navint spy from another process against a running navint run, configured by NAVINT_DOMAIN alone.
add_test(NAME system.spy_against_run
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/spy_against_run.sh ${CMAKE_BINARY_DIR}/bin
                 ${PROJECT_SOURCE_DIR}/scenarios/harbour.json 195)
set_tests_properties(system.spy_against_run PROPERTIES TIMEOUT 150 LABELS system)
# Faults, every service its own process (tests/system/faults.sh): each killed with SIGKILL and
# restarted; 10% and 30% of the datagrams lost; the network partitioned and healed.
set(_faults ${CMAKE_CURRENT_SOURCE_DIR}/system/faults.sh ${CMAKE_BINARY_DIR}/bin)
add_test(NAME system.faults_kill COMMAND ${_faults} ${PROJECT_SOURCE_DIR}/scenarios/harbour.json 189 kill)
add_test(NAME system.faults_loss_10 COMMAND ${_faults} ${PROJECT_SOURCE_DIR}/scenarios/hide.json 190 loss 10)
add_test(NAME system.faults_loss_30 COMMAND ${_faults} ${PROJECT_SOURCE_DIR}/scenarios/hide.json 197 loss 30)
add_test(NAME system.faults_partition COMMAND ${_faults} ${PROJECT_SOURCE_DIR}/scenarios/hide.json 188 partition)
add_test(NAME system.faults_stall COMMAND ${_faults} ${PROJECT_SOURCE_DIR}/scenarios/hide.json 185 stall)
set_tests_properties(system.faults_kill system.faults_loss_10 system.faults_loss_30 system.faults_partition
                     system.faults_stall
                     PROPERTIES TIMEOUT 240 LABELS "system;faults")
# Alone: its bars are times from a restart (frames within 2 s, output within 4 s), and with another
# test beside it on two cores a restarted planner's first intentions once took over 5 s (with a
# docker build beside it, 3 runs of 3; alone, 2 of 2 passed).
set_tests_properties(system.faults_kill PROPERTIES RUN_SERIAL TRUE)
# Lock-step across processes (tests/system/lockstep.sh): the blockade twice, with one recognizer and
# with two shards, publishes step for step what `navint eval intents` computes in-process; a
# recognizer killed mid-run releases the barrier after the timeout, with a warning.
add_test(NAME system.lockstep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/lockstep.sh ${CMAKE_BINARY_DIR}/bin
                                      ${PROJECT_SOURCE_DIR}/scenarios/blockade.json 187)
set_tests_properties(system.lockstep PROPERTIES TIMEOUT 420 LABELS system)
add_test(NAME cli.run_harbour_lockstep COMMAND ${_expect} 0 "lockstep: 0 frames stepped without a service"
         -- env NAVINT_DOMAIN=182 $<TARGET_FILE:navint> run --mode lockstep --duration 300 --quiet-alerts
            ${PROJECT_SOURCE_DIR}/scenarios/harbour.json)
set_tests_properties(cli.run_harbour_lockstep PROPERTIES TIMEOUT 120 LABELS system)
add_test(NAME cli.eval_intents COMMAND ${_expect} 0 "frame.:60,.pairs.:..+actor.:3,.intention.:.overtake"
         -- $<TARGET_FILE:navint> eval intents hide)
# The trace of San Diego's labelled pair marks the steps where the manoeuvre margin held it (the boat
# speeds up at the warship) and says what the mark means.
add_test(NAME cli.eval_trace_manoeuvre COMMAND ${_expect} 0 "^ +41[0-9][.]0 .*[|] intercept [0-9.]+  [(]manoeuvre margin[)]$"
         "^[(]manoeuvre margin[)]: the actor turned more than 20 deg"
         "^ +t_s +range_m +cpa_m +dv_mps +dist bear afac tfac head aspc +cpa rspd aspd [|]"
         "^ +41[46][.]0 +48[0-9][0-9] +([0-9]+|-) +2[.][0-9] "
         "^evidence: dist distance_trend, bear bearing_trend, afac actor_faces_target, tfac target_faces_actor,"
         -- $<TARGET_FILE:navint> eval trace ${PROJECT_SOURCE_DIR}/scenarios/san_diego.json)
add_test(NAME cli.eval_trace_unknown_ship COMMAND ${_expect} 2
         "--pair: .*san_diego.json has no ship 99 [(]its ships: 1, 2, 3, 10, "
         -- $<TARGET_FILE:navint> eval trace ${PROJECT_SOURCE_DIR}/scenarios/san_diego.json --pair 99:1)
# AIS: the Solent recording through the recognizers in-process and as a live world over DDS.
add_test(NAME cli.eval_ais COMMAND ${_expect} 0 "\"vessels\":91" "\"close_passes\":[1-9]"
         "\"intercepts_held_20s\":[0-9]+," "\"pair_steps\":.*\"pass\":[1-9]" "\"tracker\":true"
         -- $<TARGET_FILE:navint> eval ais --duration 900 --json)
# Sensors: a shore station's picture through the tracker, each sensor with its models.
add_test(NAME cli.eval_robustness COMMAND ${_expect} 0 "^intention +[|] perfect +[|] ais +[|] [(]thesis"
         "^follow +[|] 100 / " "models: perfect default.json; ais sensors.json;"
         -- $<TARGET_FILE:navint> eval robustness --sensors perfect,ais)
set_tests_properties(cli.eval_robustness PROPERTIES TIMEOUT 180)
add_test(NAME cli.eval_lowlevel_unknown_sensor COMMAND ${_expect} 2
         "--sensor 'sonar': neither a shipped profile [(]perfect, ais, radar[)] nor a file"
         -- $<TARGET_FILE:navint> eval lowlevel --sensor sonar)
add_test(NAME cli.eval_lowlevel_bad_sensor_file COMMAND ${_expect} 1 "sensor_unknown_field.json: /colour: unknown field"
         -- $<TARGET_FILE:navint> eval lowlevel --sensor ${_bad}/sensor_unknown_field.json)
add_test(NAME cli.eval_lowlevel_sensor_and_noise COMMAND ${_expect} 2
         "--sensor excludes --position-noise-m" -- $<TARGET_FILE:navint> eval lowlevel --sensor ais --position-noise-m 5)
add_test(NAME cli.run_solent COMMAND ${_expect} 0 "replaying AIS from .*solent_2016-01-12.csv: 18623 reports of 91 vessels, 0 bad rows skipped, 1 outliers dropped"
         "recognizer: [0-9]+ frames processed, [0-9]+ skipped \\(newest first\\), [1-9][0-9]* symbol steps"
         "wrote .*solent_report.html"
         -- env NAVINT_DOMAIN=184 $<TARGET_FILE:navint> run --mode lockstep --duration 600 --quiet-alerts
            --report ${CMAKE_CURRENT_BINARY_DIR}/solent_report.html ${PROJECT_SOURCE_DIR}/scenarios/solent.json)
set_tests_properties(cli.eval_ais cli.run_solent PROPERTIES TIMEOUT 180)
# The run's report judges the close passes as `navint eval ais` does over the same 600 s (a lock-step
# run recognizes what the in-process pipeline does), and names no truth labels a recording lacks.
add_test(NAME cli.run_solent_report_content
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/ais_report_matches_eval.sh $<TARGET_FILE:navint>
                 ${CMAKE_CURRENT_BINARY_DIR}/solent_report.html 600)
set_tests_properties(cli.run_solent_report_content PROPERTIES DEPENDS cli.run_solent TIMEOUT 120)
add_test(NAME cli.ais_missing_file COMMAND ${_expect} 1 "/ais/file: no such file: .*nowhere.csv"
         -- $<TARGET_FILE:navint> scenarios check ${CMAKE_CURRENT_SOURCE_DIR}/data/bad/ais_missing_file.json)
# Soak: the five services for 10 minutes; memory, descriptors and threads flat after warm-up, no
# reliable sample lost. `./navint.sh test` runs it (label soak) in the background beside the rest;
# in a plain `ctest` run, COST schedules it first so that it still runs beside the rest.
add_test(NAME system.soak COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/soak.sh ${CMAKE_BINARY_DIR}/bin
                                  ${PROJECT_SOURCE_DIR}/scenarios/harbour.json 186 600)
set_tests_properties(system.soak PROPERTIES TIMEOUT 900 LABELS "system;soak" COST 10000)
add_test(NAME cli.bad_faults COMMAND ${_expect} 2 "NAVINT_FAULTS='loss=200': 'loss=200': the loss is a whole percentage"
         -- env NAVINT_FAULTS=loss=200 $<TARGET_FILE:navint-visibility>)
add_test(NAME cli.spy_bad_filter COMMAND ${_expect} 2 "--filter 'kind~x': expected PATH OP VALUE"
         -- $<TARGET_FILE:navint> spy echo navint/alerts --filter kind~x)
add_test(NAME cli.spy_no_writer COMMAND ${_expect} 2 "no writer of nobody/here on domain 194 within 2 s .it met "
         -- env NAVINT_DOMAIN=194 $<TARGET_FILE:navint> spy echo nobody/here --timeout 2)
add_test(NAME cli.planner_help COMMAND ${_expect} 0 "plans, abnormal behaviours and threat levels"
         -- $<TARGET_FILE:navint-planner> --help)
add_test(NAME cli.eval_highlevel_json COMMAND ${_expect} 0 "\"hammer_and_anvil\":\\{\"accuracy\":100"
         -- $<TARGET_FILE:navint> eval highlevel --json)
add_test(NAME cli.eval_complex_symbol_phase COMMAND ${_expect} 0
         "\"blockade\":\\{\"accuracy\":100.0,\"early_detection\":0\\.[0-9]*[1-9].*\"symbol_phase_s\":0.5"
         -- $<TARGET_FILE:navint> eval complex blockade --symbol-phase 0.5 --json)
add_test(NAME cli.eval_phases COMMAND ${_expect} 0 "\"phases_s\":\\[0.0,1.0\\]"
         "\"san_diego\":\\{\"accuracy\":\\[100.0,100.0\\],\"early_detection\":\\[[0-9.]+,[0-9.]+\\]"
         -- $<TARGET_FILE:navint> eval phases --phases 2 --json)
add_test(NAME cli.eval_phases_bad_count COMMAND ${_expect} 2 "--phases: Value 0 not in range 1 to 20"
         -- $<TARGET_FILE:navint> eval phases --phases 0)
# `navint eval seeds`: the three tables with the models trained again at another seed; the models
# it keeps are model files the other commands read.
add_test(NAME cli.eval_seeds COMMAND ${_expect} 0 "\"seeds\":\\[2\\]"
         "\"measure\":\"early_detection\",\"name\":\"san_diego\",\"seeds_meeting_thesis\":[01],\"table\":\"4.2\",\"thesis\":2.31,\"values\":\\[[0-9.]+\\]"
         "\"measure\":\"correct_duration\",\"name\":\"follow\",\"seeds_meeting_thesis\":[01],\"table\":\"4.1\""
         -- $<TARGET_FILE:navint> eval seeds --seeds 2:1 --json --keep ${CMAKE_CURRENT_BINARY_DIR}/seeds)
add_test(NAME cli.eval_seeds_kept_models COMMAND ${_expect} 0 "\"follow\":\\{\"accuracy\":[0-9.]+"
         -- $<TARGET_FILE:navint> eval lowlevel --models ${CMAKE_CURRENT_BINARY_DIR}/seeds/seed_2.json --json)
set_tests_properties(cli.eval_seeds_kept_models PROPERTIES DEPENDS cli.eval_seeds)
add_test(NAME cli.eval_seeds_bad_range COMMAND ${_expect} 2 "--seeds: expected FIRST:COUNT \\(COUNT at least 1\\), e.g. 1:5, got '3:0'"
         -- $<TARGET_FILE:navint> eval seeds --seeds 3:0)
add_test(NAME cli.eval_complex_bad_symbol_phase COMMAND ${_expect} 2
         "--symbol-phase 2: must be less than the models' symbol period \\(2 s\\)"
         -- $<TARGET_FILE:navint> eval complex blockade --symbol-phase 2)


# Record a live run to MCAP, check it with the MCAP project's reader and Foxglove's IDL decoder, replay
# it into a fresh recognizer on another domain and compare what it recognizes.
add_test(NAME system.record_replay
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/record_replay.sh ${CMAKE_BINARY_DIR}/bin
                 ${PROJECT_SOURCE_DIR}/scenarios/harbour.json 193 192)
set_tests_properties(system.record_replay PROPERTIES TIMEOUT 180 LABELS system)

# The live map in headless Chromium (skipped where no chromium is installed).
add_test(NAME system.view_chromium
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/view_chromium.sh ${CMAKE_BINARY_DIR}/bin
                 ${PROJECT_SOURCE_DIR}/scenarios/harbour.json 191 18191)
set_tests_properties(system.view_chromium PROPERTIES TIMEOUT 180 LABELS system SKIP_RETURN_CODE 77)
add_test(NAME cli.view_bad_recording COMMAND ${_expect} 1 "nan.json: byte 0: not an MCAP file"
         -- $<TARGET_FILE:navint> view --mcap ${PROJECT_SOURCE_DIR}/tests/data/bad/nan.json)

# The evaluations' HTML reports: written, self-contained (no outside references), with the tables.
add_test(NAME cli.eval_complex_report COMMAND ${_expect} 0 "wrote .*complex_report.html"
         -- $<TARGET_FILE:navint> eval complex blockade hide --report ${CMAKE_CURRENT_BINARY_DIR}/complex_report.html)
add_test(NAME cli.eval_complex_report_content
         COMMAND sh -c "grep -q '<td>blockade</td><td>4</td><td>100.0</td>' $0 && grep -q '<svg' $0 && ! grep -qE 'src=|href=' $0"
                 ${CMAKE_CURRENT_BINARY_DIR}/complex_report.html)
set_tests_properties(cli.eval_complex_report_content PROPERTIES DEPENDS cli.eval_complex_report)

# `navint run --report`: the run over DDS judged as `navint eval` judges it, in one self-contained file.
add_test(NAME cli.run_report COMMAND ${_expect} 0 "wrote .*run_report.html"
         -- env NAVINT_DOMAIN=183 $<TARGET_FILE:navint> run ${PROJECT_SOURCE_DIR}/scenarios/blockade.json --mode fast
            --quiet-alerts --report ${CMAKE_CURRENT_BINARY_DIR}/run_report.html --report-at 100,500)
add_test(NAME cli.run_report_content
         COMMAND sh -c "grep -q '<td>blockade</td><td>NV Endeavour (1)</td><td>300 – 632</td><td>3[0-9][0-9]</td><td>right</td>' $0 && grep -q 't = 100 s: chosen moment' $0 && grep -q 'Boat 1 (10) → NV Endeavour (1)' $0 && ! grep -qE 'src=|href=' $0"
                 ${CMAKE_CURRENT_BINARY_DIR}/run_report.html)
set_tests_properties(cli.run_report_content PROPERTIES DEPENDS cli.run_report)
add_test(NAME cli.run_report_bad_moment COMMAND ${_expect} 2 "--report-at"
         -- $<TARGET_FILE:navint> run ${PROJECT_SOURCE_DIR}/scenarios/blockade.json --report x.html --report-at 10,-5)

# Across hosts: one service per network namespace, a discovery server, two recognizer shards, UDP
# only; a shard killed and restarted resumes (skipped where namespaces cannot be made).
add_test(NAME system.multi_host
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/multi_host.sh ${CMAKE_BINARY_DIR}/bin
                 ${PROJECT_SOURCE_DIR}/scenarios/blockade.json ${PROJECT_SOURCE_DIR}/deploy/profiles/udp_only.xml)
set_tests_properties(system.multi_host PROPERTIES TIMEOUT 300 LABELS system SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
add_test(NAME cli.recognizer_bad_shard COMMAND ${_expect} 2 "--shard '2/2': expected K/N"
         -- $<TARGET_FILE:navint-recognizer> --shard 2/2)

# The docker-compose demo: the image built from the sources (on a debian:bookworm base the test makes
# with debootstrap when there is none), the services up, intentions and plans on the wire, the viewer
# serving the scene (skipped only where no docker engine can start). Alone: it takes every core.
add_test(NAME system.compose_demo COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/compose_demo.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(system.compose_demo PROPERTIES TIMEOUT 2400 LABELS system SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
add_test(NAME cli.bench_pipeline_small COMMAND ${_expect} 0 "\"agents\":20,.*\"dropped_frames\":[0-9]+,.*\"groups_per_frame\":\\{\"events\":[0-9.]+,\"follows\":[0-9.]+\\},.*\"stages\":"
         -- $<TARGET_FILE:navint> bench pipeline --agents 20 --duration 4 --json)
set_tests_properties(cli.bench_pipeline_small PROPERTIES TIMEOUT 120)
# Two recognizer shards: every symbol step's intentions counted only once both shards' are in; each
# shard's symbol-step times (from its log) and peak resident memory.
# --gpus 2 on the cpu backend: each shard's CUDA_VISIBLE_DEVICES set, no device named (cuda: its log's card).
add_test(NAME cli.bench_pipeline_shards COMMAND ${_expect} 0
         "\"gpus\":2,.*\"processes\":5,.*\"recognition_steps\":[1-9][0-9]*,.*\"recognizer_devices\":\\[null,null\\],\"recognizer_ms_per_step\":\\[\\{\"first_ms\":[0-9.]+,\"mean_ms\":[0-9.]+,\"slowest_after_first_ms\":[0-9.]+\\},\\{\"first_ms\":[0-9.]+,[^]]*\\}\\],\"recognizer_peak_rss_mb\":\\[[0-9.]+,[0-9.]+\\],.*\"shards\":2"
         -- $<TARGET_FILE:navint> bench pipeline --agents 20 --duration 6 --shards 2 --gpus 2 --json)
set_tests_properties(cli.bench_pipeline_shards PROPERTIES TIMEOUT 120)
add_test(NAME cli.bench_pipeline_more_gpus_than_shards COMMAND ${_expect} 2
         "--gpus 4: more GPUs than the 2 recognizer shards to put on them" -- $<TARGET_FILE:navint> bench pipeline --shards 2 --gpus 4)
# Without the visibility service: every pair recognized, drops counted by the recognizer.
add_test(NAME cli.bench_pipeline_no_visibility COMMAND ${_expect} 0
         "\"dropped_by\":\"recognizer.*\"processes\":3,.*\"recognition_steps\":[1-9][0-9]*,.*\"visibility\":false"
         -- $<TARGET_FILE:navint> bench pipeline --agents 20 --duration 5 --no-visibility --json)
set_tests_properties(cli.bench_pipeline_no_visibility PROPERTIES TIMEOUT 120)
# Recognition on every frame (the models' symbol period set to the frame's): 4 s at 30 Hz is 120
# frames, of which at least half recognized even on a loaded 2-core machine at 20 ships.
add_test(NAME cli.bench_pipeline_every_frame COMMAND ${_expect} 0
         "\"recognition_every_frame\":true,\"recognition_steps\":([6-9][0-9]|1[0-9][0-9]),"
         -- $<TARGET_FILE:navint> bench pipeline --agents 20 --duration 4 --every-frame --no-visibility --json)
set_tests_properties(cli.bench_pipeline_every_frame PROPERTIES TIMEOUT 120)
# The same across network namespaces (a host per service, UDP, a discovery server); skipped where
# they cannot be made (not root).
add_test(NAME cli.bench_pipeline_netns COMMAND ${_expect} 0
         "\"hosts\":\"a network namespace per service[^\"]*\",.*\"recognition_steps\":[1-9]"
         -- $<TARGET_FILE:navint> bench pipeline --agents 20 --duration 6 --netns --json)
set_tests_properties(cli.bench_pipeline_netns PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE
                     SKIP_REGULAR_EXPRESSION "network namespaces need root")
add_test(NAME cli.run_report_unwritable COMMAND ${_expect} 1 "/nonexistent/x.html: cannot open for writing"
         -- $<TARGET_FILE:navint> run ${PROJECT_SOURCE_DIR}/scenarios/blockade.json --mode fast --report /nonexistent/x.html)
