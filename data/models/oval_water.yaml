# pourplan reduced model (docs/identify.md): v_out = g(theta, vol), Eq. Pred / Eq. Model
version: 6
container: {name: "oval", hash: "2ae7e61def2db88e"}
liquid: {name: "water", density: 1000, viscosity: 0.001}
dx_m: 0.005
runs: 127
runs_requested: 127
held_out_runs: 25
seed: 1
samples: 31607
outflow_samples: 12881
use: lagged   # the form the planner uses: paper | discharge | lagged
forms:
  paper:
    coefficients: {a: 0.9194179768, b: -0.2643587419, c: -0.03256216748, d: 0.5572091929, e: -0.9732838215, f: 0.8913671407}
    discharge: 1
    discharge_tilt: 0
    lag_seconds: 0
    training:
      samples: 10293
      r2: 0.744264489
      v_out_rmse_m_s: 0.05949910279
      v_out_relative_rmse: 0.109606979
    held_out:
      samples: 2588
      r2: 0.8206351769
      v_out_rmse_m_s: 0.05671160132
      v_out_relative_rmse: 0.102956411
      max_volume_error: 0.4980777808
      mean_volume_error: 0.1775862858
    cross_validation: {folds: 4, max_volume_error: 0.5745070913, mean_volume_error: 0.1980220185}
    stop_test: {pours: 20, max_volume_error: 0.399598354, max_final_volume_error: 0.06358228443, mean_final_volume_error: 0.01491325325}
  discharge:
    coefficients: {a: 0.9194179768, b: -0.2643587419, c: -0.03256216748, d: 0.5572091929, e: -0.9732838215, f: 0.8913671407}
    discharge: 0.6511791582
    discharge_tilt: -0.4126683975
    lag_seconds: 0
    training:
      samples: 10293
      r2: 0.744264489
      v_out_rmse_m_s: 0.05949910279
      v_out_relative_rmse: 0.109606979
    held_out:
      samples: 2588
      r2: 0.8206351769
      v_out_rmse_m_s: 0.05671160132
      v_out_relative_rmse: 0.102956411
      max_volume_error: 0.2432907853
      mean_volume_error: 0.06256857985
    cross_validation: {folds: 4, max_volume_error: 0.3329463219, mean_volume_error: 0.06534993659}
    stop_test: {pours: 20, max_volume_error: 0.2208024766, max_final_volume_error: 0.05920263891, mean_final_volume_error: 0.0251607867}
  lagged:
    coefficients: {a: 1.104036315, b: -0.6252230622, c: 0.1989760852, d: -0.1825867183, e: -2.80608352, f: 2.249691146, sw: 2.627537903, sw2: 1.458418051, s2w: -2.018435015}
    discharge: 0.8551810645
    discharge_tilt: -2.058970559
    discharge_lead: 0.7775585345
    discharge_head: -0.2278295375
    discharge_head_tilt: 1.813698467
    discharge_tilt2: 0.8473981479
    spin_head: 1
    slosh_frequency: 11.16468446
    slosh_damping: 0.3877487121
    lag_seconds: 0
    training:
      samples: 10293
      r2: 0.8390016148
      v_out_rmse_m_s: 0.04720909315
      v_out_relative_rmse: 0.08696679172
    held_out:
      samples: 2588
      r2: 0.8085427278
      v_out_rmse_m_s: 0.05859211932
      v_out_relative_rmse: 0.1063703753
      max_volume_error: 0.092527757
      mean_volume_error: 0.03954687888
    cross_validation: {folds: 4, max_volume_error: 0.2298129435, mean_volume_error: 0.03591979735}
    stop_test: {pours: 20, max_volume_error: 0.09239219362, max_final_volume_error: 0.03110778105, mean_final_volume_error: 0.01297047564}
command: "pourplan identify oval --liquid water --runs 127 --jobs 2 --samples /work/s17/oval_water/samples.json --json -o /work/s17/oval_water/model.yaml (shards merged by: pourplan identify merge samples.json -o model_ho.yaml --json)"
wall_seconds: 1728.74255
note: "lagged form: the second-order lag, chosen by the held-out pours' largest volume error (first-order 9.3 %, second-order 9.3 %)"
