# pourplan reduced model (docs/identify.md): v_out = g(theta, vol), Eq. Pred / Eq. Model
version: 3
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
    coefficients: {a: 0.5697518015, b: 0.7629611035, c: -0.6916146998, d: 0.6037716508, e: -3.383443338, f: 2.082350195, sw: 0.9710571369, sw2: 2.518718842, s2w: -1.362027128}
    discharge: 0.6989341215
    discharge_tilt: -0.4924572807
    discharge_lead: 0.4830279183
    lag_seconds: 0.05626417899
    training:
      samples: 10708
      r2: 0.8795990729
      v_out_rmse_m_s: 0.03583247032
      v_out_relative_rmse: 0.06685476456
    held_out:
      samples: 2957
      r2: 0.8740784983
      v_out_rmse_m_s: 0.03644035114
      v_out_relative_rmse: 0.06911026053
      max_volume_error: 0.03936874124
      mean_volume_error: 0.01935452075
    cross_validation: {folds: 4, max_volume_error: 0.07207176222, mean_volume_error: 0.02205222881}
command: "pourplan identify oval --liquid viscous --runs 127 --dx 0.005 --jobs 2 --samples /tmp/vo127/oval_viscous_samples.json -o /tmp/vo127/oval_viscous.yaml --plots /tmp/vo127/plots --json"
wall_seconds: 3088.821707
note: ""
