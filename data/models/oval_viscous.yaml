# pourplan reduced model (docs/identify.md): v_out = g(theta, vol), Eq. Pred / Eq. Model
version: 6
container: {name: "oval", hash: "2ae7e61def2db88e"}
liquid: {name: "viscous", density: 1000, viscosity: 0.01}
dx_m: 0.005
runs: 127
runs_requested: 127
held_out_runs: 25
seed: 1
samples: 31607
outflow_samples: 12854
use: lagged   # the form the planner uses: paper | discharge | lagged
forms:
  paper:
    coefficients: {a: 0.9720984064, b: -0.3864823889, c: 0.04000821334, d: 0.5434317175, e: -0.8896283786, f: 0.8262716554}
    discharge: 1
    discharge_tilt: 0
    lag_seconds: 0
    training:
      samples: 10236
      r2: 0.763463045
      v_out_rmse_m_s: 0.05726252461
      v_out_relative_rmse: 0.1053173244
    held_out:
      samples: 2618
      r2: 0.8320624952
      v_out_rmse_m_s: 0.05506109212
      v_out_relative_rmse: 0.09976487801
      max_volume_error: 0.4943109591
      mean_volume_error: 0.1739060514
    cross_validation: {folds: 4, max_volume_error: 0.5746139668, mean_volume_error: 0.1935360051}
    stop_test: {pours: 20, max_volume_error: 0.3923890796, max_final_volume_error: 0.05442159792, mean_final_volume_error: 0.01240326733}
  discharge:
    coefficients: {a: 0.9720984064, b: -0.3864823889, c: 0.04000821334, d: 0.5434317175, e: -0.8896283786, f: 0.8262716554}
    discharge: 0.6680284094
    discharge_tilt: -0.45350927
    lag_seconds: 0
    training:
      samples: 10236
      r2: 0.763463045
      v_out_rmse_m_s: 0.05726252461
      v_out_relative_rmse: 0.1053173244
    held_out:
      samples: 2618
      r2: 0.8320624952
      v_out_rmse_m_s: 0.05506109212
      v_out_relative_rmse: 0.09976487801
      max_volume_error: 0.2426693145
      mean_volume_error: 0.06274077234
    cross_validation: {folds: 4, max_volume_error: 0.3289982368, mean_volume_error: 0.06476555117}
    stop_test: {pours: 20, max_volume_error: 0.2194675174, max_final_volume_error: 0.05890945674, mean_final_volume_error: 0.02340187464}
  lagged:
    coefficients: {a: 1.138342509, b: -0.7140886135, c: 0.2686105081, d: -0.01263202862, e: -2.749654345, f: 2.137389045, sw: 2.189444659, sw2: 1.57556026, s2w: -1.80718826}
    discharge: 0.9332109512
    discharge_tilt: -2.268521011
    discharge_lead: 0.8030996659
    discharge_head: -0.3198544817
    discharge_head_tilt: 2.060401369
    discharge_tilt2: 0.8747782108
    spin_head: 1
    slosh_frequency: 11.24694152
    slosh_damping: 0.393822452
    lag_seconds: 0
    training:
      samples: 10236
      r2: 0.8510327198
      v_out_rmse_m_s: 0.04544294145
      v_out_relative_rmse: 0.08357872866
    held_out:
      samples: 2618
      r2: 0.8192678548
      v_out_rmse_m_s: 0.05712006263
      v_out_relative_rmse: 0.1034955149
      max_volume_error: 0.08428888868
      mean_volume_error: 0.03815399001
    cross_validation: {folds: 4, max_volume_error: 0.2272120668, mean_volume_error: 0.03384475758}
    stop_test: {pours: 20, max_volume_error: 0.08653169981, max_final_volume_error: 0.02736510313, mean_final_volume_error: 0.01126707302}
command: "pourplan identify oval --liquid viscous --runs 127 --jobs 2 --samples /work/s25/ov/samples.json --json -o /work/s25/ov/model.yaml"
wall_seconds: 1017.448885
note: "lagged form: the second-order lag, chosen by the held-out pours' largest volume error (first-order 8.4 %, second-order 8.4 %)"
