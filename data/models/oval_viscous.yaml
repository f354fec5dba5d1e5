# pourplan reduced model (docs/identify.md): v_out = g(theta, vol), Eq. Pred / Eq. Model
version: 5
container: {name: "oval", hash: "2ae7e61def2db88e"}
liquid: {name: "viscous", density: 1000, viscosity: 0.01}
dx_m: 0.005
runs: 127
runs_requested: 127
held_out_runs: 25
seed: 1
samples: 22704
outflow_samples: 13665
use: lagged   # the form the planner uses: paper | discharge | lagged
forms:
  paper:
    coefficients: {a: 0.1861808015, b: 1.772473838, c: -1.445234162, d: 0.607347929, e: -1.122666294, f: 0.9924458996}
    discharge: 1
    discharge_tilt: 0
    lag_seconds: 0
    training:
      samples: 10708
      r2: 0.820306203
      v_out_rmse_m_s: 0.04377522401
      v_out_relative_rmse: 0.08167403108
    held_out:
      samples: 2957
      r2: 0.8115256808
      v_out_rmse_m_s: 0.04458191274
      v_out_relative_rmse: 0.0845509856
      max_volume_error: 0.2415383462
      mean_volume_error: 0.1512033099
    cross_validation: {folds: 4, max_volume_error: 0.3206060089, mean_volume_error: 0.1673174585}
  discharge:
    coefficients: {a: 0.1861808015, b: 1.772473838, c: -1.445234162, d: 0.607347929, e: -1.122666294, f: 0.9924458996}
    discharge: 0.6165552144
    discharge_tilt: -0.3150199723
    lag_seconds: 0
    training:
      samples: 10708
      r2: 0.820306203
      v_out_rmse_m_s: 0.04377522401
      v_out_relative_rmse: 0.08167403108
    held_out:
      samples: 2957
      r2: 0.8115256808
      v_out_rmse_m_s: 0.04458191274
      v_out_relative_rmse: 0.0845509856
      max_volume_error: 0.05218493753
      mean_volume_error: 0.0246684598
    cross_validation: {folds: 4, max_volume_error: 0.05836902156, mean_volume_error: 0.02794749756}
  lagged:
    coefficients: {a: 0.4798996996, b: 0.9645600678, c: -0.8496546168, d: 0.7462453421, e: -3.374454119, f: 2.020478456, sw: 0.7600479768, sw2: 2.337933553, s2w: -1.219045558}
    discharge: 0.5562432459
    discharge_tilt: -2.271931311
    discharge_lead: -3.382391837
    discharge_head: 0.3380902618
    discharge_head_tilt: 1.907296822
    discharge_tilt2: 1.344123321
    spin_head: 1
    slosh_frequency: 0
    slosh_damping: 0
    lag_seconds: 0.03467301026
    training:
      samples: 10708
      r2: 0.8645030864
      v_out_rmse_m_s: 0.03801250899
      v_out_relative_rmse: 0.07092219197
    held_out:
      samples: 2957
      r2: 0.8571556678
      v_out_rmse_m_s: 0.03881182928
      v_out_relative_rmse: 0.07360784267
      max_volume_error: 0.03607108941
      mean_volume_error: 0.01703770428
    cross_validation: {folds: 4, max_volume_error: 0.06701328477, mean_volume_error: 0.01882428643}
command: "pourplan identify oval --liquid viscous --runs 127 --dx 0.005 --jobs 2 --samples /tmp/vo127/oval_viscous_samples.json -o /tmp/vo127/oval_viscous.yaml --plots /tmp/vo127/plots --json (shards merged by: pourplan identify merge /tmp/vo127/oval_viscous_samples.json -o /tmp/s8/ship/oval_viscous.yaml --plots /tmp/s8/ship/oval_viscous_plots --json)"
wall_seconds: 3129.092371
note: ""
