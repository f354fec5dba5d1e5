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
outflow_samples: 12422
use: lagged   # the form the planner uses: paper | discharge | lagged
forms:
  paper:
    coefficients: {a: 1.20167336, b: -0.994819522, c: 0.4188535108, d: 0.6019346884, e: -1.089745693, f: 1.137928353}
    discharge: 1
    discharge_tilt: 0
    lag_seconds: 0
    training:
      samples: 9828
      r2: 0.8138460195
      v_out_rmse_m_s: 0.04892555793
      v_out_relative_rmse: 0.08905496977
    held_out:
      samples: 2594
      r2: 0.8670671996
      v_out_rmse_m_s: 0.04851417157
      v_out_relative_rmse: 0.08662926621
      max_volume_error: 0.4753654553
      mean_volume_error: 0.1736074762
    cross_validation: {folds: 4, max_volume_error: 0.5578798873, mean_volume_error: 0.1919813279}
    stop_test: {pours: 20, max_volume_error: 0.3783223547, max_final_volume_error: 0.03656949506, mean_final_volume_error: 0.01835788205}
  discharge:
    coefficients: {a: 1.20167336, b: -0.994819522, c: 0.4188535108, d: 0.6019346884, e: -1.089745693, f: 1.137928353}
    discharge: 0.6535996143
    discharge_tilt: -0.3674631227
    lag_seconds: 0
    training:
      samples: 9828
      r2: 0.8138460195
      v_out_rmse_m_s: 0.04892555793
      v_out_relative_rmse: 0.08905496977
    held_out:
      samples: 2594
      r2: 0.8670671996
      v_out_rmse_m_s: 0.04851417157
      v_out_relative_rmse: 0.08662926621
      max_volume_error: 0.2362044246
      mean_volume_error: 0.05723695949
    cross_validation: {folds: 4, max_volume_error: 0.3278789826, mean_volume_error: 0.06542565022}
    stop_test: {pours: 20, max_volume_error: 0.2127754242, max_final_volume_error: 0.04373764693, mean_final_volume_error: 0.01732642381}
  lagged:
    coefficients: {a: 1.499279318, b: -1.913607583, c: 1.193077586, d: 0.01914000099, e: -2.443229918, f: 2.094952644, sw: 2.397385082, sw2: 1.159390064, s2w: -2.053152751}
    discharge: 0.7560922906
    discharge_tilt: -1.809699266
    discharge_lead: -1.174788706
    discharge_head: 0.05962606554
    discharge_head_tilt: 1.74529992
    discharge_tilt2: 0.5517047951
    spin_head: 1
    slosh_frequency: 0
    slosh_damping: 0
    lag_seconds: 0.05241021791
    training:
      samples: 9828
      r2: 0.8913930768
      v_out_rmse_m_s: 0.03737045438
      v_out_relative_rmse: 0.06802221224
    held_out:
      samples: 2594
      r2: 0.9231358014
      v_out_rmse_m_s: 0.03689050451
      v_out_relative_rmse: 0.06587348051
      max_volume_error: 0.06873568913
      mean_volume_error: 0.0275754723
    cross_validation: {folds: 4, max_volume_error: 0.3240203764, mean_volume_error: 0.03610498058}
    stop_test: {pours: 20, max_volume_error: 0.15000779, max_final_volume_error: 0.03277838834, mean_final_volume_error: 0.008667699779}
command: "pourplan identify oval --liquid water --runs 127 --jobs 2 --json --samples /work/s31/models/oval_water_samples.json -o /work/s31/models/oval_water.yaml"
wall_seconds: 704.1217728
note: "lagged form: the first-order lag, chosen by the held-out pours' largest volume error (first-order 6.9 %, second-order 7.6 %)"
