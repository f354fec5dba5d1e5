# pourplan reduced model (docs/identify.md): v_out = g(theta, vol), Eq. Pred / Eq. Model
version: 6
container: {name: "cylinder", hash: "fa2564389b154dc3"}
liquid: {name: "viscous", density: 1000, viscosity: 0.01}
dx_m: 0.005
runs: 127
runs_requested: 127
held_out_runs: 25
seed: 1
samples: 31437
outflow_samples: 12777
use: lagged   # the form the planner uses: paper | discharge | lagged
forms:
  paper:
    coefficients: {a: 0.5422898041, b: 0.7133292156, c: -0.5497993161, d: 1.335845957, e: -3.910011297, f: 3.95439206}
    discharge: 1
    discharge_tilt: 0
    lag_seconds: 0
    training:
      samples: 10160
      r2: 0.7369475469
      v_out_rmse_m_s: 0.08387130452
      v_out_relative_rmse: 0.1328893772
    held_out:
      samples: 2617
      r2: 0.7985212099
      v_out_rmse_m_s: 0.08605015102
      v_out_relative_rmse: 0.1317836079
      max_volume_error: 0.8311749424
      mean_volume_error: 0.2982102265
    cross_validation: {folds: 4, max_volume_error: 0.9177296688, mean_volume_error: 0.3127091546}
    stop_test: {pours: 20, max_volume_error: 0.757296429, max_final_volume_error: 0.05603916745, mean_final_volume_error: 0.0228846267}
  discharge:
    coefficients: {a: 0.5422898041, b: 0.7133292156, c: -0.5497993161, d: 1.335845957, e: -3.910011297, f: 3.95439206}
    discharge: 0.4829252957
    discharge_tilt: -0.4768497385
    lag_seconds: 0
    training:
      samples: 10160
      r2: 0.7369475469
      v_out_rmse_m_s: 0.08387130452
      v_out_relative_rmse: 0.1328893772
    held_out:
      samples: 2617
      r2: 0.7985212099
      v_out_rmse_m_s: 0.08605015102
      v_out_relative_rmse: 0.1317836079
      max_volume_error: 0.3792955482
      mean_volume_error: 0.09268629834
    cross_validation: {folds: 4, max_volume_error: 0.5386298604, mean_volume_error: 0.09893202307}
    stop_test: {pours: 20, max_volume_error: 0.3718088599, max_final_volume_error: 0.06937231896, mean_final_volume_error: 0.02891995328}
  lagged:
    coefficients: {a: 0.6305239537, b: 0.8185479231, c: -0.6775512099, d: -0.3029569823, e: -5.686527325, f: 8.159074037, sw: 2.443226719, sw2: -0.7885081085, s2w: 0.1367656172}
    discharge: 0.5258244293
    discharge_tilt: -4.785559851
    discharge_lead: -0.7338336762
    discharge_head: 0.2230309548
    discharge_head_tilt: 3.759278528
    discharge_tilt2: 3.508432906
    spin_head: 1
    slosh_frequency: 0
    slosh_damping: 0
    lag_seconds: 0.08063032332
    training:
      samples: 10160
      r2: 0.8275540438
      v_out_rmse_m_s: 0.06790765401
      v_out_relative_rmse: 0.1075958685
    held_out:
      samples: 2617
      r2: 0.8767325197
      v_out_rmse_m_s: 0.06730715429
      v_out_relative_rmse: 0.1030791873
      max_volume_error: 0.08381660281
      mean_volume_error: 0.03863009632
    cross_validation: {folds: 4, max_volume_error: 0.3330074587, mean_volume_error: 0.04685956932}
    stop_test: {pours: 20, max_volume_error: 0.1051639439, max_final_volume_error: 0.02299063518, mean_final_volume_error: 0.01171184907}
command: "pourplan identify cylinder --liquid viscous --runs 127 --jobs 2 --samples /work/s17/cylinder_viscous/samples.json --json -o /work/s17/cylinder_viscous/model.yaml (shards merged by: pourplan identify merge samples.json -o model_ho.yaml --json)"
wall_seconds: 1578.254664
note: "lagged form: the first-order lag, chosen by the held-out pours' largest volume error (first-order 8.4 %, second-order 13.2 %)"
