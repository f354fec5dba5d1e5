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
outflow_samples: 12814
use: lagged   # the form the planner uses: paper | discharge | lagged
forms:
  paper:
    coefficients: {a: 0.8957394324, b: -0.2197517253, c: -0.05379785942, d: 0.571923512, e: -1.006933401, f: 0.9088936401}
    discharge: 1
    discharge_tilt: 0
    lag_seconds: 0
    training:
      samples: 10226
      r2: 0.7476896285
      v_out_rmse_m_s: 0.05915531642
      v_out_relative_rmse: 0.1088572654
    held_out:
      samples: 2588
      r2: 0.8189577491
      v_out_rmse_m_s: 0.05705186958
      v_out_relative_rmse: 0.1034797002
      max_volume_error: 0.4983377746
      mean_volume_error: 0.1798581133
    cross_validation: {folds: 4, max_volume_error: 0.5743585642, mean_volume_error: 0.1998383268}
    stop_test: {pours: 20, max_volume_error: 0.3975486167, max_final_volume_error: 0.06298364073, mean_final_volume_error: 0.01720613955}
  discharge:
    coefficients: {a: 0.8957394324, b: -0.2197517253, c: -0.05379785942, d: 0.571923512, e: -1.006933401, f: 0.9088936401}
    discharge: 0.6439096982
    discharge_tilt: -0.3996118261
    lag_seconds: 0
    training:
      samples: 10226
      r2: 0.7476896285
      v_out_rmse_m_s: 0.05915531642
      v_out_relative_rmse: 0.1088572654
    held_out:
      samples: 2588
      r2: 0.8189577491
      v_out_rmse_m_s: 0.05705186958
      v_out_relative_rmse: 0.1034797002
      max_volume_error: 0.2421929478
      mean_volume_error: 0.06265886817
    cross_validation: {folds: 4, max_volume_error: 0.3213762871, mean_volume_error: 0.065593627}
    stop_test: {pours: 20, max_volume_error: 0.218296054, max_final_volume_error: 0.05514596582, mean_final_volume_error: 0.02377860088}
  lagged:
    coefficients: {a: 1.080678627, b: -0.5800884789, c: 0.1832485486, d: -0.1995276733, e: -2.815477028, f: 2.316958564, sw: 2.685465734, sw2: 1.3711212, s2w: -2.026755771}
    discharge: 0.8132472635
    discharge_tilt: -1.945101866
    discharge_lead: 0.768419647
    discharge_head: -0.1719871441
    discharge_head_tilt: 1.705731718
    discharge_tilt2: 0.760026406
    spin_head: 1
    slosh_frequency: 11.06457779
    slosh_damping: 0.397430365
    lag_seconds: 0
    training:
      samples: 10226
      r2: 0.8421608507
      v_out_rmse_m_s: 0.04678790463
      v_out_relative_rmse: 0.08609882693
    held_out:
      samples: 2588
      r2: 0.808153219
      v_out_rmse_m_s: 0.058729617
      v_out_relative_rmse: 0.1065227697
      max_volume_error: 0.08839640225
      mean_volume_error: 0.03797652529
    cross_validation: {folds: 4, max_volume_error: 0.2169716123, mean_volume_error: 0.03511872461}
    stop_test: {pours: 20, max_volume_error: 0.07984547817, max_final_volume_error: 0.03756696395, mean_final_volume_error: 0.01420923772}
command: "pourplan identify oval --liquid viscous --runs 127 --jobs 2 --samples /work/s17/oval_viscous/samples.json --json -o /work/s17/oval_viscous/model.yaml (shards merged by: pourplan identify merge samples.json -o model_ho.yaml --json)"
wall_seconds: 2359.677036
note: "lagged form: the second-order lag, chosen by the held-out pours' largest volume error (first-order 9 %, second-order 8.8 %)"
