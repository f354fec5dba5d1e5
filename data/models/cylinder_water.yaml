# pourplan reduced model (docs/identify.md): v_out = g(theta, vol), Eq. Pred / Eq. Model
version: 6
container: {name: "cylinder", hash: "fa2564389b154dc3"}
liquid: {name: "water", density: 1000, viscosity: 0.001}
dx_m: 0.005
runs: 127
runs_requested: 127
held_out_runs: 25
seed: 1
samples: 31437
outflow_samples: 12707
use: lagged   # the form the planner uses: paper | discharge | lagged
forms:
  paper:
    coefficients: {a: 0.6313791121, b: 0.5734806385, c: -0.5041616725, d: 1.382904768, e: -3.854422693, f: 3.822426597}
    discharge: 1
    discharge_tilt: 0
    lag_seconds: 0
    training:
      samples: 10144
      r2: 0.7625994328
      v_out_rmse_m_s: 0.08113975984
      v_out_relative_rmse: 0.1281402256
    held_out:
      samples: 2563
      r2: 0.8202555068
      v_out_rmse_m_s: 0.08231711014
      v_out_relative_rmse: 0.1255961502
      max_volume_error: 0.8264452024
      mean_volume_error: 0.2873128456
    cross_validation: {folds: 4, max_volume_error: 0.913479178, mean_volume_error: 0.3032864532}
    stop_test: {pours: 20, max_volume_error: 0.7557601814, max_final_volume_error: 0.03772043839, mean_final_volume_error: 0.01360051572}
  discharge:
    coefficients: {a: 0.6313791121, b: 0.5734806385, c: -0.5041616725, d: 1.382904768, e: -3.854422693, f: 3.822426597}
    discharge: 0.5057376828
    discharge_tilt: -0.5269797363
    lag_seconds: 0
    training:
      samples: 10144
      r2: 0.7625994328
      v_out_rmse_m_s: 0.08113975984
      v_out_relative_rmse: 0.1281402256
    held_out:
      samples: 2563
      r2: 0.8202555068
      v_out_rmse_m_s: 0.08231711014
      v_out_relative_rmse: 0.1255961502
      max_volume_error: 0.3865480035
      mean_volume_error: 0.09432270866
    cross_validation: {folds: 4, max_volume_error: 0.5507937746, mean_volume_error: 0.09842025855}
    stop_test: {pours: 20, max_volume_error: 0.379215457, max_final_volume_error: 0.0789119127, mean_final_volume_error: 0.03199263551}
  lagged:
    coefficients: {a: 0.7456549225, b: 0.5849679725, c: -0.5582026539, d: 0.03548508123, e: -6.11859367, f: 8.200526298, sw: 2.141854476, sw2: -0.4205299823, s2w: 0.1365820626}
    discharge: 0.6973755869
    discharge_tilt: -5.193475297
    discharge_lead: -0.5414186523
    discharge_head: -0.01236359049
    discharge_head_tilt: 4.106199862
    discharge_tilt2: 3.844311352
    spin_head: 1
    slosh_frequency: 0
    slosh_damping: 0
    lag_seconds: 0.07797519542
    training:
      samples: 10144
      r2: 0.8492379082
      v_out_rmse_m_s: 0.06466047923
      v_out_relative_rmse: 0.1021152689
    held_out:
      samples: 2563
      r2: 0.8931700634
      v_out_rmse_m_s: 0.06346127657
      v_out_relative_rmse: 0.09682667444
      max_volume_error: 0.1007334322
      mean_volume_error: 0.03867283593
    cross_validation: {folds: 4, max_volume_error: 0.3393419794, mean_volume_error: 0.04493547948}
    stop_test: {pours: 20, max_volume_error: 0.1181307542, max_final_volume_error: 0.02398587544, mean_final_volume_error: 0.01076033544}
command: "pourplan identify cylinder --liquid water --runs 127 --jobs 2 --samples /work/s25/cw/samples.json --json -o /work/s25/cw/model.yaml"
wall_seconds: 1117.976202
note: "lagged form: the first-order lag, chosen by the held-out pours' largest volume error (first-order 10.1 %, second-order 12.3 %)"
